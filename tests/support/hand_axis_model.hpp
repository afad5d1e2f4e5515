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
    r = std::max(r, Eigen::EigenSolver<Eigen::Matrix4d>(hand_axis_sampled(m, factor * m, g, T)).eigenvalues().cwiseAbs().maxCoeff());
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

}  // namespace ofc::test
