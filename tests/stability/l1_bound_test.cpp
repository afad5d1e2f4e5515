// The l1 (peak-to-peak) bound of stability/l1_bound.hpp against closed forms: a deadbeat and an
// overdamped PD law on a double integrator under a zero-order hold (the impulse response from
// the position measurement error written out from the poles by hand), a Jordan block with a slow
// mode (the tail certificate), and the attaining sign sequence run through the recursion.
// Deliberate breaks seen failing: the l1 bound scaled by 0.97 (ClosedFormDeadbeat...,
// ClosedFormOverdamped..., SlowJordanBlock...), the certified tail dropped (bound = partial:
// ClosedFormOverdamped..., SlowJordanBlock...).
#include "stability/l1_bound.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

namespace ofc::stability {
namespace {

/// The ZOH double integrator x = [p; v], u = -kp (p + w) - kd v (w: the position measurement
/// error): A = Ad - Bd [kp kd], B = -Bd kp.
void pd_double_integrator(double T, double kp, double kd, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  Eigen::Matrix2d Ad;
  Ad << 1, T, 0, 1;
  const Eigen::Vector2d Bd(T * T / 2, T);
  A = Ad - Bd * Eigen::RowVector2d(kp, kd);
  B = -Bd * kp;
}

TEST(L1Bound, ClosedFormDeadbeatPdLaw) {
  // kp = 1/T^2, kd = 3/(2T) place both poles at 0 (A^2 = 0, by hand): the position's impulse
  // response is h_0 = -T^2/2 kp = -1/2, h_1 = -1/2, then 0, so b = wbar exactly, no tail.
  const double T = 0.01;
  Eigen::MatrixXd A, B;
  pd_double_integrator(T, 1 / (T * T), 1.5 / T, A, B);
  const Eigen::VectorXd wbar = Eigen::VectorXd::Constant(1, 0.003);
  const auto b = l1_bounds(A, B, Eigen::RowVector2d(1, 0), wbar);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].bound, 0.003, 1e-12);  // round-off only: A^2 is 0 to 1e-16
  // velocity: h_0 = -T kp = -1/T, h_1 = (A B)_2 = 1/T: b = 2/T wbar
  EXPECT_NEAR(l1_bounds(A, B, Eigen::RowVector2d(0, 1), wbar)[0].bound, 2 / T * 0.003, 1e-9);
}

TEST(L1Bound, ClosedFormOverdampedPdLaw) {
  // Real poles 0 < z2 < z1 < 1: h_k = c1 z1^k + c2 z2^k (partial fractions of E (zI - A)^-1 B
  // by hand: c_i = E v_i u_i' B from the 2x2 eigenvectors), which changes sign at most once, so
  // sum_k |h_k| splits into two pairs of geometric series at the sign change k*.
  const double T = 0.01, kp = 4, kd = 5;
  Eigen::MatrixXd A, B;
  pd_double_integrator(T, kp, kd, A, B);
  const double tr = A.trace(), det = A.determinant();
  const double z1 = 0.5 * (tr + std::sqrt(tr * tr - 4 * det)), z2 = 0.5 * (tr - std::sqrt(tr * tr - 4 * det));
  ASSERT_GT(z2, 0.0);
  ASSERT_LT(z1, 1.0);
  // h_0 = E B, h_1 = E A B; c1 + c2 = h_0, c1 z1 + c2 z2 = h_1.
  const double h0 = B(0, 0), h1 = (A * B)(0, 0);
  const double c1 = (h1 - z2 * h0) / (z1 - z2), c2 = h0 - c1;
  auto geometric = [](double z, long from, long to) {  // sum_{k=from}^{to-1} z^k, to = -1: infinity
    return to < 0 ? std::pow(z, from) / (1 - z) : (std::pow(z, from) - std::pow(z, to)) / (1 - z);
  };
  // k*: the first k where h_k changes sign (if any).
  long ks = 0;
  while (ks < 100000 && (c1 * std::pow(z1, ks) + c2 * std::pow(z2, ks)) * h0 > 0) ++ks;
  const double s_before = std::abs(c1 * geometric(z1, 0, ks) + c2 * geometric(z2, 0, ks));
  const double s_after = std::abs(c1 * geometric(z1, ks, -1) + c2 * geometric(z2, ks, -1));
  const double wbar = 0.002, exact = (s_before + s_after) * wbar;
  const auto b = l1_bounds(A, B, Eigen::RowVector2d(1, 0), Eigen::VectorXd::Constant(1, wbar));
  // The bound is an upper bound within its stated tail (relative_tail 1e-4), and the partial sum
  // is a lower bound attained by a sequence; 1e-9 for round-off over ~1e4 terms.
  EXPECT_GE(b[0].bound, exact * (1 - 1e-9));
  EXPECT_LE(b[0].bound, exact * (1 + 2e-4));
  EXPECT_LE(b[0].partial, exact * (1 + 1e-9));
}

