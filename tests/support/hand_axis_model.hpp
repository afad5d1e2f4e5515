#pragma once
/// The rigid body's closed loop (output feedback (22) + observer (24)) linearised by hand about
/// the rest at the end of the motion, one principal axis at a time, for the linearisation and
/// agreement tests. Independent of src/: written from docs/model.md §2.1 and §3.
///
/// Per axis, with plant inertia m and the controller's model inertia m_c (both diagonal in the
/// same axes, so the axes decouple), small angles: plant Q = Q_d * {1, theta/2}, rate w; observer
/// Q_e = Q_d * {1, theta_e/2} and state z. Then e_d = -theta/2, e_e = (theta_e - theta)/2,
/// e_de = -theta_e/2, and to first order (C(X, a) b is bilinear in two velocities that vanish at
/// rest, g = 0, A(eta~_e, eps~_e) = I/2 at eta~_e = 1):
///   v_e = (z - l_v e_e) / m_c - l_e e_e,   theta_e' = v_e (Q_e propagated with R w_e),
///   v_r = l_d e_de,  v_o = v_e + l_e e_e,  a_r = l_d d/dt(e_de) = -l_d v_e / 2,
///   u = m_c a_r + k_v (v_r - v_o) + k_p e_d,
///   z' = m_c a_r - (l_p + l_v l_e / 2) e_e + k_p e_d,
///   plant: theta' = w, m w' = u.
/// Sampled data (docs/model.md §3): u held over [t_k, t_k+1) and the plant integrated exactly,
/// theta+ = theta + T w + T^2 u / (2 m), w+ = w + T u / m; the observer by forward Euler,
/// theta_e+ = theta_e + T v_e, z+ = z + T z'.
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ofc::test {

struct AxisGains {
  double kp, kv, ld, lp, lv, le;
};

/// Rows of u, v_e and z' as linear forms in x = [theta, w, theta_e, z].
struct AxisForms {
  Eigen::RowVector4d u, v_e, z_dot;
};

inline AxisForms hand_axis_forms(double m_c, const AxisGains& g) {
  const Eigen::RowVector4d e_d(-0.5, 0, 0, 0), e_e(-0.5, 0, 0.5, 0), e_de(0, 0, -0.5, 0);
  const Eigen::RowVector4d z(0, 0, 0, 1);
  AxisForms f;
  f.v_e = (z - g.lv * e_e) / m_c - g.le * e_e;
  const Eigen::RowVector4d v_r = g.ld * e_de, v_o = f.v_e + g.le * e_e, a_r = -g.ld * f.v_e / 2;
  f.u = m_c * a_r + g.kv * (v_r - v_o) + g.kp * e_d;
  f.z_dot = m_c * a_r - (g.lp + g.lv * g.le / 2) * e_e + g.kp * e_d;
  return f;
}

/// Continuous time: x' = A x.
inline Eigen::Matrix4d hand_axis_continuous(double m, double m_c, const AxisGains& g) {
  const AxisForms f = hand_axis_forms(m_c, g);
  Eigen::Matrix4d A;
  A.row(0) << 0, 1, 0, 0;
  A.row(1) = f.u / m;
  A.row(2) = f.v_e;
  A.row(3) = f.z_dot;
  return A;
}

/// Sampled data at period T: x_k+1 = Phi x_k.
inline Eigen::Matrix4d hand_axis_sampled(double m, double m_c, const AxisGains& g, double T) {
  const AxisForms f = hand_axis_forms(m_c, g);
  Eigen::Matrix4d Phi = Eigen::Matrix4d::Identity();
  Phi(0, 1) += T;
  Phi.row(0) += T * T / (2 * m) * f.u;
  Phi.row(1) += T / m * f.u;
  Phi.row(2) += T * f.v_e;
  Phi.row(3) += T * f.z_dot;
  return Phi;
}

/// The paper's spacecraft (inertia diag(1, 0.63, 0.85), attitude gains of Sec. IV.A), with the
/// controller's inertia `factor` times the plant's: the largest multiplier modulus over the axes.
inline double hand_spectral_radius(double factor, double T) {
  const AxisGains g{1600, 35, 0.01, 2400, 120, 0.01};
  double r = 0;
  for (double m : {1.0, 0.63, 0.85})
    r = std::max(r,
                 Eigen::EigenSolver<Eigen::Matrix4d>(hand_axis_sampled(m, factor * m, g, T)).eigenvalues().cwiseAbs().maxCoeff());
  return r;
}

/// The period at which hand_spectral_radius crosses 1, by bisection on [1 ms, 100 ms] to 1e-9 s
/// (the radius is below 1 at 1 ms and above at 100 ms for these gains; checked by the caller's
/// assertions on either side).
inline double critical_period(double factor) {
  double lo = 1e-3, hi = 0.1;
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (hand_spectral_radius(factor, mid) < 1.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Sampled data at period T with the plant's input delayed by d = m T + r (0 <= r < T;
/// docs/model.md §3, `actuator.delay`): the command u_k = f.u x_k acts over [t_k + d, t_k+1 + d).
/// The state is augmented with the commands still in flight at t_k, oldest first:
/// b = [u_k-m-1, .., u_k-1] (r > 0, m + 1 of them) or [u_k-m, .., u_k-1] (r = 0, m of them).
/// Over [t_k, t_k + r) the plant gets the oldest, a_old, over [t_k + r, t_k+1) the next one (or u_k
/// when none is left), a_new; exactly, with s = T - r:
///   w+ = w + (r a_old + s a_new) / m,  theta+ = theta + T w + (r^2 / 2 + r s) a_old / m + s^2 a_new / (2 m).
/// The observer is unchanged (forward Euler, its own u_k). `m_samples` and `r` are given, not
/// computed from d, so that the test states them.
inline Eigen::MatrixXd hand_axis_delayed(double m, double m_c, const AxisGains& g, double T, long m_samples, double r) {
  const AxisForms f = hand_axis_forms(m_c, g);
  const int nb = static_cast<int>(r > 0 ? m_samples + 1 : m_samples);
  const int n = 4 + nb;
  // The sequence [b_1 .. b_nb, u_k] as rows over the augmented state.
  Eigen::MatrixXd seq = Eigen::MatrixXd::Zero(nb + 1, n);
  for (int i = 0; i < nb; ++i) seq(i, 4 + i) = 1;
  seq.block(nb, 0, 1, 4) = f.u;
  const Eigen::RowVectorXd a_old = r > 0 ? Eigen::RowVectorXd(seq.row(0)) : Eigen::RowVectorXd::Zero(n);
  const Eigen::RowVectorXd a_new = seq.row(r > 0 ? 1 : 0);
  const double s = T - r;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, n);
  Phi(0, 0) = 1;
  Phi(0, 1) = T;
  Phi.row(0) += (r * r / 2 + r * s) / m * a_old + s * s / (2 * m) * a_new;
  Phi(1, 1) = 1;
  Phi.row(1) += r / m * a_old + s / m * a_new;
  Phi(2, 2) = 1;
  Phi.block(2, 0, 1, 4) += T * f.v_e;
  Phi(3, 3) = 1;
  Phi.block(3, 0, 1, 4) += T * f.z_dot;
  for (int i = 0; i < nb; ++i) Phi.row(4 + i) = seq.row(i + 1);  // the list moves on by one
  return Phi;
}

/// hand_spectral_radius with the delay d = m_samples T + r.
inline double hand_delayed_spectral_radius(double factor, double T, long m_samples, double r) {
  const AxisGains g{1600, 35, 0.01, 2400, 120, 0.01};
  double rad = 0;
  for (double m : {1.0, 0.63, 0.85}) {
    const Eigen::MatrixXd Phi = hand_axis_delayed(m, factor * m, g, T, m_samples, r);
    rad = std::max(rad, Eigen::EigenSolver<Eigen::MatrixXd>(Phi).eigenvalues().cwiseAbs().maxCoeff());
  }
  return rad;
}

}  // namespace ofc::test
