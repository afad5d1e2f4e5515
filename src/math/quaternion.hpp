#pragma once
/// Unit quaternions of the paper's Appendix A.
///
/// Storage is scalar first, Q = {eta, eps} = [eta, e1, e2, e3]. A quaternion Q_a maps vectors of
/// frame a to the reference (base) frame: R(Q_a) = R_a^0. The product is Hamilton's (A3), so that
/// R(Q_a^-1 * Q_b) = R_a^T R_b. Eigen's `Quaterniond` stores (x, y, z, w) in `coeffs()` but takes
/// (w, x, y, z) in its constructor: `to_eigen` / `from_eigen` are the only conversions.
#include "math/types.hpp"

namespace ofc {

struct Quaternion {
  double eta = 1.0;                 ///< scalar part
  Vector3d eps = Vector3d::Zero();  ///< vector part

  Quaternion() = default;
  Quaternion(double eta_, const Vector3d& eps_) : eta(eta_), eps(eps_) {}
  /// From [eta, e1, e2, e3].
  static Quaternion from_vector(const Eigen::Vector4d& v) { return {v(0), v.tail<3>()}; }
  Eigen::Vector4d to_vector() const { return {eta, eps(0), eps(1), eps(2)}; }

  static Quaternion identity() { return {}; }
  /// Rotation by `angle` [rad] about the unit `axis` (A1).
  static Quaternion from_angle_axis(double angle, const Vector3d& axis);
  /// Shepperd's method via Eigen (robust at every angle).
  static Quaternion from_rotation_matrix(const Matrix3d& R);

  double norm() const { return std::sqrt(eta * eta + eps.squaredNorm()); }
  Quaternion normalized() const;
  Quaternion inverse() const { return {eta, -eps}; }  ///< conjugate: the inverse of a unit quaternion
  double dot(const Quaternion& o) const { return eta * o.eta + eps.dot(o.eps); }
  Quaternion operator-() const { return {-eta, -eps}; }
  /// The same rotation in the hemisphere of `ref` (this . ref >= 0); docs/model.md §3.
  Quaternion in_hemisphere_of(const Quaternion& ref) const { return dot(ref) < 0.0 ? -*this : *this; }

  /// R(Q) = (eta^2 - eps'eps) I + 2 eps eps' + 2 eta S(eps): maps frame coordinates to base.
  Matrix3d rotation_matrix() const;
};

/// Hamilton product (A3): {ea eb - pa'pb, ea pb + eb pa + pa x pb}.
Quaternion operator*(const Quaternion& a, const Quaternion& b);

Eigen::Quaterniond to_eigen(const Quaternion& q);
Quaternion from_eigen(const Eigen::Quaterniond& q);

/// S(w): the skew-symmetric matrix with S(w) b = w x b.
inline Matrix3d skew(const Vector3d& w) {
  Matrix3d S;
  S << 0.0, -w(2), w(1), w(2), 0.0, -w(0), -w(1), w(0), 0.0;
  return S;
}

/// E_3(eta, eps) = eta I - S(eps) (A6).
inline Matrix3d E3(double eta, const Vector3d& eps) { return eta * Matrix3d::Identity() - skew(eps); }

/// Quaternion propagation (A4)-(A5) of Q~_ba = Q_a^-1 * Q_b for the relative angular velocity
/// w~ = R_a^T (w_b^0 - w_a^0) expressed in frame a: returns {eta_dot, eps_dot}.
inline Quaternion propagation(const Quaternion& q, const Vector3d& w_rel) {
  return {-0.5 * q.eps.dot(w_rel), 0.5 * E3(q.eta, q.eps) * w_rel};  // (A4), (A5)
}

/// Time derivative of Q under a base-frame angular velocity w0: Qdot = 1/2 {0, w0} * Q.
inline Quaternion derivative_base_rate(const Quaternion& q, const Vector3d& w0) {
  return propagation(q, w0);  // {0,w0}*Q = {-w0'eps, eta w0 + w0 x eps} = {-eps'w0, E3 w0}
}

/// Time derivative of Q under a body-frame angular velocity w: Qdot = 1/2 Q * {0, w}.
inline Quaternion derivative_body_rate(const Quaternion& q, const Vector3d& w) {
  return {-0.5 * q.eps.dot(w), 0.5 * (q.eta * w + q.eps.cross(w))};
}

/// Body-frame angular velocity from a quaternion and its derivative, the inverse of
/// `derivative_body_rate` (38): w = 2 (E_3(eta, eps) eps_dot - eps eta_dot).
inline Vector3d body_rate_from_derivative(const Quaternion& q, const Quaternion& q_dot) {
  return 2.0 * (E3(q.eta, q.eps) * q_dot.eps - q.eps * q_dot.eta);  // (38)
}

}  // namespace ofc
