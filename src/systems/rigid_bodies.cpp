#include "systems/rigid_bodies.hpp"

#include "math/inertia.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

namespace ofc::systems {

RigidBodies::RigidBodies(std::vector<RigidBodyParameters> bodies, bool translation)
    : bodies_(std::move(bodies)), translation_(translation) {
  const int k = static_cast<int>(bodies_.size());
  if (k < 1 || k > kMaxL || (translation_ ? 6 * k : 3 * k) > kMaxP)
    throw std::invalid_argument("rigid bodies: between 1 and " + std::to_string(kMaxP / 6) + " translating or " +
                                std::to_string(kMaxL) + " rotating bodies");
  layout_ = {translation_ ? 3 * k : 0, k};
  for (const auto& b : bodies_) {
    if (!symmetric_positive_definite(b.inertia))
      throw std::invalid_argument("rigid bodies: inertia must be finite, symmetric and positive definite");
    if (translation_ && !(b.mass > 0.0 && std::isfinite(b.mass)))
      throw std::invalid_argument("rigid bodies: mass must be positive");
    inertia_inverse_.push_back(Eigen::LLT<Matrix3d>(b.inertia).solve(Matrix3d::Identity()));
  }
}

ChannelRange RigidBodies::default_range(int channel) const {
  if (channel < layout_.n) return {0.0, 0.0, false};  // positions: no natural full scale
  return {-1.0, 1.0, true};                           // quaternion components
}

void RigidBodies::configuration(const double* y, Configuration& X) const {
  X.x = Eigen::Map<const Vec>(y, layout_.n);
  for (int i = 0; i < layout_.l; ++i)
    X.Q[i] = Quaternion::from_vector(Eigen::Map<const Eigen::Vector4d>(y + quaternion_offset(i))).normalized();
}

void RigidBodies::align_coordinates(double* y, const Configuration& X_d) const {
  for (int i = 0; i < layout_.l; ++i) {
    Eigen::Map<Eigen::Vector4d> q(y + quaternion_offset(i));
    if (q.dot(X_d.Q[i].to_vector()) < 0.0) q = -q;
  }
}

void RigidBodies::velocity_from_rate(const double* y, const double* y_dot, Vec& v) const {
  v.resize(layout_.p());
  v.head(layout_.n) = Eigen::Map<const Vec>(y_dot, layout_.n);
  for (int i = 0; i < layout_.l; ++i) {
    const Eigen::Vector4d q = Eigen::Map<const Eigen::Vector4d>(y + quaternion_offset(i));
    const double n = q.norm();
    const Quaternion Q = Quaternion::from_vector(q / n);
    const Quaternion Q_dot = Quaternion::from_vector(Eigen::Map<const Eigen::Vector4d>(y_dot + quaternion_offset(i)) / n);
    v.segment<3>(layout_.n + 3 * i) = body_rate_from_derivative(Q, Q_dot);  // (38)
  }
}

std::unique_ptr<ModelPoint> RigidBodies::make_point() const { return std::make_unique<ModelPoint>(); }

void RigidBodies::evaluate(const double* /*y*/, ModelPoint& point) const {
  const int p = layout_.p();
  point.M.setZero(p, p);
  point.g.setZero(p);
  for (int i = 0; i < layout_.l; ++i) {
    if (translation_) point.M.block<3, 3>(3 * i, 3 * i) = bodies_[i].mass * Matrix3d::Identity();
    point.M.block<3, 3>(layout_.n + 3 * i, layout_.n + 3 * i) = bodies_[i].inertia;
  }
}

void RigidBodies::C(const ModelPoint& /*point*/, const Vec& a, Mat& C_out) const {
  const int p = layout_.p();
  C_out.setZero(p, p);
  for (int i = 0; i < layout_.l; ++i) {
    const int o = layout_.n + 3 * i;
    C_out.block<3, 3>(o, o) = -skew(bodies_[i].inertia * a.segment<3>(o));  // (34): C(w) = -S(M w)
  }
}

void RigidBodies::rhs(double /*t*/, const double* s, const double* c, double* s_dot) const {
  const int n = layout_.n, nc = coordinate_count();
  const double* v = s + nc;
  double* v_dot = s_dot + nc;
  for (int j = 0; j < n; ++j) s_dot[j] = v[j];
  for (int i = 0; i < layout_.l; ++i) {
    if (translation_)
      for (int j = 0; j < 3; ++j) v_dot[3 * i + j] = c[3 * i + j] / bodies_[i].mass;
    const Quaternion Q = Quaternion::from_vector(Eigen::Map<const Eigen::Vector4d>(s + quaternion_offset(i)));
    const Vector3d w = Eigen::Map<const Vector3d>(v + n + 3 * i);
    Eigen::Map<Eigen::Vector4d>(s_dot + quaternion_offset(i)) = derivative_body_rate(Q, w).to_vector();
    const Vector3d u = Eigen::Map<const Vector3d>(c + n + 3 * i);
    Eigen::Map<Vector3d>(v_dot + n + 3 * i) = inertia_inverse_[i] * (u + (bodies_[i].inertia * w).cross(w));  // (34)
  }
}

void RigidBodies::velocity(const double* s, Vec& v) const { v = Eigen::Map<const Vec>(s + coordinate_count(), layout_.p()); }

void RigidBodies::normalise(double* s) const {
  for (int i = 0; i < layout_.l; ++i) Eigen::Map<Eigen::Vector4d>(s + quaternion_offset(i)).normalize();
}

void RigidBodies::actuator_command(const double* /*y*/, const Vec& u, double* c) const { Eigen::Map<Vec>(c, layout_.p()) = u; }

std::vector<int> RigidBodies::quaternion_blocks() const {
  std::vector<int> offsets;
  for (int i = 0; i < layout_.l; ++i) offsets.push_back(quaternion_offset(i));
  return offsets;
}

bool RigidBodies::coordinates_from_configuration(const Configuration& X, double* y) const {
  for (int i = 0; i < body_count(); ++i) {
    if (translation_)
      for (int k = 0; k < 3; ++k) y[3 * i + k] = X.x(3 * i + k);
    const Eigen::Vector4d q = X.Q[i].to_vector();
    for (int k = 0; k < 4; ++k) y[quaternion_offset(i) + k] = q(k);
  }
  return true;
}

std::optional<double> RigidBodies::uniform_C_bound() const {
  // C(X, a) = blockdiag(0, -S(M_i a_i)) and ||S(M_i a_i)|| = ||M_i a_i|| <= eig_max(M_i) ||a_i||.
  double c = 0.0;
  for (const auto& b : bodies_) c = std::max(c, Eigen::SelfAdjointEigenSolver<Matrix3d>(b.inertia).eigenvalues().maxCoeff());
  return c;
}

}  // namespace ofc::systems
