#pragma once
/// Gain synthesis for (B11)-(B14) at a given rho (`ofc check --synthesize --rho R`).
///
/// Scaling rule: Lambda_d and Lambda_e are kept; K_p, K_v, L_p and L_v are each multiplied by one
/// factor of its own (a, b, c, d), which keeps the scenario's ratios between blocks (position vs
/// attitude, body vs body). The bounds (M_M, C_M, v_dM) do not depend on the gains, so with
/// s = sqrt(1 - rho^2) the conditions read, for the scaled eigenvalue quantities,
///   (B11) a k_pm > beta lambda_dM / s                                  -> a > a*
///   (B12) b k_vm > C_M (alpha + rho) + beta (1 + lambda_dM)            -> b > b*
///   (B13) c l_pm > max{a k_pM^2 / (k_pm s), beta lambda_dM}           -> c > c*(a), increasing in a
///   (B14) d l_vm > (2 / s) [b k_vM + C_M (alpha + rho)]               -> d > d*(b), increasing in b
/// so the smallest factors are a = a*, b = b*, then c = c*(a), d = d*(b), each raised by the
/// relative `margin` to make the strict inequalities hold. Shrinking any one of K_p, K_v, L_p, L_v
/// by more than `margin` then breaks (B11), (B12), (B13) or (B14) respectively. When a* or b* is
/// zero (v_dM = 0 or C_M = 0: the inequality holds for every gain) the factor stays 1, and that
/// gain is not minimal: the report says so.
#include "stability/conditions.hpp"

namespace ofc::stability {

struct Synthesis {
  double rho = 0;
  std::array<double, 4> factor{};  ///< a, b, c, d for K_p, K_v, L_p, L_v
  std::array<bool, 4> minimal{};   ///< false: unconstrained, kept at 1
  controllers::Gains gains;        ///< the scaled gains
};

/// Throws std::invalid_argument unless rho is in (0, 1).
Synthesis synthesize(const ModelBounds& b, const controllers::Gains& base, double rho, double margin = 1e-6);

/// The gains with K_p, K_v, L_p, L_v multiplied by `factor` (a, b, c, d).
controllers::Gains scaled_gains(const controllers::Gains& base, const std::array<double, 4>& factor);

}  // namespace ofc::stability
