#include "systems/manipulator.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cassert>
#include <cmath>

#include "systems/crba.hpp"
#include "systems/forward_dynamics.hpp"
#include "systems/kinematics.hpp"
#include "systems/rnea.hpp"

namespace ofc::systems {

namespace {

/// The model at one joint configuration: the joint list's terms with dM/dq (for C_q(q, a)) and
/// the factorised J, so that C(X, a) for several a reuses them.
struct ManipulatorPoint final : ModelPoint {
  ChainTerms terms;
  Matrix6d J_inv;  // from one LU factorisation per configuration, reused by every C(X, a)
};

JointVec joints(const double* y) { return JointVec(Eigen::Map<const Vector6d>(y)); }

}  // namespace

Manipulator::Manipulator(RobotModel model, Friction friction)
    : model_(std::move(model)), chain_(model_.chain), friction_(std::move(friction)), chain_friction_(chain_friction(friction_)),
      has_friction_(friction_.any()) {
  assert(chain_ && chain_->n() == kArmJoints && "io converts every robot file to a 6-joint chain");
}

Matrix6d Manipulator::J(const Vector6d& q) const {
  ChainTerms t;
  kinematics(*chain_, JointVec(q), t);
  return Matrix6d(t.J);
}

void Manipulator::forward_kinematics(const Vector6d& q, Configuration& X) const {
  ChainTerms t;
  frames(*chain_, JointVec(q), t);  // the pose alone: no Jacobian
  X.x = t.p_ee;
  X.Q[0] = Quaternion::from_rotation_matrix(t.R_ee);
}

void Manipulator::configuration(const double* y, Configuration& X) const { forward_kinematics(Eigen::Map<const Vector6d>(y), X); }

void Manipulator::velocity_from_rate(const double* y, const double* y_dot, Vec& v) const {
  v = J(Eigen::Map<const Vector6d>(y)) * Eigen::Map<const Vector6d>(y_dot);  // v = J qdot
}

double Manipulator::min_singular_value(const double* y) const {
  const Matrix6d Jq = J(Eigen::Map<const Vector6d>(y));
  // sigma_min = 1 / ||J^-1||_2 and ||J^-1||_2 <= ||J^-1||_F <= sqrt(6) ||J^-1||_2: the LU bound
  // brackets sigma_min within a factor sqrt(6) for a fifth of an SVD's cost. Only when the
  // bracket does not settle a comparison with thresholds far below it is the SVD needed; callers
  // compare with ~1e-3 while the arm works at ~0.3, so report the exact value only close by.
  const Eigen::PartialPivLU<Matrix6d> lu(Jq);
  const double lower = 1.0 / lu.solve(Matrix6d::Identity()).norm();
  if (std::isfinite(lower) && lower > 0.05) return lower;  // a lower bound, far from any singularity
  return Eigen::JacobiSVD<Matrix6d>(Jq).singularValues()(kArmJoints - 1);
}

std::unique_ptr<ModelPoint> Manipulator::make_point() const { return std::make_unique<ManipulatorPoint>(); }

void Manipulator::evaluate(const double* y, ModelPoint& point) const { evaluate_at(y, point, DynamicsLevel::derivatives); }

void Manipulator::evaluate_inertia(const double* y, ModelPoint& point) const {
  evaluate_at(y, point, DynamicsLevel::mass_gravity);  // M_q, g_q and J are computed as by evaluate
}

void Manipulator::evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const {
  auto& pt = static_cast<ManipulatorPoint&>(point);
  crba(*chain_, joints(y), pt.terms, level);
  pt.terms.g_q = gravity_torque(*chain_, pt.terms);
  // J^-1 by one LU solve against I (6x6, fixed size): M, g, every C(X, a) and the friction
  // compensation all need it, so it is formed once per configuration.
  pt.J_inv = Matrix6d(pt.terms.J).partialPivLu().solve(Matrix6d::Identity());
  const Matrix6d& Jinv = pt.J_inv;
  pt.M = Jinv.transpose() * Matrix6d(pt.terms.M_q) * Jinv;
  pt.M = 0.5 * (pt.M + pt.M.transpose()).eval();  // exact symmetry for the LDLT of the observer
  pt.g = Jinv.transpose() * Vector6d(pt.terms.g_q);
}

void Manipulator::C(const ModelPoint& point, const Vec& a, Mat& C_out) const {
  const auto& pt = static_cast<const ManipulatorPoint&>(point);
  assert(pt.terms.level == DynamicsLevel::derivatives && "C after evaluate_inertia");
  const Matrix6d& Jinv = pt.J_inv;
  const JointVec qa = JointVec(Vector6d(Jinv * a));  // J^-1 a
  const Matrix6d inner =
      Matrix6d(christoffel(pt.terms, qa)) - Matrix6d(pt.terms.M_q) * Jinv * Matrix6d(jacobian_dot(pt.terms, qa));
  C_out = Jinv.transpose() * inner * Jinv;  // docs/model.md §1.1
}

void Manipulator::compensation(const ModelPoint& point, const Vec& v, Vec& f) const {
  if (!has_friction_) {
    f.setZero(6);
    return;
  }
  const auto& pt = static_cast<const ManipulatorPoint&>(point);
  const JointVec qdot(Vector6d(pt.J_inv * v));
  f = pt.J_inv.transpose() * Vector6d(chain_friction_torque(qdot, chain_friction_));  // J^-T tau_f(J^-1 v)
}

void Manipulator::rhs(double /*t*/, const double* s, const double* c, double* s_dot) const {
  const JointVec q = joints(s), qdot = joints(s + kArmJoints);
  JointVec tau = joints(c);
  if (has_friction_) tau -= chain_friction_torque(qdot, chain_friction_);
  Eigen::Map<Vector6d>{s_dot} = Vector6d(qdot);
  // M_q qddot = tau - tau_f - C_q qdot - g_q (forward_dynamics.hpp says why not aba.hpp).
  Eigen::Map<Vector6d>(s_dot + kArmJoints) = Vector6d(forward_dynamics(*chain_, q, qdot, tau));
}

void Manipulator::velocity(const double* s, Vec& v) const {
  v = J(Eigen::Map<const Vector6d>(s)) * Eigen::Map<const Vector6d>(s + kArmJoints);
}

void Manipulator::actuator_command(const double* y, const Vec& u, double* c) const {
  Eigen::Map<Vector6d>{c} = J(Eigen::Map<const Vector6d>(y)).transpose() * Vector6d(u);  // (41)
}

void Manipulator::input_from_command(const double* y, const double* c, Vec& u) const {
  u = J(Eigen::Map<const Vector6d>(y)).transpose().partialPivLu().solve(Eigen::Map<const Vector6d>(c));  // (41) inverted
}

JointInfo Manipulator::joint(int j) const {
  const ChainJoint& jt = chain_->joints[static_cast<std::size_t>(j)];
  return {"joint " + std::to_string(j + 1), jt.lower, jt.upper};
}

}  // namespace ofc::systems
