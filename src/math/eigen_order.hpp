#pragma once
/// 3 x 3 products summed in the order of Eigen 3.4's fixed-size lazy product with SSE2 (the one
/// `Matrix3d * Matrix3d` and `Matrix3d * Vector3d` use): rows 0 and 1 form one packet and are
/// summed left to right, row 2 takes the scalar reduction x0 + (x1 + x2). So these give the same
/// bits as the Eigen expressions they stand for (tests/math/eigen_order_test.cpp compares them on
/// random matrices). Hand-written, not Eigen's, for speed only: at -O2 gcc emits Eigen's 3 x 3
/// products as out-of-line loops, which were a sixth of an arm run's instructions (the joint
/// frames and link inertias of systems/kinematics.cpp and crba.cpp, docs/arm_speed.md).
/// The exported C repeats the same order (src/export/templates/common.c.in, mul3).
#include "math/types.hpp"

namespace ofc::eigen_order {

/// A v, as Eigen's `A * v`.
inline Vector3d mul(const Matrix3d& A, const Vector3d& v) {
  return {A(0, 0) * v(0) + A(0, 1) * v(1) + A(0, 2) * v(2), A(1, 0) * v(0) + A(1, 1) * v(1) + A(1, 2) * v(2),
          A(2, 0) * v(0) + (A(2, 1) * v(1) + A(2, 2) * v(2))};
}

/// A B, as Eigen's `A * B`.
inline Matrix3d mul(const Matrix3d& A, const Matrix3d& B) {
  Matrix3d C;
  for (int c = 0; c < 3; ++c) {
    C(0, c) = A(0, 0) * B(0, c) + A(0, 1) * B(1, c) + A(0, 2) * B(2, c);
    C(1, c) = A(1, 0) * B(0, c) + A(1, 1) * B(1, c) + A(1, 2) * B(2, c);
    C(2, c) = A(2, 0) * B(0, c) + (A(2, 1) * B(1, c) + A(2, 2) * B(2, c));
  }
  return C;
}

/// A B^T, as Eigen's `A * B.transpose()`.
inline Matrix3d mul_transposed(const Matrix3d& A, const Matrix3d& B) {
  Matrix3d C;
  for (int c = 0; c < 3; ++c) {
    C(0, c) = A(0, 0) * B(c, 0) + A(0, 1) * B(c, 1) + A(0, 2) * B(c, 2);
    C(1, c) = A(1, 0) * B(c, 0) + A(1, 1) * B(c, 1) + A(1, 2) * B(c, 2);
    C(2, c) = A(2, 0) * B(c, 0) + (A(2, 1) * B(c, 1) + A(2, 2) * B(c, 2));
  }
  return C;
}

}  // namespace ofc::eigen_order
