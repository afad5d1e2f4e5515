#include "stability/disk_margin_mimo.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace ofc::stability {

namespace {

/// sigma_max of e^X M e^-X and its gradient in x.
double scaled_norm(const Eigen::MatrixXcd& M, const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
  const Eigen::VectorXd d = x.array().exp();
  const Eigen::MatrixXcd N = d.asDiagonal() * M * d.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(N, grad ? Eigen::ComputeFullU | Eigen::ComputeFullV : 0);
  const double s = svd.singularValues()(0);
  if (grad) *grad = s * (svd.matrixU().col(0).cwiseAbs2() - svd.matrixV().col(0).cwiseAbs2());
  return s;
}

/// rho(M diag(e^{j theta})) with its eigenpair.
double scaled_radius(const Eigen::MatrixXcd& M, const Eigen::VectorXd& theta, std::complex<double>* lambda,
                     Eigen::VectorXd* grad) {
  const Eigen::VectorXcd U = (std::complex<double>(0, 1) * theta.cast<std::complex<double>>()).array().exp();
  const Eigen::MatrixXcd MU = M * U.asDiagonal();
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(MU, true);
  Eigen::Index k = 0;
  const double rho = es.eigenvalues().cwiseAbs().maxCoeff(&k);
  if (lambda) *lambda = es.eigenvalues()(k);
  if (grad) {
    // d lambda / d theta_i = j U_i (y^H M)_i x_i / (y^H x), y^H the row of V^-1 (left eigenvector).
    const Eigen::VectorXcd x = es.eigenvectors().col(k);
    const Eigen::RowVectorXcd yh = es.eigenvectors().inverse().row(k);
    const std::complex<double> l = es.eigenvalues()(k), yx = (yh * x).value();
    const Eigen::RowVectorXcd yM = yh * M;
    grad->resize(theta.size());
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      const std::complex<double> dl = std::complex<double>(0, 1) * U(i) * yM(i) * x(i) / yx;
      (*grad)(i) = rho > 0 ? (std::conj(l) * dl).real() / rho : 0.0;
    }
  }
  return rho;
}

}  // namespace

Eigen::MatrixXcd disk_matrix(const Eigen::MatrixXcd& L, double sigma) {
  const int p = static_cast<int>(L.rows());
  Eigen::MatrixXcd IL = L;
  IL.diagonal().array() += std::complex<double>(1.0, 0.0);
  Eigen::MatrixXcd M = IL.partialPivLu().solve(Eigen::MatrixXcd::Identity(p, p));
  M.diagonal().array() += std::complex<double>(0.5 * (sigma - 1.0), 0.0);
  return M;
}

double mu_upper_bound(const Eigen::MatrixXcd& M, Eigen::VectorXd& x) {
  const int p = static_cast<int>(M.rows());
  if (x.size() != p) x = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd g, g_new;
  double f = scaled_norm(M, x, &g);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(p, p);
  for (int it = 0; it < 200 && g.norm() > 1e-12 * f; ++it) {
    Eigen::VectorXd dir = -H * g;
    if (dir.dot(g) >= 0) {
      H.setIdentity();
      dir = -g;
    }
    double step = 1.0, f_new = 0;
    Eigen::VectorXd x_new;
    bool moved = false;
    for (int ls = 0; ls < 60; ++ls, step *= 0.5) {
      x_new = x + step * dir;
      f_new = scaled_norm(M, x_new, &g_new);
      if (f_new <= f + 1e-4 * step * dir.dot(g)) {
        moved = true;
        break;
      }
    }
    if (!moved) break;
    const Eigen::VectorXd s = x_new - x, y = g_new - g;
    x = x_new;
    const double sy = s.dot(y);
    const bool small = f - f_new <= 1e-15 * f;
    f = f_new;
    g = g_new;
    if (sy > 1e-300) {
      const Eigen::VectorXd Hy = H * y;
      H += ((sy + y.dot(Hy)) / (sy * sy)) * s * s.transpose() - (Hy * s.transpose() + s * Hy.transpose()) / sy;
    }
    if (small) break;
  }
  return f;
}

