#include "stability/l1_bound.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stability/noise_prediction.hpp"

namespace ofc::stability {

TailNorm tail_norm(const Eigen::MatrixXd& A) {
  const int d = static_cast<int>(A.rows());
  if (!(Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff() < 1.0))
    throw std::domain_error("no certificate: the spectral radius of the sampled loop is not below 1");
  TailNorm t;
  // P = A' P A + I: the stationary covariance of x+ = A' x + w (solve_stein's series).
  t.P = solve_stein(A.transpose(), Eigen::MatrixXd::Identity(d, d));
  const Eigen::LLT<Eigen::MatrixXd> llt(t.P);
  if (llt.info() != Eigen::Success) throw std::domain_error("no certificate: the Lyapunov matrix is not positive definite");
  const Eigen::MatrixXd L = llt.matrixL();
  // ||A||_P = ||L' A L^-T||_2: ||A x||_P = ||L' A x||, x = L^-T u, ||x||_P = ||u||.
  const Eigen::MatrixXd M =
      L.transpose() * A * L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(d, d));
  t.gamma = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);
  if (!(t.gamma < 1.0)) throw std::domain_error("no certificate: no contracting Lyapunov norm found (||A||_P >= 1)");
  t.P_inv = llt.solve(Eigen::MatrixXd::Identity(d, d));
  return t;
}

std::vector<L1Bound> l1_bounds(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                               const Eigen::VectorXd& wbar, const L1Options& opt) {
  const TailNorm tn = tail_norm(A);
  const int rows = static_cast<int>(C.rows()), m = static_cast<int>(B.cols());
  std::vector<L1Bound> out(rows);
  Eigen::VectorXd dual(rows);
  for (int j = 0; j < rows; ++j) dual(j) = std::sqrt(std::max(0.0, C.row(j).dot(tn.P_inv * C.row(j).transpose())));
  auto tail_of = [&](const Eigen::MatrixXd& X, int j) {  // X = A^N B
    double s = 0;
    for (int i = 0; i < m; ++i) s += wbar(i) * std::sqrt(std::max(0.0, X.col(i).dot(tn.P * X.col(i))));
    return s * dual(j) / (1.0 - tn.gamma);
  };
  Eigen::MatrixXd X = B, Y(rows, m);  // X = A^k B
  const double scale0 = [&] {
    double s = 0;
    for (int j = 0; j < rows; ++j) s = std::max(s, tail_of(B, j));
    return s;
  }();
  std::vector<double> partial(rows, 0.0);
  long k = 0, checkpoint = std::max(1L, opt.first_terms);
  for (;;) {
    Y.noalias() = C * X;
    for (int j = 0; j < rows; ++j) partial[j] += Y.row(j).cwiseAbs().dot(wbar);
    X = A * X;
    ++k;
    if (k < checkpoint && k < opt.max_terms) continue;
    bool done = true;
    for (int j = 0; j < rows; ++j) {
      const double tail = tail_of(X, j);
      out[j] = {partial[j] + tail, partial[j], tail, k};
      if (tail > opt.relative_tail * partial[j] && tail > 1e-14 * scale0) done = false;
    }
    if (done || k >= opt.max_terms) break;
    checkpoint *= 2;
  }
  return out;
}

Eigen::MatrixXd attaining_signs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& c,
                                const Eigen::VectorXd& wbar, long terms) {
  const int m = static_cast<int>(B.cols());
  Eigen::MatrixXd W(terms, m);
  Eigen::RowVectorXd r = c;  // c A^j
  for (long j = 0; j < terms; ++j) {
    const Eigen::RowVectorXd g = r * B;
    for (int i = 0; i < m; ++i) W(terms - 1 - j, i) = g(i) < 0 ? -wbar(i) : wbar(i);  // w_k for k = N-1-j
    r = r * A;
  }
  return W;
}

long terms_for_fraction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& c,
                        const Eigen::VectorXd& wbar, double target) {
  Eigen::RowVectorXd r = c;
  double s = 0;
  for (long j = 1; j <= 100'000'000; ++j) {
    s += (r * B).cwiseAbs().dot(wbar);
    if (s >= target) return j;
    r = r * A;
  }
  return 100'000'000;
}

}  // namespace ofc::stability
