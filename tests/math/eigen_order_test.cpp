// math/eigen_order.hpp against Eigen itself (the independent implementation it stands for): the
// hand-written 3 x 3 products must give Eigen's bits exactly, since the arm's kinematics and
// inertias use them in place of Eigen's and every output must stay byte-identical
// (scripts/compare_outputs.sh). Random entries of both signs and mixed magnitudes make every
// summation order visible: a left-to-right row 2 differs from Eigen's x0 + (x1 + x2) in about a
// third of the entries. Break tried: row 2 of mul(A, B) summed left to right fails
// EigenOrder.MatrixProductMatchesEigen.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "math/eigen_order.hpp"

namespace ofc {
namespace {

Matrix3d random_matrix3(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-3.0, 3.0);
  Matrix3d A;
  for (int i = 0; i < 9; ++i) A.data()[i] = u(rng) * std::pow(10.0, e(rng));
  return A;
}

TEST(EigenOrder, MatrixProductMatchesEigen) {
  std::mt19937_64 rng(29);
  for (int k = 0; k < 2000; ++k) {
    const Matrix3d A = random_matrix3(rng), B = random_matrix3(rng);
    Matrix3d ref;
    ref.noalias() = A * B;
    const Matrix3d C = eigen_order::mul(A, B);
    for (int i = 0; i < 9; ++i) ASSERT_EQ(C.data()[i], ref.data()[i]) << "sample " << k << " entry " << i;
  }
}

TEST(EigenOrder, TransposedProductMatchesEigen) {
  std::mt19937_64 rng(30);
  for (int k = 0; k < 2000; ++k) {
    const Matrix3d A = random_matrix3(rng), B = random_matrix3(rng);
    Matrix3d ref;
    ref.noalias() = A * B.transpose();
    const Matrix3d C = eigen_order::mul_transposed(A, B);
    for (int i = 0; i < 9; ++i) ASSERT_EQ(C.data()[i], ref.data()[i]) << "sample " << k << " entry " << i;
    // R I R^T as link_inertias forms it: the product of a product.
    Matrix3d ref3;
    ref3.noalias() = A * B * A.transpose();
    const Matrix3d C3 = eigen_order::mul_transposed(eigen_order::mul(A, B), A);
    for (int i = 0; i < 9; ++i) ASSERT_EQ(C3.data()[i], ref3.data()[i]) << "sample " << k << " entry " << i;
  }
}

TEST(EigenOrder, MatrixVectorProductMatchesEigen) {
  std::mt19937_64 rng(31);
  for (int k = 0; k < 2000; ++k) {
    const Matrix3d A = random_matrix3(rng), B = random_matrix3(rng);
    const Vector3d v = B.col(0), o = B.col(1);
    const Vector3d ref = A * v;
    const Vector3d w = eigen_order::mul(A, v);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(w(i), ref(i)) << "sample " << k << " row " << i;
    const Vector3d sum = o + A * v;  // the form of kinematics.cpp: a point plus a rotated offset
    const Vector3d mine = o + eigen_order::mul(A, v);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(mine(i), sum(i)) << "sample " << k << " row " << i;
  }
}

}  // namespace
}  // namespace ofc
