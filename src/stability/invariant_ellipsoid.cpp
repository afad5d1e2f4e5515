#include "stability/invariant_ellipsoid.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "stability/noise_prediction.hpp"

namespace ofc::stability {

double induced_norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& A) {
  const int d = static_cast<int>(A.rows());
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd L = llt.matrixL();
  const Eigen::MatrixXd M =
      L.transpose() * A * L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(d, d));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);
}

double box_image_norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, const Eigen::VectorXd& wbar, bool* exact) {
  const int m = static_cast<int>(B.cols());
  const Eigen::MatrixXd G = B.transpose() * P * B;  // ||B w||_P^2 = w' G w, convex: its max is at a vertex
  if (m <= 12) {
    if (exact) *exact = true;
    double best = 0;
    Eigen::VectorXd w(m);
    for (long v = 0; v < (1L << m); ++v) {
      for (int i = 0; i < m; ++i) w(i) = (v >> i & 1) ? wbar(i) : -wbar(i);
      best = std::max(best, w.dot(G * w));
    }
    return std::sqrt(best);
  }
  if (exact) *exact = false;
  double s = 0;
  for (int i = 0; i < m; ++i) s += wbar(i) * std::sqrt(std::max(0.0, G(i, i)));
  return s;
}

InvariantEllipsoid stein_ellipsoid(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXd& wbar,
                                   const Eigen::MatrixXd& Q, double alpha) {
  InvariantEllipsoid e;
  Eigen::MatrixXd P0;
  try {
    P0 = solve_stein(A.transpose() / std::sqrt(alpha), Q);
  } catch (const std::domain_error&) {
    return e;
  }
  const double gamma = induced_norm(P0, A);
  if (!(gamma < 1.0)) return e;
  const double beta = box_image_norm(P0, B, wbar, &e.exact_vertices);
  const double r = beta / (1.0 - gamma);
  if (!(r > 0)) return e;
  e.P = P0 / (r * r);
  e.gamma = gamma, e.beta = 1.0 - gamma, e.alpha = alpha;
  return e;
}

namespace {

struct Trial {
  double score = std::numeric_limits<double>::infinity();
  InvariantEllipsoid e;
};

Trial trial(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& E, const Eigen::VectorXd& wbar,
            const Eigen::VectorXd& weight, const Eigen::MatrixXd& Q, double alpha) {
  Trial t;
  Eigen::MatrixXd P0;
  try {
    P0 = solve_stein(A.transpose() / std::sqrt(alpha), Q);
  } catch (const std::domain_error&) {
    return t;
  }
  const double gamma = induced_norm(P0, A);
  if (!(gamma < 1.0)) return t;
  bool exact = true;
  const double beta = box_image_norm(P0, B, wbar, &exact);
  const double r = beta / (1.0 - gamma);
  const Eigen::LLT<Eigen::MatrixXd> llt(P0);
  t.e.P = P0 / (r * r);
  t.e.gamma = gamma, t.e.beta = 1.0 - gamma, t.e.alpha = alpha, t.e.exact_vertices = exact;
  t.score = 0;
  for (int j = 0; j < E.rows(); ++j) {
    const Eigen::VectorXd Ej = E.row(j).transpose();
    const double b = r * std::sqrt(std::max(0.0, Ej.dot(llt.solve(Ej))));
    t.e.bounds.push_back(b);
    t.score = std::max(t.score, b / weight(j));
  }
  return t;
}

}  // namespace

InvariantEllipsoid invariant_ellipsoid(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& E,
                                       const Eigen::VectorXd& wbar, const std::vector<double>& l1) {
  const int d = static_cast<int>(A.rows());
  const double rho = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!(rho < 1.0)) throw std::domain_error("no certificate: the spectral radius of the sampled loop is not below 1");
  double smallest = std::numeric_limits<double>::infinity();
  for (double b : l1)
    if (b > 0) smallest = std::min(smallest, b);
  if (!std::isfinite(smallest)) smallest = 1.0;
  Eigen::VectorXd weight(E.rows());
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(d, d);
  for (int j = 0; j < E.rows(); ++j) {
    weight(j) = l1[j] > 0 ? l1[j] : smallest;
    Q += E.row(j).transpose() * E.row(j) / (weight(j) * weight(j));
  }
  const double delta = 1e-6 * std::max(Q.trace(), 1e-300) / d + (Q.trace() > 0 ? 0.0 : 1.0);
  Q += delta * Eigen::MatrixXd::Identity(d, d);
  // alpha = rho^2 + (1 - rho^2) s, s on a log grid in (1e-6, 1), then golden section in log s.
  const double r2 = rho * rho;
  auto alpha_of = [&](double log_s) { return std::min(r2 + (1.0 - r2) * std::exp(log_s), 1.0 - 1e-15); };
  Trial best;
  double best_ls = 0;
  const int grid = 25;
  for (int i = 0; i < grid; ++i) {
    const double ls = std::log(1e-6) * (1.0 - (i + 0.5) / grid);
    Trial t = trial(A, B, E, wbar, weight, Q, alpha_of(ls));
    if (t.score < best.score) best = std::move(t), best_ls = ls;
  }
  if (!std::isfinite(best.score)) throw std::domain_error("no invariant ellipsoid found in the Stein family");
  const double step = std::log(1e-6) / grid;
  double lo = best_ls + step, hi = best_ls - step;  // step < 0: lo < hi
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 20; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    Trial ta = trial(A, B, E, wbar, weight, Q, alpha_of(a)), tb = trial(A, B, E, wbar, weight, Q, alpha_of(b));
    if (ta.score < tb.score) hi = b;
    else
      lo = a;
    if (ta.score < best.score) best = std::move(ta);
    if (tb.score < best.score) best = std::move(tb);
  }
  return best.e;
}

}  // namespace ofc::stability
