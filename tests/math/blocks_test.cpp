// The block-diagonal operators of R^n x SO(3)^l against their p x p matrices and per-body forms.
#include "math/blocks.hpp"

#include <gtest/gtest.h>

#include "support/random.hpp"

namespace ofc {
namespace {

TEST(Blocks, StackedOperatorsEqualTheirBlockDiagonalMatrices) {
  test::Random rnd(21);
  const int n = 3, l = 3, p = n + 3 * l;
  Quaternions Q;
  for (int i = 0; i < l; ++i) Q[i] = rnd.quaternion();
  Vec x(p), w(3 * l);
  for (int j = 0; j < p; ++j) x(j) = rnd.uniform();
  for (int j = 0; j < 3 * l; ++j) w(j) = rnd.uniform();
  // (A8)-(A9) as matrices.
  Vec eta_dot, eps_dot;
  stacked_propagation(Q, l, w, eta_dot, eps_dot);
  EXPECT_LT((eps_dot - 0.5 * E_matrix(Q, l) * w).norm(), 1e-15);
  EXPECT_LT((eta_dot + 0.5 * N_matrix(Q, l) * w).norm(), 1e-15);
  // (25): A = diag{I_n, E/2}.
  Mat A = Mat::Zero(p, p);
  A.topLeftCorner(n, n).setIdentity();
  A.bottomRightCorner(3 * l, 3 * l) = 0.5 * E_matrix(Q, l);
  EXPECT_LT((apply_A(Q, n, l, x) - A * x).norm(), 1e-15);
  // (9): S_O(w) = diag{O_n, S(w_1), ..., S(w_l)}.
  Mat S_O = Mat::Zero(p, p);
  for (int i = 0; i < l; ++i) S_O.block<3, 3>(n + 3 * i, n + 3 * i) = skew(w.segment<3>(3 * i));
  EXPECT_LT((apply_S_O(w, n, l, x) - S_O * x).norm(), 1e-15);
  // With the skew structure, x' S_O(w) x = 0: S_O never does work.
  EXPECT_NEAR(x.dot(apply_S_O(w, n, l, x)), 0.0, 1e-15);
}

}  // namespace
}  // namespace ofc