double mu_lower_bound(const Eigen::MatrixXcd& M, const Eigen::VectorXd& log_d, Eigen::VectorXcd& delta) {
  const int p = static_cast<int>(M.rows());
  // Start: the phases that make the D-scaled top singular pair an eigenpair of N U.
  const Eigen::VectorXd dd = log_d.array().exp();
  const Eigen::MatrixXcd N = dd.asDiagonal() * M * dd.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(N, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::VectorXd theta(p);
  for (int i = 0; i < p; ++i) theta(i) = std::arg(svd.matrixV()(i, 0)) - std::arg(svd.matrixU()(i, 0));
  Eigen::VectorXd g;
  std::complex<double> lambda;
  double rho = scaled_radius(M, theta, &lambda, &g);
  // Also from theta = 0 (the unscaled spectral radius), keep the better.
  {
    Eigen::VectorXd t0 = Eigen::VectorXd::Zero(p), g0;
    std::complex<double> l0;
    const double r0 = scaled_radius(M, t0, &l0, &g0);
    if (r0 > rho) {
      theta = t0;
      rho = r0;
      g = g0;
      lambda = l0;
    }
  }
  double step = 1.0;
  for (int it = 0; it < 300 && g.norm() > 1e-12 && step > 1e-14; ++it) {
    const Eigen::VectorXd t_new = theta + step * g / std::max(rho, 1e-300);
    Eigen::VectorXd g_new;
    std::complex<double> l_new;
    const double r_new = scaled_radius(M, t_new, &l_new, &g_new);
    if (r_new > rho) {
      theta = t_new;
      rho = r_new;
      g = g_new;
      lambda = l_new;
      step *= 1.5;
    } else {
      step *= 0.5;
    }
  }
  const Eigen::VectorXcd U = (std::complex<double>(0, 1) * theta.cast<std::complex<double>>()).array().exp();
  delta = U / lambda;
  return rho;
}

AllChannelsDisk all_channels_disk(const DiscreteLoop& loop, const std::vector<double>& grid, double sigma) {
  AllChannelsDisk out;
  const std::size_t N = grid.size();
  const int p = loop.channels();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  out.mu_upper_on_grid.resize(N);
  for (std::size_t k = 0; k < N; ++k) out.mu_upper_on_grid[k] = mu_upper_bound(disk_matrix(response_at(loop, grid[k]), sigma), x);
  auto upper = [&](double w) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(p);
    return mu_upper_bound(disk_matrix(response_at(loop, w), sigma), y);
  };
  const auto& d = out.mu_upper_on_grid;
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < N; ++k)
    if ((k == 0 || d[k] >= d[k - 1]) && (k + 1 == N || d[k] >= d[k + 1])) peaks.push_back(k);
  std::sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
  if (peaks.size() > 3) peaks.resize(3);
  double best_upper = -1, best_lower = -1;
  for (std::size_t k : peaks) {
    const double w = golden_maximum(upper, grid[k == 0 ? 0 : k - 1], grid[std::min(N - 1, k + 1)]);
    const Eigen::MatrixXcd M = disk_matrix(response_at(loop, w), sigma);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(p);
    const double mu_u = mu_upper_bound(M, y);
    Eigen::VectorXcd delta;
    const double mu_l = mu_lower_bound(M, y, delta);
    best_upper = std::max(best_upper, mu_u);
    if (mu_l > best_lower) {
      best_lower = mu_l;
      out.frequency = w;
      out.delta = delta;
    }
  }
  out.alpha_lower = 1.0 / best_upper;
  out.alpha_upper = 1.0 / best_lower;
  const double a = 0.5 * (1.0 - sigma), b = 0.5 * (1.0 + sigma);
  out.factor.resize(out.delta.size());
  for (Eigen::Index i = 0; i < out.delta.size(); ++i) out.factor(i) = (1.0 + a * out.delta(i)) / (1.0 - b * out.delta(i));
  const double theta = out.frequency * loop.T;
  out.check_distance = closed_loop_distance(loop, out.factor.asDiagonal().toDenseMatrix(), std::polar(1.0, theta));
  out.disk = disk_geometry(out.alpha_lower, sigma);
  return out;
}

}  // namespace ofc::stability
