#include "stability/fixed_point.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <sstream>
#include <stdexcept>

namespace ofc::stability {

namespace {

/// [local_base(F(w, 0))] as a function of the chart coordinates about `base`, and its Jacobian.
Eigen::MatrixXd state_jacobian(OneSampleMap& map, const std::vector<double>& base, const std::vector<double>& image, double h) {
  std::vector<double> next;
  return detail::jacobian(map.chart(), base, h, [&](const std::vector<double>& w) {
    map.step(w, nullptr, next);
    return map.chart().local(image.data(), next.data());
  });
}

}  // namespace

FixedPointSearch find_fixed_point(const detail::Chart& chart, std::vector<double> w0, const SampleMap& F,
                                  const FixedPointOptions& opt) {
  FixedPointSearch out;
  std::vector<double> w = std::move(w0), next, trial(w.size());
  const int d = chart.dim();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d, d);
  auto residual = [&](const std::vector<double>& x) {
    F(x, next);
    return Eigen::VectorXd(chart.local(x.data(), next.data()));
  };
  Eigen::VectorXd G = residual(w);
  double r = G.norm();
  // Newton: G(w + dx) ~ G(w) + (A - I) dx in the chart at w (A from w to F(w), both charts at w
  // and F(w) differing by O(G), which only slows the last digits of the convergence).
  for (int it = 0; it < opt.max_iterations && r > opt.tolerance; ++it) {
    F(w, next);
    const std::vector<double> image = next;
    const Eigen::MatrixXd A = detail::jacobian(chart, w, opt.h, [&](const std::vector<double>& x) {
      F(x, next);
      return chart.local(image.data(), next.data());
    });
    const Eigen::VectorXd dx = -(A - I).partialPivLu().solve(G);
    chart.retract(w.data(), dx, trial.data());
    const Eigen::VectorXd G_new = residual(trial);
    if (!(G_new.norm() < r)) break;
    w = trial, G = G_new, r = G.norm();
    out.iterations = it + 1;
  }
  out.w = std::move(w);
  out.residual = r;
  return out;
}

SampledLinearModel linearise_at_fixed_point(OneSampleMap& map, const FixedPointOptions& opt) {
  SampledLinearModel out;
  const detail::Chart& chart = map.chart();
  const FixedPointSearch fp = find_fixed_point(
      chart, map.nominal_rest(), [&](const std::vector<double>& x, std::vector<double>& y) { map.step(x, nullptr, y); }, opt);
  const std::vector<double>& w = fp.w;
  const double r = fp.residual;
  out.iterations = fp.iterations;
  std::vector<double> next;
  if (!(r <= opt.tolerance * 1e3)) {
    std::ostringstream os;
    os << "no noise-free fixed point of the one-sample map found near the rest at the end of the motion (residual " << r
       << " after " << out.iterations << " Newton steps)";
    throw std::runtime_error(os.str());
  }
  out.w = w;
  out.residual = r;

  // A, B (and nothing else) from one function [x_k+1; .] of (x, m).
  out.A = state_jacobian(map, w, w, opt.h);
  const int nc = map.measurements();
  const detail::Chart flat(nc, {});
  const std::vector<double> zero(nc, 0.0);
  out.B = detail::jacobian(flat, zero, opt.h, [&](const std::vector<double>& m) {
    map.step(w, m.data(), next);
    return Eigen::VectorXd(chart.local(w.data(), next.data()));
  });
  out.E = detail::jacobian(chart, w, opt.h, [&](const std::vector<double>& x) { return map.errors(x); });
  out.e = map.errors(w);
  out.Z = detail::jacobian(chart, w, opt.h, [&](const std::vector<double>& x) { return map.zeta(x); });
  out.n_pos = map.position_errors(), out.n_att = map.attitude_errors(), out.n_est = map.estimate_errors();
  out.spectral_radius = Eigen::EigenSolver<Eigen::MatrixXd>(out.A, false).eigenvalues().cwiseAbs().maxCoeff();
  return out;
}

}  // namespace ofc::stability
