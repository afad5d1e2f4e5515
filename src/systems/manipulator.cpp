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
  Matrix6d J_inv;  // from one LU factorisation per configuration, reused by every C(X, a)
};

Vector6d joints(const double* y) { return Eigen::Map<const Vector6d>(y); }

}  // namespace

Manipulator::Manipulator(RobotModel model, Friction friction)
    : dynamics_(std::move(model)), friction_(std::move(friction)),
      has_friction_(friction_.Fv.any() || friction_.Fc.any() || friction_.Fs.any()) {}

void Manipulator::forward_kinematics(const Vector6d& q, Configuration& X) const {
  KinematicTerms kin;
  dynamics_.kinematics().evaluate(q, kin);
  X.x = kin.p();
  X.Q[0] = Quaternion::from_rotation_matrix(kin.R_ee());
}

void Manipulator::configuration(const double* y, Configuration& X) const { forward_kinematics(joints(y), X); }

void Manipulator::velocity_from_rate(const double* y, const double* y_dot, Vec& v) const {
  v = dynamics_.kinematics().J(joints(y)) * Eigen::Map<const Vector6d>(y_dot);  // v = J qdot
}

double Manipulator::min_singular_value(const double* y) const {
  const Matrix6d J = dynamics_.kinematics().J(joints(y));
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
  // M_q qddot = tau - tau_f - C_q qdot - g_q, by the articulated-body algorithm (no M_q formed).
  Eigen::Map<Vector6d>(s_dot + kArmJoints) = dynamics_.forward_dynamics(q, qdot, tau);
}

void Manipulator::velocity(const double* s, Vec& v) const {
  v = dynamics_.kinematics().J(joints(s)) * Eigen::Map<const Vector6d>(s + kArmJoints);
}

void Manipulator::actuator_command(const double* y, const Vec& u, double* c) const {
  Eigen::Map<Vector6d>{c} = dynamics_.kinematics().J(joints(y)).transpose() * Vector6d(u);  // (41)
}

}  // namespace ofc::systems
