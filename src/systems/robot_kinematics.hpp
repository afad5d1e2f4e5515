#pragma once
/// Exact kinematics of the 6R arm: DH frames, flange pose, geometric and operational-space
/// Jacobians and the analytic time derivative of the latter (docs/model.md §1.1).
///
/// The end effector is DH frame 6 (the flange): X = {p, R}, v = [pdot (base frame); w (flange
/// frame)] = J(q) qdot with J = blockdiag(I, R^T) J_geometric.
#include <array>

#include "math/types.hpp"
#include "systems/robot_model.hpp"

namespace ofc::systems {

/// The kinematic quantities of the arm at one configuration q. Filled by RobotKinematics::evaluate;
/// a plain value type owned by the caller (no heap), so concurrent evaluations need one each.
struct KinematicTerms {
  Vector6d q = Vector6d::Zero();       ///< configuration these terms belong to [rad]
  std::array<Matrix3d, kArmJoints + 1> R{};  ///< R[i] = rotation of DH frame i in the base frame (R[0] = I)
  std::array<Vector3d, kArmJoints + 1> o{};  ///< o[i] = origin of DH frame i in the base frame [m] (o[0] = 0)
  Matrix6d J_geometric = Matrix6d::Zero();   ///< [linear (m/rad); angular (1)], both in the base frame, at the flange origin
  Matrix6d J = Matrix6d::Zero();             ///< operational-space J = blockdiag(I, R^T) J_geometric

  const Vector3d& p() const { return o[kArmJoints]; }  ///< flange position, base frame [m]
  const Matrix3d& R_ee() const { return R[kArmJoints]; }  ///< flange rotation in the base frame
  /// Base-frame direction of joint j's axis (j = 0..5 for joints 1..6) = z of DH frame j.
  Vector3d axis(int j) const { return R[j].col(2); }
};

/// Forward kinematics and Jacobians of the DH chain. Immutable after construction; all methods are
/// const, re-entrant and allocation-free.
class RobotKinematics {
 public:
  explicit RobotKinematics(const std::array<DHRow, kArmJoints>& dh);

  /// Frames, flange pose, J_geometric and J at q.
  void evaluate(const Vector6d& q, KinematicTerms& kin) const;

  /// d/dt J_geometric along qdot at kin.q (exact, analytic) [m/s per rad; 1/s].
  static Matrix6d Jdot_geometric(const KinematicTerms& kin, const Vector6d& qdot);
  /// d/dt J along qdot at kin.q (exact, analytic): [d/dt Jv; R^T (d/dt Jw - S(w) Jw)], w the
  /// base-frame flange angular velocity.
  static Matrix6d Jdot(const KinematicTerms& kin, const Vector6d& qdot);

  /// One-shot conveniences (each runs evaluate on a local KinematicTerms).
  void forward_kinematics(const Vector6d& q, Vector3d& p, Matrix3d& R) const;
  Matrix6d J(const Vector6d& q) const;
  Matrix6d J_geometric(const Vector6d& q) const;
  Matrix6d Jdot(const Vector6d& q, const Vector6d& qdot) const;

  const std::array<DHRow, kArmJoints>& dh() const { return dh_; }

 private:
  std::array<DHRow, kArmJoints> dh_;
  std::array<double, kArmJoints> cos_alpha_{};
  std::array<double, kArmJoints> sin_alpha_{};
};

}  // namespace ofc::systems
