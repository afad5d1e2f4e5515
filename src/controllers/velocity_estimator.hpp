#pragma once
/// Velocity estimates v^ for the full-state passivity baseline (docs/model.md §2.2), from measured
/// coordinates y only (except `true`, the unrealisable ideal).
///
///  - true:              v^ = v (the plant's velocity);
///  - quaternion_filter: ydot^ = s / (1 + s tau) y on every measured coordinate (39), bilinear
///                       discretisation y'_k = ((2 tau - T) y'_k-1 + 2 (y_k - y_k-1)) / (2 tau + T),
///                       started at rest (y_-1 = y_0, y'_-1 = 0); in continuous time the filter
///                       state xi obeys xi_dot = (y - xi) / tau and ydot^ = (y - xi) / tau;
///  - difference:        ydot^ = (y_k - y_k-1) / T with y_-1 = y_0 (sampled data only).
/// Then v^ = system.velocity_from_rate(y, ydot^): (38) for attitudes, J(q) qdot for the arm.
#include "systems/mechanical_system.hpp"

namespace ofc::controllers {

enum class VelocitySource { true_velocity, quaternion_filter, difference };

class VelocityEstimator {
 public:
  VelocityEstimator(const systems::MechanicalSystem& model, VelocitySource source, double filter_tau);

  VelocitySource source() const { return source_; }
  /// Size of the estimator's state within the controller state.
  int state_size() const;
  void init(const double* y0, double* xs) const;
  /// Sampled: v^ at t_k from the (aligned) y_k and the state, and the state for t_k+1.
  void sample(double T, const double* y, const Vec& v_true, const double* xs, Vec& v_hat, double* xs_next) const;
  /// Continuous time: v^ and the state derivative. Throws std::logic_error for `difference`.
  void derivative(const double* y, const Vec& v_true, const double* xs, Vec& v_hat, double* xs_dot) const;

 private:
  const systems::MechanicalSystem& model_;
  VelocitySource source_;
  double tau_;
  int nc_;  // coordinate count
};

}  // namespace ofc::controllers
