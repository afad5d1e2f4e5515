#pragma once
/// The peak-to-peak (l1) ultimate bound of a stable linear system driven by a bounded input
/// (docs/reference/certify.md; beyond the paper):
///   x_k+1 = A x_k + B w_k, |w_i| <= wbar_i,  y = c' x (one output row c'),
///   b = sup_k |y_k| (from x_0 = 0, over all admissible w) = sum_k>=0 sum_i |c' A^k B_i| wbar_i.
/// The sum is truncated at N terms and its tail bounded in a Lyapunov norm:
///   P = A' P A + I (Stein), ||x||_P = sqrt(x' P x), gamma = ||A||_P = ||L' A L^-T||_2 (P = L L'),
///   computed from P itself, so any round-off in P only changes gamma, not the validity; then
///   tail = sum_k>=N sum_i |c' A^k B_i| wbar_i <= sum_i wbar_i ||c||_P* ||A^N B_i||_P / (1 - gamma),
///   ||c||_P* = sqrt(c' P^-1 c) the dual norm (|c' x| <= ||c||_P* ||x||_P).
/// N grows (doubling) until the certified tail is at most `relative_tail` of the partial sum.
/// The bound b = partial + tail is an upper bound of the linear system's peak; the sign sequence
///   w_k = wbar sign(c' A^(N-1-k) B),  k = 0 .. N-1,
/// reaches y_N = partial (the supremum up to the tail).
#include <Eigen/Core>
#include <vector>

namespace ofc::stability {

struct L1Options {
  double relative_tail = 1e-4;  ///< stop when tail <= this x partial (or at max_terms)
  long max_terms = 20'000'000;  ///< cap on N
  long first_terms = 1024;      ///< first N tried
};

/// The Lyapunov norm that certifies the tails: P and gamma = ||A||_P < 1.
struct TailNorm {
  Eigen::MatrixXd P, P_inv;
  double gamma = 1;
};
/// Throws std::domain_error when the spectral radius of A is not below 1.
TailNorm tail_norm(const Eigen::MatrixXd& A);

struct L1Bound {
  double bound = 0;    ///< partial + tail: the certified bound
  double partial = 0;  ///< the first N terms (attained by `signs` at sample N)
  double tail = 0;     ///< the certified bound of the rest
  long terms = 0;      ///< N
};

/// The bound for every row of C at once (rows share the powers A^k B).
std::vector<L1Bound> l1_bounds(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                               const Eigen::VectorXd& wbar, const L1Options& options = {});

/// The attaining sequence of row c, length `terms`: row k is w_k (sign 0 -> +wbar).
Eigen::MatrixXd attaining_signs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& c,
                                const Eigen::VectorXd& wbar, long terms);

/// The smallest n <= terms whose partial sum reaches `fraction` of the full `partial` (terms
/// decay geometrically, so a trace much shorter than N reaches nearly all of the bound).
long terms_for_fraction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& c,
                        const Eigen::VectorXd& wbar, double target);

}  // namespace ofc::stability
