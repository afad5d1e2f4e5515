#pragma once
/// Block-diagonal operators of R^n x SO(3)^l (Appendix A, (A7)-(A9), (9), (25)), on stacked vectors
/// with the position part (n) first and one 3-block per body. They act block by block, without
/// forming the p x p matrices, which is what the controllers need; `*_matrix` forms them for
/// analysis and tests.
#include <array>

#include "math/quaternion.hpp"

namespace ofc {

using Quaternions = std::array<Quaternion, kMaxL>;

/// (A8)-(A9): eta_dot = -1/2 N(eps) w, eps_dot = 1/2 E(eta, eps) w for l stacked quaternions and
/// the stacked relative rates w (3l).
inline void stacked_propagation(const Quaternions& Q, int l, const Vec& w, Vec& eta_dot, Vec& eps_dot) {
  eta_dot.resize(l);
  eps_dot.resize(3 * l);
  for (int i = 0; i < l; ++i) {
    const Quaternion d = propagation(Q[i], w.segment<3>(3 * i));
    eta_dot(i) = d.eta;
    eps_dot.segment<3>(3 * i) = d.eps;
  }
}

/// A(eta, eps) x = [x_n; E_3(eta_i, eps_i) x_i / 2] (25).
inline Vec apply_A(const Quaternions& Q, int n, int l, const Vec& x) {
  Vec y(n + 3 * l);
  y.head(n) = x.head(n);
  for (int i = 0; i < l; ++i) y.segment<3>(n + 3 * i) = 0.5 * E3(Q[i].eta, Q[i].eps) * x.segment<3>(n + 3 * i);
  return y;
}

/// S_O(w) x = [0_n; w_i x x_i] (9): S_O(.) = diag{O_n, S(.)}, w stacked per body (3l or p values;
/// with p values the position part is ignored).
inline Vec apply_S_O(const Vec& w, int n, int l, const Vec& x) {
  Vec y(n + 3 * l);
  y.head(n).setZero();
  const int o = static_cast<int>(w.size()) == 3 * l ? 0 : n;
  for (int i = 0; i < l; ++i) y.segment<3>(n + 3 * i) = w.segment<3>(o + 3 * i).cross(x.segment<3>(n + 3 * i));
  return y;
}

/// E(eta, eps) = diag{E_3(eta_1, eps_1), ..., E_3(eta_l, eps_l)} (3l x 3l).
inline Mat E_matrix(const Quaternions& Q, int l) {
  Mat E = Mat::Zero(3 * l, 3 * l);
  for (int i = 0; i < l; ++i) E.block<3, 3>(3 * i, 3 * i) = E3(Q[i].eta, Q[i].eps);
  return E;
}

/// N(eps) = diag{eps_1', ..., eps_l'} (l x 3l).
inline Mat N_matrix(const Quaternions& Q, int l) {
  Mat N = Mat::Zero(l, 3 * l);
  for (int i = 0; i < l; ++i) N.block<1, 3>(i, 3 * i) = Q[i].eps.transpose();
  return N;
}

}  // namespace ofc
