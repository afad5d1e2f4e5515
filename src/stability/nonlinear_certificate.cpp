#include "stability/nonlinear_certificate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sensors/noise.hpp"

namespace ofc::stability {

double zeta_radius(const SampledLinearModel& model, const Eigen::MatrixXd& P, double c) {
  const int k = static_cast<int>(model.Z.rows());
  if (k == 0 || k > P.rows()) return 0.0;
  const Eigen::MatrixXd Zs = model.Z.leftCols(k);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Zs);
  if (!lu.isInvertible()) return 0.0;
  const Eigen::MatrixXd Zi = lu.inverse();
  // ||Zs x|| <= r inside x' Pss x <= c  <=>  r^2 lambda_max(Zi' Pss Zi) <= c.
  const Eigen::MatrixXd M = Zi.transpose() * P.topLeftCorner(k, k) * Zi;
  const double top =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  return top > 0 ? std::sqrt(c / top) : 0.0;
}

namespace {

struct Level {
  bool ok = false;
  double remainder = 0, lipschitz = 0, margin = 0;
  long evaluations = 0;
};

}  // namespace

NonlinearCertificate nonlinear_certificate(OneSampleMap& map, const SampledLinearModel& model, const InvariantEllipsoid& el,
                                           const Eigen::VectorXd& wbar, const NonlinearOptions& opt) {
  NonlinearCertificate out;
  const int d = map.dimension(), m = map.measurements();
  const Eigen::MatrixXd& P = el.P;
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  const Eigen::MatrixXd L = llt.matrixL();
  const Eigen::MatrixXd Linv_t = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(d, d));
  const double gamma = el.gamma, beta = el.beta;
  out.lambda = gamma;
  out.radius_at_one = zeta_radius(model, P, 1.0);

  // The sample directions u (unit in R^d; x = sqrt(c s) L^-T u) and interior fractions s, and
  // the random signs, fixed once so that every level sees the same samples.
  sensors::GaussianNoise rng(opt.seed);
  std::vector<Eigen::VectorXd> dirs;
  std::vector<double> frac;
  std::vector<Eigen::VectorXd> random_w;
  for (int i = 0; i < opt.points; ++i) {
    Eigen::VectorXd u(d);
    if (i < 2 * d) {
      u = Eigen::VectorXd::Unit(d, i / 2) * (i % 2 ? -1.0 : 1.0);
    } else {
      for (int j = 0; j < d; ++j) u(j) = rng.next();
      u.normalize();
    }
    dirs.push_back(u);
    frac.push_back(i % 4 == 3 ? std::pow(rng.uniform(), 2.0 / d) : 1.0);
    Eigen::VectorXd w(m);
    for (int j = 0; j < m; ++j) w(j) = rng.uniform() < 0.5 ? -wbar(j) : wbar(j);
    random_w.push_back(w);
  }
  std::vector<double> next;
  std::vector<double> w_state(model.w.size());
  const detail::Chart& chart = map.chart();

  auto level = [&](double c) {
    Level lv;
    std::vector<Eigen::VectorXd> xs;
    std::vector<double> rs;
    for (int i = 0; i < opt.points; ++i) {
      const Eigen::VectorXd x = std::sqrt(c * frac[i]) * (Linv_t * dirs[i]);
      chart.retract(model.w.data(), x, w_state.data());
      const Eigen::VectorXd Ax = model.A * x;
      Eigen::VectorXd w_lin(m);
      const Eigen::VectorXd g = model.B.transpose() * P * Ax;
      for (int j = 0; j < m; ++j) w_lin(j) = g(j) < 0 ? -wbar(j) : wbar(j);
      double r = 0;
      for (const Eigen::VectorXd* w : {&w_lin, &random_w[i]}) {
        ++lv.evaluations;
        try {
          map.step(w_state, w->data(), next);
        } catch (const std::exception&) {
          lv.evaluations = -lv.evaluations;
          return lv;  // the integrator failed: not certified at this level
        }
        const Eigen::VectorXd xn = chart.local(model.w.data(), next.data());
        const Eigen::VectorXd R = xn - Ax - model.B * (*w);
        const double rn = std::sqrt(std::max(0.0, R.dot(P * R)));
        if (!std::isfinite(rn)) {
          lv.evaluations = -lv.evaluations;
          return lv;
        }
        r = std::max(r, rn);
      }
      xs.push_back(x);
      rs.push_back(r);
    }
    double slope = 0, nn_sum = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      double nn = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < xs.size(); ++j) {
        if (i == j) continue;
        const Eigen::VectorXd dx = xs[i] - xs[j];
        const double dist = std::sqrt(std::max(0.0, dx.dot(P * dx)));
        if (dist <= 0) continue;
        nn = std::min(nn, dist);
        slope = std::max(slope, std::abs(rs[i] - rs[j]) / dist);
      }
      if (std::isfinite(nn)) nn_sum += nn;
    }
    lv.lipschitz = slope;
    lv.margin = slope * 0.5 * nn_sum / static_cast<double>(xs.size());
    lv.remainder = *std::max_element(rs.begin(), rs.end()) + lv.margin;
    lv.ok = beta + lv.remainder < (1.0 - gamma) * std::sqrt(c);
    return lv;
  };

  auto record = [&](double c, const Level& lv) {
    out.exists = true;
    out.level = c;
    out.remainder = lv.remainder, out.lipschitz = lv.lipschitz, out.margin = lv.margin;
    out.points = lv.evaluations;
    const double a = beta + lv.remainder;
    out.mu = a * a / (1.0 - gamma);
  };
  // The feasible levels form an interval: the margin (1 - gamma) sqrt c - beta grows like
  // sqrt c, the remainder like kappa c (quadratic in the state). From c = 1.1, kappa estimated
  // there predicts the best level c* = ((1 - gamma) / (2 kappa))^2; c* / 2, c*, 2 c* are tried
  // when c = 1.1 fails. From a level that passes, c doubles while it passes, then the upper end
  // is bisected in log c.
  double lo = 0, hi = 0;
  {
    const Level first = level(1.1);
    out.evaluations += std::abs(first.evaluations);
    if (first.ok) {
      record(1.1, first);
      lo = 1.1;
    } else if (first.evaluations > 0 && first.remainder > 0) {
      const double kappa = first.remainder / 1.1, cs = std::pow((1.0 - gamma) / (2.0 * kappa), 2);
      for (double c : {cs, cs / 2, cs * 2}) {
        if (!(c > 1.1)) continue;
        const Level lv = level(c);
        out.evaluations += std::abs(lv.evaluations);
        if (lv.ok) {
          record(c, lv);
          lo = c;
          break;
        }
      }
    }
  }
  for (double c = 2 * lo; out.exists && c <= opt.max_level; c *= 2.0) {
    const Level lv = level(c);
    out.evaluations += std::abs(lv.evaluations);
    if (!lv.ok) {
      hi = c;
      break;
    }
    record(c, lv);
    lo = c;
  }
  if (!out.exists) {
    out.reason =
        "at no level tried (1.1, and about the c* predicted from the remainder there) does the sampled remainder stay below the "
        "contraction's margin (1 - gamma) sqrt(c) - beta";
    return out;
  }
  if (hi > 0)
    for (int b = 0; b < opt.bisections; ++b) {
      const double c = std::sqrt(lo * hi);
      const Level lv = level(c);
      out.evaluations += std::abs(lv.evaluations);
      if (lv.ok) record(c, lv), lo = c;
      else
        hi = c;
    }
  out.radius = zeta_radius(model, P, out.level);
  return out;
}

}  // namespace ofc::stability
