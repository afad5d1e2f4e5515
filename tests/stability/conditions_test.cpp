// (B11)-(B16) against values worked out by hand from docs/model.md §4 for the paper's spacecraft.
#include "stability/conditions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenarios.hpp"

namespace ofc::stability {
namespace {

struct Checked {
  scenario::Setup setup;
  ModelBounds bounds;
  GainEigenvalues eig;
};

Checked prepare(const nlohmann::json& j) {
  Checked c{scenario::build_setup(test::scenario_from(j)), {}, {}};
  double y0[kMaxState];
  for (int k = 0; k < c.setup.plant->coordinate_count(); ++k) y0[k] = c.setup.s0(k);
  c.bounds = model_bounds(*c.setup.model, *c.setup.motion, y0);
  c.eig = gain_eigenvalues(c.setup.gains);
  return c;
}

// The paper's gains: lambda_d = lambda_e = 0.01, k_pm = k_pM = 0.01 * 1600 = 16, l_pm = 24.
// (B13): 24 > 16^2 / (16 sqrt(1 - rho^2)) <=> sqrt(1 - rho^2) > 2/3 <=> rho < sqrt(5)/3.
constexpr double kBeta = 1.4 * 15.0 / 16.0 * M_PI / 6.0;  // M_M v_dM with the controller's inertia

TEST(StabilityConditions, PaperSpacecraftHoldsUpToSqrt5Over3WithB13Binding) {
  const Checked c = prepare(test::spacecraft_scenario());
  const RhoMax r = largest_rho(c.bounds, c.eig);
  ASSERT_TRUE(r.exists);
  EXPECT_NEAR(r.rho, std::sqrt(5.0) / 3.0, 1e-9);  // bisection to 1e-12, the issue asks 1e-9
  EXPECT_LE(r.rho, std::sqrt(5.0) / 3.0);          // the lower end of the bracket: all hold there
  EXPECT_EQ(r.binding, 2);
  const Conditions at = evaluate_conditions(c.bounds, c.eig, r.rho);
  EXPECT_TRUE(at.all_hold());
  // The other sides by hand at s = sqrt(1 - rho^2) = 2/3, alpha = 1.02 rho + v_dM; 1e-9 relative
  // covers the 1e-12 offset of rho from sqrt(5)/3 (the sides are smooth in rho).
  const double rho = std::sqrt(5.0) / 3.0, s = 2.0 / 3.0, v_dM = 15.0 / 16.0 * M_PI / 6.0;
  const double alpha = 1.02 * rho + v_dM;
  EXPECT_NEAR(at.B[0].rhs, kBeta * 0.01 / s, 1e-9 * at.B[0].rhs);
  EXPECT_NEAR(at.B[1].rhs, 1.4 * (alpha + rho) + kBeta * 1.01, 1e-9 * at.B[1].rhs);
  EXPECT_NEAR(at.B[2].rhs, 24.0, 1e-9 * 24.0);
  EXPECT_NEAR(at.B[3].rhs, 2.0 / s * (35.0 + 1.4 * (alpha + rho)), 1e-9 * at.B[3].rhs);
  EXPECT_EQ(at.B[0].lhs, 16.0);
  EXPECT_EQ(at.B[1].lhs, 35.0);
  EXPECT_EQ(at.B[2].lhs, 24.0);
  EXPECT_EQ(at.B[3].lhs, 120.0);
  // Just above rho_max, (B13) alone fails.
  const Conditions above = evaluate_conditions(c.bounds, c.eig, rho + 1e-6);
  EXPECT_FALSE(above.B[2].holds());
  EXPECT_TRUE(above.B[0].holds() && above.B[1].holds() && above.B[3].holds());
}

TEST(StabilityConditions, LargestRhoMatchesTheClosedFormOfTheBindingInequality) {
  // K_v = 3 makes (B12) bind: it is linear in rho, k_vm = C_M ((2 + 2 lambda_dM) rho + v_dM) +
  // beta (1 + lambda_dM), so rho_12 = (k_vm - beta (1 + lambda_dM) - C_M v_dM) / (C_M (2 + 2 lambda_dM)).
  auto j = test::spacecraft_scenario();
  j["controller"]["Kv"] = 3.0;
  const Checked c = prepare(j);
  const RhoMax r = largest_rho(c.bounds, c.eig);
  const double v_dM = 15.0 / 16.0 * M_PI / 6.0;
  const double rho_12 = (3.0 - kBeta * 1.01 - 1.4 * v_dM) / (1.4 * 2.02);
  ASSERT_TRUE(r.exists);
  EXPECT_EQ(r.binding, 1);
  EXPECT_NEAR(r.rho, rho_12, 1e-9);
  EXPECT_NEAR(r.rho_i[2], std::sqrt(5.0) / 3.0, 1e-9);  // (B13) is unchanged by K_v
  // (B11) alone: beta lambda_dM / k_pm = sqrt(1 - rho^2).
  EXPECT_NEAR(r.rho_i[0], std::sqrt(1.0 - std::pow(kBeta * 0.01 / 16.0, 2)), 1e-9);
}

TEST(StabilityConditions, NoRhoWhenTheObserverDampingIsTooSmall) {
  // (B14) at rho -> 0+: l_vm > 2 (k_vM + C_M v_dM) = 2 (35 + 0.687) = 71.4; L_v = 60 fails for every rho.
  auto j = test::spacecraft_scenario();
  j["controller"]["Lv"] = 60.0;
  const Checked c = prepare(j);
  const RhoMax r = largest_rho(c.bounds, c.eig);
  EXPECT_FALSE(r.exists);
  EXPECT_EQ(r.binding, 3);
  EXPECT_EQ(r.rho_i[3], 0.0);
  EXPECT_NEAR(evaluate_conditions(c.bounds, c.eig, 0.0).B[3].rhs, 2.0 * (35.0 + 1.4 * 15.0 / 16.0 * M_PI / 6.0), 1e-12);
}

TEST(StabilityConditions, RegionOfAttractionAndInitialStateOfThePaperCase) {
  // (B15): c_m = 1/2 min{0.882, 1600, 2400} = 0.441, c_M = 1/2 max{1.4, 6400, 9600} = 4800.
  // zeta(0) (33): the plant starts at rest with v_d(0) = 0 and the observer exact (Q_e(0) = Q(0),
  // v_e(0) = 0), so e_e = 0, sigma_e = 0, e_de = e_d and sigma_d = Lambda_d e_d: ||zeta(0)|| =
  // ||e_d(0)|| sqrt(1 + 0.01^2), with e_d(0) the scenario's eps~_d(0).
  Checked c = prepare(test::spacecraft_scenario());
  const double rho = std::sqrt(5.0) / 3.0;
  const Region reg = region_of_attraction(c.bounds, c.eig, rho);
  EXPECT_DOUBLE_EQ(reg.c_m, 0.441);
  EXPECT_DOUBLE_EQ(reg.c_M, 4800.0);
  EXPECT_NEAR(reg.radius, rho * std::sqrt(0.441 / 4800.0), 1e-15);
  const double e0 = Vector3d(-0.0044, -0.0022, -0.0009).norm();
  const double norm = initial_norm(c.setup);
  EXPECT_NEAR(norm, e0 * std::sqrt(1.0 + 1e-4), 1e-14);  // quaternion round-off of O(1e-16)
  EXPECT_LT(norm, reg.radius);                           // the paper's run lies inside Omega_rho: 0.00500 < 0.00714
  // An initial body rate w enters as sigma_d = Lambda_d e_d - w and sigma_e = -w.
  auto j = test::spacecraft_scenario();
  j["initial"]["velocity"] = {0.01, 0.0, 0.0};
  Checked moving = prepare(j);
  const Vector3d w(0.01, 0.0, 0.0), e_d(-0.0044, -0.0022, -0.0009);
  EXPECT_NEAR(initial_norm(moving.setup), std::sqrt((0.01 * e_d - w).squaredNorm() + e_d.squaredNorm() + w.squaredNorm()), 1e-14);
}

}  // namespace
}  // namespace ofc::stability
