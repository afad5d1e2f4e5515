#pragma once
/// A serial arm tracked in joint space (docs/model.md §1.2): the class R^n with l = 0, X = q,
/// v = qdot, any number of joints. The model (5) is the joint-space model itself:
///   M = M_q(q), C(X, a) = C_q(q, a) (Christoffel), g = g_q(q), and the command is tau = u.
/// Plant: M_q qddot + C_q qdot + g_q + tau_f(qdot) = tau, s = [q; qdot].
#include "systems/chain_terms.hpp"
#include "systems/mechanical_system.hpp"

namespace ofc::systems {

class JointSpaceArm final : public MechanicalSystem {
 public:
  /// `friction` is what this instance applies (the plant) or compensates (a controller model).
  JointSpaceArm(RobotChain chain, ChainFriction friction);

  /// The arm: its joint list, evaluated by crba.hpp and rnea.hpp.
  const RobotChain& chain() const { return chain_; }
  int joints() const { return n_; }

  Layout layout() const override { return {n_, 0}; }
  int coordinate_count() const override { return n_; }
  ChannelRange default_range(int) const override { return {-M_PI, M_PI, true}; }
  void configuration(const double* y, Configuration& X) const override;
  void align_coordinates(double*, const Configuration&) const override {}
  void velocity_from_rate(const double* y, const double* y_dot, Vec& v) const override;
  const RobotChain* joint_chain() const override { return &chain_; }
  const ChainFriction* joint_friction() const override { return &friction_; }

  std::unique_ptr<ModelPoint> make_point() const override;
  void evaluate(const double* y, ModelPoint& point) const override;
  void evaluate_inertia(const double* y, ModelPoint& point) const override;
  void C(const ModelPoint& point, const Vec& a, Mat& C_out) const override;
  void compensation(const ModelPoint& point, const Vec& v, Vec& f) const override;

  int state_size() const override { return 2 * n_; }
  int actuator_count() const override { return n_; }
  void rhs(double t, const double* s, const double* c, double* s_dot) const override;
  void velocity(const double* s, Vec& v) const override;
  void normalise(double*) const override {}
  void actuator_command(const double* y, const Vec& u, double* c) const override;
  bool logs_actuator_command() const override { return true; }
  int joint_count() const override { return n_; }
  JointInfo joint(int j) const override {
    const auto& jt = chain().joints[static_cast<std::size_t>(j)];
    return {jt.name, jt.lower, jt.upper};
  }
  Vec rest_joints() const override { return Vec(chain().q_rest); }
  bool joint_space() const override { return true; }

 private:
  void evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const;

  RobotChain chain_;
  ChainFriction friction_;
  int n_;
  bool has_friction_;
};

}  // namespace ofc::systems
