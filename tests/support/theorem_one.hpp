#pragma once
/// Theorem 1's verdict (the largest rho with (B11)-(B14), and the binding inequality) in closed
/// form for scalar gains, written from docs/model.md §4 independently of src/stability: each
/// inequality holds for rho < rho_i, with s = sqrt(1 - rho^2), beta = M_M v_dM and
/// alpha + rho = (2 + 2 lambda) rho + v_dM:
///   (B11) k_p s > beta lambda              -> s > a1 = beta lambda / k_p
///   (B12) k_v > C_M (alpha + rho) + beta (1 + lambda), linear in rho
///   (B13) l_p > k_p^2 / (k_p s) = k_p / s  -> s > a3 = k_p / l_p  (and l_p > beta lambda)
///   (B14) l_v s / 2 > k_v + C_M (alpha + rho): A s = B + c rho, squared a quadratic in rho
/// with k_p = lambda Kp, k_v = Kv, l_p = Lambda_e Lp, l_v = Lv (every eigenvalue equal).
#include <algorithm>
#include <array>
#include <cmath>

namespace ofc::test {

struct Gains {
  double Kp, Kv, Lp, Lv, Lambda_d;
};

struct Verdict {
  bool exists = false;
  double rho = 0;
  int binding = -1;  // 0..3 for (B11)..(B14)
};

/// Lambda_e = 0.01 (the spacecraft scenario's); each rho_i clamped to [0, 1], 0 meaning the
/// inequality fails even as rho -> 0+. The binding one is the smallest rho_i (ties: the first).
inline Verdict by_hand(const Gains& g, double M_M, double C_M, double v_dM) {
  const double lambda = g.Lambda_d, kp = lambda * g.Kp, kv = g.Kv, lp = 0.01 * g.Lp, lv = g.Lv;
  const double beta = M_M * v_dM;
  auto from_s = [](double a) { return a <= 0 ? 1.0 : a >= 1 ? 0.0 : std::sqrt(1 - a * a); };
  std::array<double, 4> r{};
  r[0] = from_s(beta * lambda / kp);
  r[1] = std::clamp((kv - C_M * v_dM - beta * (1 + lambda)) / (C_M * (2 + 2 * lambda)), 0.0, 1.0);
  r[2] = lp > beta * lambda ? from_s(kp / lp) : 0.0;
  const double A = lv / 2, B = kv + C_M * v_dM, c = C_M * (2 + 2 * lambda);
  r[3] = A <= B ? 0.0 : std::min(1.0, (-B * c + A * std::sqrt(A * A + c * c - B * B)) / (A * A + c * c));
  Verdict v;
  v.binding = static_cast<int>(std::min_element(r.begin(), r.end()) - r.begin());
  v.rho = r[v.binding];
  v.exists = v.rho > 0;
  return v;
}

}  // namespace ofc::test
