#include "math/quaternion.hpp"

#include <cmath>

namespace ofc {

Quaternion Quaternion::from_angle_axis(double angle, const Vector3d& axis) {
  return {std::cos(0.5 * angle), std::sin(0.5 * angle) * axis.normalized()};  // (A1)
}

Quaternion Quaternion::from_rotation_matrix(const Matrix3d& R) {
  // Eigen's conversion is Shepperd's branch-on-largest-diagonal method: no loss near pi.
  return from_eigen(Eigen::Quaterniond(R));
}

Quaternion Quaternion::normalized() const {
  const double n = norm();
  return {eta / n, eps / n};
}

Matrix3d Quaternion::rotation_matrix() const {
  return (eta * eta - eps.squaredNorm()) * Matrix3d::Identity() + 2.0 * eps * eps.transpose() + 2.0 * eta * skew(eps);
}

Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.eta * b.eta - a.eps.dot(b.eps), a.eta * b.eps + b.eta * a.eps + a.eps.cross(b.eps)};  // (A3)
}

Eigen::Quaterniond to_eigen(const Quaternion& q) {
  return Eigen::Quaterniond(q.eta, q.eps(0), q.eps(1), q.eps(2));  // constructor order (w, x, y, z)
}

Quaternion from_eigen(const Eigen::Quaterniond& q) { return {q.w(), q.vec()}; }

}  // namespace ofc
