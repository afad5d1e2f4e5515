#pragma once
/// The 6R arm in operational space (docs/model.md §1.1), behind the same interface as the free bodies.
///
/// Plant, in joint space: M_q qddot + C_q(q, qdot) qdot + g_q + tau_f(qdot) = tau, s = [q; qdot].
/// Model seen by the controller, with X = {p, R} = FK(q), v = [pdot (base); w (flange)] = J qdot,
/// J = blockdiag(I, R^T) J_geometric:
///   M = J^-T M_q J^-1,  C(X, a) b = J^-T (C_q(q, J^-1 a) - M_q J^-1 Jdot(q, J^-1 a)) J^-1 b,
///   g = J^-T g_q,  and the actuators receive tau = J^T u (41).
/// C_q is the Christoffel factorisation, so Properties 2-3 carry over to C. n = 3, l = 1.
/// A robot read from a URDF (RobotModel::chain, 6 joints) uses ChainDynamics for the same terms;
/// a DH robot uses RobotDynamics, unchanged.
#include <memory>

#include "systems/chain_dynamics.hpp"
#include "systems/mechanical_system.hpp"
#include "systems/robot_dynamics.hpp"

namespace ofc::systems {

class Manipulator final : public MechanicalSystem {
 public:
  /// `friction` is what this instance applies (the plant) or compensates (a controller model).
  Manipulator(RobotModel model, Friction friction);

  /// The DH model's dynamics; for a URDF robot only its RobotModel (rest pose, limits) is meaningful.
  const RobotDynamics& dynamics() const { return dynamics_; }
  const Friction& friction() const { return friction_; }
  /// Flange pose {p, Q} at joint angles q.
  void forward_kinematics(const Vector6d& q, Configuration& X) const;

  Layout layout() const override { return {3, 1}; }
  int coordinate_count() const override { return kArmJoints; }
  ChannelRange default_range(int) const override { return {-M_PI, M_PI, true}; }
  void configuration(const double* y, Configuration& X) const override;
  void align_coordinates(double*, const Configuration&) const override {}
  void velocity_from_rate(const double* y, const double* y_dot, Vec& v) const override;
  double min_singular_value(const double* y) const override;

  std::unique_ptr<ModelPoint> make_point() const override;
  void evaluate(const double* y, ModelPoint& point) const override;
  /// M and g only (DynamicsLevel::mass_gravity: no dM_q/dq); C(point, .) must not follow.
  void evaluate_inertia(const double* y, ModelPoint& point) const override;
  void C(const ModelPoint& point, const Vec& a, Mat& C_out) const override;
  void compensation(const ModelPoint& point, const Vec& v, Vec& f) const override;

  int state_size() const override { return 2 * kArmJoints; }
  int actuator_count() const override { return kArmJoints; }
  void rhs(double t, const double* s, const double* c, double* s_dot) const override;
  void velocity(const double* s, Vec& v) const override;
  void normalise(double*) const override {}
  void actuator_command(const double* y, const Vec& u, double* c) const override;
  bool logs_actuator_command() const override { return true; }
  void input_from_command(const double* y, const double* c, Vec& u) const override;
  int joint_count() const override { return kArmJoints; }
  JointInfo joint(int j) const override;
  Vec rest_joints() const override { return Vec(dynamics_.model().q_rest); }

 private:
  void evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const;
  Matrix6d J_of(const Vector6d& q) const;  ///< operational-space J at q, either model

  RobotDynamics dynamics_;
  std::shared_ptr<const ChainDynamics> chain_;  ///< set for a URDF robot
  Friction friction_;
  bool has_friction_;
};

}  // namespace ofc::systems
