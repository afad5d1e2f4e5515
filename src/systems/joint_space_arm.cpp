#include "systems/joint_space_arm.hpp"

#include <cassert>
#include <utility>

#include "systems/crba.hpp"
#include "systems/forward_dynamics.hpp"
#include "systems/rnea.hpp"

namespace ofc::systems {

namespace {

struct JointPoint final : ModelPoint {
  ChainTerms terms;
};

}  // namespace

JointSpaceArm::JointSpaceArm(RobotChain chain, ChainFriction friction)
    : chain_(std::move(chain)), friction_(std::move(friction)), n_(chain_.n()), has_friction_(friction_.any()) {
  assert(2 * n_ <= kMaxState && n_ <= kMaxP);
}

void JointSpaceArm::configuration(const double* y, Configuration& X) const { X.x = Eigen::Map<const Vec>(y, n_); }

void JointSpaceArm::velocity_from_rate(const double*, const double* y_dot, Vec& v) const {
  v = Eigen::Map<const Vec>(y_dot, n_);  // v = qdot
}

std::unique_ptr<ModelPoint> JointSpaceArm::make_point() const { return std::make_unique<JointPoint>(); }

void JointSpaceArm::evaluate(const double* y, ModelPoint& point) const { evaluate_at(y, point, DynamicsLevel::derivatives); }

void JointSpaceArm::evaluate_inertia(const double* y, ModelPoint& point) const {
  evaluate_at(y, point, DynamicsLevel::mass_gravity);
}

void JointSpaceArm::evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const {
  auto& pt = static_cast<JointPoint&>(point);
  crba(chain_, JointVec(Eigen::Map<const JointVec>(y, n_)), pt.terms, level);
  pt.terms.g_q = gravity_torque(chain_, pt.terms);
  pt.M = pt.terms.M_q;
  pt.g = pt.terms.g_q;
}

void JointSpaceArm::C(const ModelPoint& point, const Vec& a, Mat& C_out) const {
  const auto& pt = static_cast<const JointPoint&>(point);
  assert(pt.terms.level == DynamicsLevel::derivatives && "C after evaluate_inertia");
  C_out = christoffel(pt.terms, JointVec(a));
}

void JointSpaceArm::compensation(const ModelPoint&, const Vec& v, Vec& f) const {
  if (!has_friction_) {
    f.setZero(n_);
    return;
  }
  f = chain_friction_torque(JointVec(v), friction_);
}

void JointSpaceArm::rhs(double, const double* s, const double* c, double* s_dot) const {
  const JointVec q = Eigen::Map<const JointVec>(s, n_), qdot = Eigen::Map<const JointVec>(s + n_, n_);
  JointVec tau = Eigen::Map<const JointVec>(c, n_);
  if (has_friction_) tau -= chain_friction_torque(qdot, friction_);
  Eigen::Map<JointVec>(s_dot, n_) = qdot;
  Eigen::Map<JointVec>(s_dot + n_, n_) = forward_dynamics(chain_, q, qdot, tau);
}

void JointSpaceArm::velocity(const double* s, Vec& v) const { v = Eigen::Map<const Vec>(s + n_, n_); }

void JointSpaceArm::actuator_command(const double*, const Vec& u, double* c) const {
  Eigen::Map<JointVec>(c, n_) = u;  // tau = u in joint space
}

}  // namespace ofc::systems
