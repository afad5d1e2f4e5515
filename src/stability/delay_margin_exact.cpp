#include "stability/delay_margin_exact.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "simulation/closed_loop.hpp"

namespace ofc::stability {

namespace {

/// exp([[Ap, Bp], [0, 0]] t) = [[Phi(t), Psi(t)], [0, I]].
void phi_psi(const InputSensitivity& in, double t, Eigen::MatrixXd& Phi, Eigen::MatrixXd& Psi) {
  const int n = in.plant_dim, p = static_cast<int>(in.Bp.cols());
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + p, n + p);
  Z.topLeftCorner(n, n) = in.Ap * t;
  Z.topRightCorner(n, p) = in.Bp * t;
  const Eigen::MatrixXd E = Z.exp();
  Phi = E.topLeftCorner(n, n);
  Psi = E.topRightCorner(n, p);
}

}  // namespace

double delayed_loop_radius(const InputSensitivity& in, double d) {
  const int np = in.plant_dim, nw = in.loop_dim, p = static_cast<int>(in.C.rows());
  const double T = in.period;
  long m = 0;
  double r = 0.0;
  simulation::split_delay(T, d, m, r);
  const int nb = static_cast<int>(r > 0.0 ? m + 1 : m);
  const int n = nw + nb * p;
  const Eigen::MatrixXd Cw = in.C.leftCols(nw);  // the command from w (nothing from the commands in flight)
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd Phi, Psi;
  phi_psi(in, T, Phi, Psi);
  A.topLeftCorner(np, np) = Phi;
  A.block(np, 0, nw - np, nw) = in.A.block(np, 0, nw - np, nw);  // the controller's next state
  // The plant's input pieces: (gain, source) with source -1 the command of this sample.
  auto add_piece = [&](const Eigen::MatrixXd& G, int source) {
    if (source < 0) A.topLeftCorner(np, nw) += G * Cw;
    else
      A.block(0, nw + source * p, np, p) += G;
  };
  if (r > 0.0) {
    Eigen::MatrixXd Phi_rest, Psi_r, Psi_rest, unused;
    phi_psi(in, T - r, Phi_rest, Psi_rest);
    phi_psi(in, r, unused, Psi_r);
    add_piece(Phi_rest * Psi_r, 0);         // the oldest in flight over [t, t + r)
    add_piece(Psi_rest, nb >= 2 ? 1 : -1);  // the next one (or this sample's) over [t + r, t + T)
  } else {
    add_piece(Psi, nb >= 1 ? 0 : -1);
  }
  for (int b = 0; b + 1 < nb; ++b) A.block(nw + b * p, nw + (b + 1) * p, p, p).setIdentity();
  if (nb > 0) A.block(nw + (nb - 1) * p, 0, p, nw) = Cw;
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

ExactDelayMargin exact_delay_margin(const InputSensitivity& in, double max_periods) {
  ExactDelayMargin out;
  const double T = in.period, d0 = in.delay;
  out.radius_nominal = delayed_loop_radius(in, d0);
  out.searched_to = max_periods * T;
  if (!(out.radius_nominal < 1.0)) {
    out.reason = "the loop is not stable at the scenario's delay (spectral radius " + std::to_string(out.radius_nominal) + ")";
    return out;
  }
  const double step = T / 4;
  double lo = 0.0, hi = -1.0;
  for (int i = 1; i * step <= out.searched_to * (1 + 1e-12); ++i) {
    if (!(delayed_loop_radius(in, d0 + i * step) < 1.0)) {
      hi = i * step;
      break;
    }
    lo = i * step;
  }
  if (hi < 0) {
    out.reason =
        "the spectral radius stays below 1 for every extra delay up to the " + std::to_string(out.searched_to) + " s searched";
    return out;
  }
  while (hi - lo > 1e-9 * T) {
    const double mid = 0.5 * (lo + hi);
    (delayed_loop_radius(in, d0 + mid) < 1.0 ? lo : hi) = mid;
  }
  out.extra = 0.5 * (lo + hi);
  return out;
}

}  // namespace ofc::stability
