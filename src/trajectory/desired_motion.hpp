#pragma once
/// The commanded motion: a quintic time law shared by all parts, straight-line positions and
/// rotations about base-frame axes (docs/reference/scenario.md, `trajectory`).
///
/// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / duration, clamped to [0, 1] (rest after the
/// motion). x_d(t) = x_start + s(t) dx; R_d(t) = Rot(axis, s(t) angle) R_start, so that
/// w_d^0 = axis * angle * sdot and wdot_d^0 = axis * angle * sddot in the base frame.
#include <vector>

#include "systems/mechanical_system.hpp"

namespace ofc::trajectory {

struct AttitudeMotion {
  Quaternion start;                   ///< R_start (body -> base)
  Vector3d axis = Vector3d::UnitZ();  ///< unit axis, base frame
  double angle = 0.0;                 ///< [rad]
};

/// Desired motion evaluated at one instant.
struct DesiredState {
  systems::Configuration X_d;                 ///< x_d, Q_d
  Vec x_dot;                                  ///< xdot_d [m/s]
  Vec x_ddot;                                 ///< xddot_d [m/s^2]
  std::array<Vector3d, kMaxL> omega_0{};      ///< w_d^0 [rad/s], base frame
  std::array<Vector3d, kMaxL> omega_dot_0{};  ///< wdot_d^0 [rad/s^2], base frame
};

/// Quintic time law s, sdot, sddot at t for a motion of the given duration.
struct TimeLaw {
  double s, s_dot, s_ddot;
};
TimeLaw quintic(double t, double duration);

class DesiredMotion {
 public:
  DesiredMotion(double duration, Vec position_start, Vec displacement, std::vector<AttitudeMotion> attitude);

  double duration() const { return duration_; }
  int n() const { return static_cast<int>(position_start_.size()); }
  int l() const { return static_cast<int>(attitude_.size()); }
  void evaluate(double t, DesiredState& d) const;
  /// max over t of ||v_d(t)|| = max sqrt(|xdot_d|^2 + sum |w_d|^2): the quintic's peak sdot = 15/8 / duration.
  double max_speed() const;
  /// The motion's data as stored (axes normalised), for code generation (src/export).
  const Vec& position_start() const { return position_start_; }
  const Vec& displacement() const { return displacement_; }
  const std::vector<AttitudeMotion>& attitude() const { return attitude_; }

 private:
  double duration_;
  Vec position_start_, displacement_;
  std::vector<AttitudeMotion> attitude_;
};

}  // namespace ofc::trajectory