TEST(L1Bound, SlowJordanBlockTailBoundCoversTheExactTail) {
  // A = [[a, 1], [0, a]], B = [0; 1], E = [1, 0]: h_k = k a^(k-1) >= 0, sum = 1 / (1 - a)^2 and
  // the tail after N terms is sum_{k>=N} k a^(k-1) = a^(N-1) (N (1 - a) + a) / (1 - a)^2 (by
  // differentiating the geometric series). a = 0.999: a slow, non-normal mode, the case where
  // a spectral-radius envelope would not bound the tail (||A^k|| grows before it decays).
  const double a = 0.999;
  Eigen::Matrix2d A;
  A << a, 1, 0, a;
  const Eigen::MatrixXd B = Eigen::Vector2d(0, 1);
  const Eigen::VectorXd wbar = Eigen::VectorXd::Constant(1, 1.0);
  L1Options opt;
  opt.first_terms = 256;
  opt.relative_tail = 1e-3;
  const auto b = l1_bounds(A, B, Eigen::RowVector2d(1, 0), wbar, opt);
  const double total = 1 / ((1 - a) * (1 - a));
  const long N = b[0].terms;
  const double exact_tail = std::pow(a, N - 1) * (N * (1 - a) + a) / ((1 - a) * (1 - a));
  EXPECT_NEAR(b[0].partial, total - exact_tail, 1e-9 * total);
  EXPECT_GE(b[0].tail, exact_tail);  // certified: never below the true tail
  EXPECT_GE(b[0].bound, total * (1 - 1e-12));
  EXPECT_LE(b[0].bound, total * (1 + 1e-3 + 1e-9));  // and within the asked relative tail
  // A tail bound that is not vacuous on a short truncation either: N = 2048 (a^N ~ 0.13).
  opt.first_terms = 2048, opt.max_terms = 2048;
  const auto s = l1_bounds(A, B, Eigen::RowVector2d(1, 0), wbar, opt);
  const double t2 = std::pow(a, 2047) * (2048 * (1 - a) + a) / ((1 - a) * (1 - a));
  EXPECT_GE(s[0].tail, t2);
  EXPECT_EQ(s[0].terms, 2048);
}

TEST(L1Bound, AttainingSignsReachThePartialSumThroughTheRecursion) {
  // x_k+1 = A x_k + B w_k from 0 with the sign sequence: y_N = E x_N must equal the partial sum.
  Eigen::Matrix3d A;
  A << 0.5, 0.8, 0.0, 0.0, 0.6, 0.5, -0.2, 0.0, 0.7;
  Eigen::Matrix<double, 3, 2> B;
  B << 1.0, 0.0, 0.3, -0.5, 0.0, 0.8;
  const Eigen::RowVector3d c(0.2, -1.0, 0.4);
  const Eigen::Vector2d wbar(0.1, 0.03);
  L1Options opt;
  opt.first_terms = 200, opt.max_terms = 200;
  const auto b = l1_bounds(A, B, c, wbar, opt);
  const Eigen::MatrixXd W = attaining_signs(A, B, c, wbar, b[0].terms);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (long k = 0; k < W.rows(); ++k) x = A * x + B * W.row(k).transpose();
  EXPECT_NEAR(c * x, b[0].partial, 1e-12);
  // 0.86^200 ~ 1e-13: the true tail is negligible; the certified one carries the norm factors
  // sqrt(cond P) / (1 - gamma) (~1e4 here) on top.
  EXPECT_LE(b[0].tail, 1e-6 * b[0].partial);
  // Every entry is +-wbar.
  for (long k = 0; k < W.rows(); ++k)
    for (int i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(std::abs(W(k, i)), wbar(i));
}

TEST(L1Bound, RefusesAnUnstableA) { EXPECT_THROW(tail_norm(Eigen::MatrixXd::Identity(2, 2)), std::domain_error); }

}  // namespace
}  // namespace ofc::stability
