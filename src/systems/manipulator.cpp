#include "systems/manipulator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cassert>
#include <cmath>

namespace ofc::systems {

namespace {

/// The model at one joint configuration: the joint-space terms with dM/dq (for C_q(q, a)) and
/// the factorised J, so that C(X, a) for several a reuses them.
struct ManipulatorPoint final : ModelPoint {
  DynamicTerms dyn;
  ChainTerms chain;  // a URDF robot's terms (then dyn is unused)
  Matrix6d J_inv;  // from one LU factorisation per configuration, reused by every C(X, a)
};

Vector6d joints(const double* y) { return Eigen::Map<const Vector6d>(y); }

}  // namespace

Manipulator::Manipulator(RobotModel model, Friction friction)
    : dynamics_(std::move(model)), friction_(std::move(friction)),
      has_friction_(friction_.Fv.any() || friction_.Fc.any() || friction_.Fs.any()) {
  if (const auto& c = dynamics_.model().chain) {
    assert(c->n() == kArmJoints);
    chain_ = std::make_shared<const ChainDynamics>(*c);
  }
}

Matrix6d Manipulator::J_of(const Vector6d& q) const {
  if (!chain_) return dynamics_.kinematics().J(q);
  ChainTerms t;
  chain_->kinematics(JointVec(q), t);
  return Matrix6d(t.J);
}

void Manipulator::forward_kinematics(const Vector6d& q, Configuration& X) const {
  if (chain_) {
    ChainTerms t;
    chain_->kinematics(JointVec(q), t);
    X.x = t.p_ee;
    X.Q[0] = Quaternion::from_rotation_matrix(t.R_ee);
    return;
  }
  KinematicTerms kin;
  dynamics_.kinematics().evaluate(q, kin);
  X.x = kin.p();
  X.Q[0] = Quaternion::from_rotation_matrix(kin.R_ee());
}

void Manipulator::configuration(const double* y, Configuration& X) const { forward_kinematics(joints(y), X); }

void Manipulator::velocity_from_rate(const double* y, const double* y_dot, Vec& v) const {
  v = J_of(joints(y)) * Eigen::Map<const Vector6d>(y_dot);  // v = J qdot
}

double Manipulator::min_singular_value(const double* y) const {
  const Matrix6d J = J_of(joints(y));
  // sigma_min = 1 / ||J^-1||_2 and ||J^-1||_2 <= ||J^-1||_F <= sqrt(6) ||J^-1||_2: the LU bound
  // brackets sigma_min within a factor sqrt(6) for a fifth of an SVD's cost. Only when the
  // bracket does not settle a comparison with thresholds far below it is the SVD needed; callers
  // compare with ~1e-3 while the arm works at ~0.3, so report the exact value only close by.
  const Eigen::PartialPivLU<Matrix6d> lu(J);
  const double lower = 1.0 / lu.solve(Matrix6d::Identity()).norm();
  if (std::isfinite(lower) && lower > 0.05) return lower;  // a lower bound, far from any singularity
  return Eigen::JacobiSVD<Matrix6d>(J).singularValues()(kArmJoints - 1);
}

std::unique_ptr<ModelPoint> Manipulator::make_point() const { return std::make_unique<ManipulatorPoint>(); }

void Manipulator::evaluate(const double* y, ModelPoint& point) const {
  evaluate_at(y, point, DynamicsLevel::derivatives);
}

void Manipulator::evaluate_inertia(const double* y, ModelPoint& point) const {
  evaluate_at(y, point, DynamicsLevel::mass_gravity);  // M_q, g_q and J are computed as by evaluate
}

void Manipulator::evaluate_at(const double* y, ModelPoint& point, DynamicsLevel level) const {
  auto& pt = static_cast<ManipulatorPoint&>(point);
  if (chain_) {
    chain_->evaluate(JointVec(joints(y)), pt.chain, level);
    pt.J_inv = Matrix6d(pt.chain.J).partialPivLu().solve(Matrix6d::Identity());
    const Matrix6d& Jinv = pt.J_inv;
    pt.M = Jinv.transpose() * Matrix6d(pt.chain.M_q) * Jinv;
    pt.M = 0.5 * (pt.M + pt.M.transpose()).eval();
    pt.g = Jinv.transpose() * Vector6d(pt.chain.g_q);
    return;
  }
  dynamics_.evaluate(joints(y), pt.dyn, level);
  // J^-1 by one LU solve against I (6x6, fixed size): M, g, every C(X, a) and the friction
  // compensation all need it, so it is formed once per configuration.
  pt.J_inv = pt.dyn.kin.J.partialPivLu().solve(Matrix6d::Identity());
  const Matrix6d& Jinv = pt.J_inv;
  pt.M = Jinv.transpose() * pt.dyn.M_q * Jinv;
  pt.M = 0.5 * (pt.M + pt.M.transpose()).eval();  // exact symmetry for the LDLT of the observer
  pt.g = Jinv.transpose() * pt.dyn.g_q;
}

void Manipulator::C(const ModelPoint& point, const Vec& a, Mat& C_out) const {
  const auto& pt = static_cast<const ManipulatorPoint&>(point);
  if (chain_) {
    const Matrix6d& Jinv = pt.J_inv;
    const JointVec qa = JointVec(Vector6d(Jinv * a));
    const Matrix6d inner = Matrix6d(ChainDynamics::C_q(pt.chain, qa)) -
                           Matrix6d(pt.chain.M_q) * Jinv * Matrix6d(ChainDynamics::Jdot(pt.chain, qa));
    C_out = Jinv.transpose() * inner * Jinv;
    return;
  }
  assert(pt.dyn.level == DynamicsLevel::derivatives && "C after evaluate_inertia");
  const Matrix6d& Jinv = pt.J_inv;
  const Vector6d qa = Jinv * a;  // J^-1 a
  const Matrix6d inner = RobotDynamics::C_q(pt.dyn, qa) - pt.dyn.M_q * Jinv * RobotDynamics::Jdot(pt.dyn, qa);
  C_out = Jinv.transpose() * inner * Jinv;  // docs/model.md §1.1
}

void Manipulator::compensation(const ModelPoint& point, const Vec& v, Vec& f) const {
  if (!has_friction_) {
    f.setZero(6);
    return;
  }
  const auto& pt = static_cast<const ManipulatorPoint&>(point);
  f = pt.J_inv.transpose() * friction_torque(pt.J_inv * v, friction_);  // J^-T tau_f(J^-1 v)
}

void Manipulator::rhs(double /*t*/, const double* s, const double* c, double* s_dot) const {
  const Vector6d q = joints(s), qdot = Eigen::Map<const Vector6d>(s + kArmJoints);
  Vector6d tau = Eigen::Map<const Vector6d>(c);
  if (has_friction_) tau -= friction_torque(qdot, friction_);
  Eigen::Map<Vector6d>{s_dot} = qdot;
  if (chain_) {
    Eigen::Map<Vector6d>(s_dot + kArmJoints) = Vector6d(chain_->forward_dynamics(JointVec(q), JointVec(qdot), JointVec(tau)));
    return;
  }
  // M_q qddot = tau - tau_f - C_q qdot - g_q, by the articulated-body algorithm (no M_q formed).
  Eigen::Map<Vector6d>(s_dot + kArmJoints) = dynamics_.forward_dynamics(q, qdot, tau);
}

void Manipulator::velocity(const double* s, Vec& v) const {
  v = J_of(joints(s)) * Eigen::Map<const Vector6d>(s + kArmJoints);
}

void Manipulator::actuator_command(const double* y, const Vec& u, double* c) const {
  Eigen::Map<Vector6d>{c} = J_of(joints(y)).transpose() * Vector6d(u);  // (41)
}

void Manipulator::input_from_command(const double* y, const double* c, Vec& u) const {
  u = J_of(joints(y)).transpose().partialPivLu().solve(Eigen::Map<const Vector6d>(c));  // (41) inverted
}

JointInfo Manipulator::joint(int j) const {
  const JointLimits& lim = dynamics_.model().limits;  // a URDF robot's limits are copied here too
  return {"joint " + std::to_string(j + 1), lim.lower(j), lim.upper(j)};
}

}  // namespace ofc::systems
