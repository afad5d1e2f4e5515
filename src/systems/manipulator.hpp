#pragma once
/// The 6R arm in operational space (docs/model.md §1.1), behind the same interface as the free bodies.
///
/// Plant, in joint space: M_q qddot + C_q(q, qdot) qdot + g_q + tau_f(qdot) = tau, s = [q; qdot].
/// Model seen by the controller, with X = {p, R} = FK(q), v = [pdot (base); w (flange)] = J qdot,
/// J = blockdiag(I, R^T) J_geometric:
///   M = J^-T M_q J^-1,  C(X, a) b = J^-T (C_q(q, J^-1 a) - M_q J^-1 Jdot(q, J^-1 a)) J^-1 b,
///   g = J^-T g_q,  and the actuators receive tau = J^T u (41).
/// C_q is the Christoffel factorisation, so Properties 2-3 carry over to C. n = 3, l = 1.
/// The arm is its joint list (RobotModel::chain, 6 joints, from a URDF or converted from a DH
/// file at load time), evaluated by kinematics.hpp, crba.hpp and rnea.hpp; one code path for all.
#include <memory>

#include "systems/chain_terms.hpp"
#include "systems/mechanical_system.hpp"
#include "systems/robot_model.hpp"

namespace ofc::systems {

class Manipulator final : public MechanicalSystem {
 public:
  /// `model.chain` must be set (io sets it for every robot file) and have 6 joints; `friction`
  /// is what this instance applies (the plant) or compensates (a controller model).
  Manipulator(RobotModel model, Friction friction);

  /// The robot file as read (for a DH file also its table, which the C exporter still reads).
  const RobotModel& model() const { return model_; }
  /// The arm: its joint list, the one model every term below is computed from.
  const RobotChain& chain() const { return *chain_; }
  const Friction& friction() const { return friction_; }
  /// End-effector pose {p, Q} at joint angles q.
  void forward_kinematics(const Vector6d& q, Configuration& X) const;
  /// Operational-space Jacobian J(q) = blockdiag(I, R_ee^T) J_geometric (kinematics.hpp).
  Matrix6d J(const Vector6d& q) const;

  Layout layout() const override { return {3, 1}; }
  int coordinate_count() const override { return kArmJoints; }
  ChannelRange default_range(int) const override { return {-M_PI, M_PI, true}; }
  void configuration(const double* y, Configuration& X) const override;
  void align_coordinates(double*, const Configuration&) const override {}
  void velocity_from_rate(const double* y, const double* y_dot, Vec& v) const override;
  double min_singular_value(const double* y) const override;
  const RobotChain* joint_chain() const override { return chain_.get(); }
  const ChainFriction* joint_friction() const override { return &chain_friction_; }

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
  Vec rest_joints() const override { return Vec(chain_->q_rest); }

 private:
  void evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const;

  RobotModel model_;
  std::shared_ptr<const RobotChain> chain_;
  Friction friction_;
  ChainFriction chain_friction_;  ///< friction_ as the chain's per-joint law
  bool has_friction_;
};

}  // namespace ofc::systems
