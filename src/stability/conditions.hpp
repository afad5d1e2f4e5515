#pragma once
/// The gain conditions of Theorem 1 (docs/model.md §4, paper Appendix B). For rho in (0, 1), with
/// s = sqrt(1 - rho^2), alpha = (1 + 2 lambda_dM) rho + v_dM and beta = M_M v_dM:
///   (B11) k_pm > beta lambda_dM / s
///   (B12) k_vm > C_M (alpha + rho) + beta (1 + lambda_dM)
///   (B13) l_pm > max{k_pM^2 / (k_pm s), beta lambda_dM}
///   (B14) l_vm > (2 / s) [k_vM + C_M (alpha + rho)]
/// Then V (B1) decreases in B_rho (B10), and (B15)-(B16) give the estimate of the region of
/// attraction Omega_rho = {||zeta|| < rho sqrt(c_m / c_M)}, c_m = 1/2 min{M_m, k'_pm, l'_pm},
/// c_M = 1/2 max{M_M, 4 k'_pM, 4 l'_pM}. Every right-hand side increases with rho, so each
/// inequality holds on an interval (0, rho_i) and the largest admissible rho is min_i rho_i.
/// The conditions are sufficient, not necessary, and not invariant under a change of units.
#include <array>
#include <string>

#include "controllers/controller.hpp"
#include "controllers/lyapunov.hpp"
#include "scenario/assembly.hpp"
#include "stability/bounds.hpp"

namespace ofc::stability {

/// The eigenvalue quantities of docs/model.md §4 from the (diagonal) gain matrices.
struct GainEigenvalues {
  double lambda_dM = 0;       ///< max eig Lambda_d
  double k_pm = 0, k_pM = 0;  ///< min / max eig Lambda_d K_p
  double k_vm = 0, k_vM = 0;  ///< min / max eig K_v
  double l_pm = 0;            ///< min eig Lambda_e L_p
  double l_vm = 0;            ///< min eig L_v
  double kp_m = 0, kp_M = 0;  ///< min / max eig K_p (the primed k'_p of (B15))
  double lp_m = 0, lp_M = 0;  ///< min / max eig L_p (l'_p of (B15))
};

GainEigenvalues gain_eigenvalues(const controllers::Gains& gains);

/// One inequality lhs > rhs.
struct Inequality {
  double lhs = 0, rhs = 0;
  double margin() const { return lhs - rhs; }
  bool holds() const { return lhs > rhs; }
};

struct Conditions {
  double rho = 0;
  std::array<Inequality, 4> B;  ///< (B11), (B12), (B13), (B14)
  bool all_hold() const { return B[0].holds() && B[1].holds() && B[2].holds() && B[3].holds(); }
};

/// (B11)-(B14) at rho in [0, 1) (rho = 0 gives the limits rho -> 0+).
Conditions evaluate_conditions(const ModelBounds& b, const GainEigenvalues& g, double rho);

/// The largest rho for which all four hold.
struct RhoMax {
  bool exists = false;            ///< some rho in (0, 1) satisfies all four
  double rho = 0;                 ///< largest rho found at which all four hold (within `tolerance` of the supremum)
  int binding = -1;               ///< 0..3: the inequality that fails first as rho grows ((B11) .. (B14))
  std::array<double, 4> rho_i{};  ///< each inequality's own supremum (1: holds for every rho < 1)
};

/// Bisection on each inequality (its margin decreases with rho) to `tolerance` in rho; the
/// returned rho is the lower end of the final bracket, where the inequalities hold strictly.
RhoMax largest_rho(const ModelBounds& b, const GainEigenvalues& g, double tolerance = 1e-12);

/// (B15)-(B16).
struct Region {
  double c_m = 0, c_M = 0;
  double radius = 0;  ///< rho sqrt(c_m / c_M)
};

Region region_of_attraction(const ModelBounds& b, const GainEigenvalues& g, double rho);

/// ||zeta(0)|| of (33) for the scenario's initial plant state and the observer's initial state
/// (x_e(0), Q_e(0) from the exact first measurement, v_e(0) as the scenario sets it), from the
/// output-feedback controller of `setup` (whose state it re-initialises). Throws
/// std::invalid_argument for another controller.
double initial_norm(scenario::Setup& setup);
/// zeta(0) itself (33), whose norm initial_norm is (the same forward map, for ofc region's tests).
controllers::Zeta initial_zeta(scenario::Setup& setup);

/// "(B11)" .. "(B14)".
std::string condition_name(int i);

}  // namespace ofc::stability
