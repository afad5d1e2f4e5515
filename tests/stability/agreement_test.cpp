// The check and the simulation agree: what the conditions accept converges with V (B1)
// non-increasing; what the linearisation calls unstable does not converge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stability/conditions.hpp"
#include "stability/linearisation.hpp"
#include "support/hand_axis_model.hpp"
#include "support/scenarios.hpp"

namespace ofc::stability {
namespace {

/// The paper's spacecraft, exact model, no sensor, at the given period (0: continuous time).
nlohmann::json exact_spacecraft(double period, double t_final) {
  auto j = test::spacecraft_scenario();
  j.erase("controller_model");
  j.erase("sensor");
  j["sampling"]["period"] = period;
  j["simulation"] = {{"t_final", t_final}, {"rtol", 1e-10}, {"atol", 1e-12}, {"log_period", 0.01}};
  return j;
}

struct History {
  simulation::RunResult run;
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(run.columns.begin(), run.columns.end(), name) - run.columns.begin());
  }
  double at(std::size_t row, const std::string& name) const { return run.data[row * run.columns.size() + column(name)]; }
  /// ||[e_d; e_e]|| at a row.
  double error(std::size_t row) const {
    double e2 = 0;
    for (const char* c : {"ed_1", "ed_2", "ed_3", "ee_1", "ee_2", "ee_3"}) e2 += std::pow(at(row, c), 2);
    return std::sqrt(e2);
  }
};

History simulate(const nlohmann::json& j) { return {scenario::simulate(test::scenario_from(j))}; }

TEST(StabilityAgreement, AcceptedGainsFromInsideOmegaConvergeWithVNonIncreasing) {
  // The check accepts the paper's gains with the exact model (rho_max = sqrt(5)/3, (B13)) and the
  // paper's initial state lies inside Omega_rho; Theorem 1 then promises V non-increasing and
  // exponential convergence of the continuous-time, noise-free loop. V may not grow by more than
  // the integrator's relative tolerance between logged rows; by t = 6 s the errors have decayed
  // by more than 1e-6 (slowest linear rate 7.8 1/s over the 4 s at rest).
  const auto j = exact_spacecraft(0.0, 6.0);
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  const ModelBounds b = model_bounds(*st.model, *st.motion, st.s0.data());
  const GainEigenvalues g = gain_eigenvalues(st.gains);
  const RhoMax r = largest_rho(b, g);
  ASSERT_TRUE(r.exists);
  const Region reg = region_of_attraction(b, g, r.rho);
  ASSERT_LT(initial_norm(st), reg.radius);

  const History h = simulate(j);
  ASSERT_TRUE(h.run.ok()) << h.run.status;
  const std::size_t rows = h.run.row_count();
  int increases = 0;
  for (std::size_t k = 1; k < rows; ++k)
    if (h.at(k, "V") > h.at(k - 1, "V") * (1 + 1e-9) + 1e-18) ++increases;
  EXPECT_EQ(increases, 0);
  EXPECT_LT(h.error(rows - 1), 1e-6 * h.error(0));
}

TEST(StabilityAgreement, ConditionsFailYetTheLoopConvergesWhenTheLinearisationIsStable) {
  // L_v = 30 fails (B14) for every rho (it needs L_v > 71.4) but the linearisation is stable: the
  // conditions are sufficient only. The simulation converges (error down by 1e-2 in 6 s at the
  // linear rate of about 1.4 1/s).
  auto j = exact_spacecraft(0.0, 6.0);
  j["controller"]["Lv"] = 30;
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  EXPECT_FALSE(largest_rho(model_bounds(*st.model, *st.motion, st.s0.data()), gain_eigenvalues(st.gains)).exists);
  const Linearisation lin = linearise(st);
  ASSERT_LT(lin.max_real_part, 0.0);
  const History h = simulate(j);
  ASSERT_TRUE(h.run.ok()) << h.run.status;
  EXPECT_LT(h.error(h.run.row_count() - 1), 1e-2 * h.error(0));
}

TEST(StabilityAgreement, LinearlyUnstableContinuousLoopDoesNotConverge) {
  // L_v = 20: too little observer damping, an eigenvalue with positive real part (about +1.2 1/s).
  // The simulation does not converge: the error at the end exceeds the initial one.
  auto j = exact_spacecraft(0.0, 4.0);
  j["controller"]["Lv"] = 20;
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  const Linearisation lin = linearise(st);
  ASSERT_GT(lin.max_real_part, 0.0);
  const History h = simulate(j);
  EXPECT_TRUE(!h.run.ok() || h.error(h.run.row_count() - 1) > h.error(0)) << h.run.status;
}

TEST(StabilityAgreement, SampledLoopDivergesWhereTheSpectralRadiusExceedsOne) {
  // The exact-model spacecraft sampled on either side of the period T* where the hand-derived
  // per-axis map (support/hand_axis_model.hpp) loses stability, found by bisection: 20% below
  // and 20% above. The code's linearisation agrees with the hand model on which side it is; the
  // noise-free sampled simulation converges below (error down by 1e-2 in 4 s) and leaves the
  // neighbourhood above (final error beyond the initial one, or a divergence). The hand radius
  // over the 4 s is checked to make these outcomes unambiguous: rho^K < 1e-4 below (two decades
  // beyond the asserted 1e-2 for the transient's constant and the 2 s of motion), rho^K > 1e4 above.
  const double T_star = test::critical_period(1.0);
  for (const double f : {0.8, 1.2}) {
    const double T = f * T_star;
    SCOPED_TRACE("T = " + std::to_string(T) + " s, T* = " + std::to_string(T_star) + " s");
    const double growth = std::pow(test::hand_spectral_radius(1.0, T), 4.0 / T);
    const auto j = exact_spacecraft(T, 4.0);
    scenario::Setup st = scenario::build_setup(test::scenario_from(j));
    const Linearisation lin = linearise(st);
    const History h = simulate(j);
    const double final_error = h.run.ok() ? h.error(h.run.row_count() - 1) : INFINITY;
    if (f < 1) {
      ASSERT_LT(growth, 1e-4);
      EXPECT_LT(lin.spectral_radius, 1.0);
      EXPECT_LT(final_error, 1e-2 * h.error(0)) << h.run.status;
    } else {
      ASSERT_GT(growth, 1e4);
      EXPECT_GT(lin.spectral_radius, 1.0);
      EXPECT_GT(final_error, h.error(0)) << h.run.status;
    }
  }
}

}  // namespace
}  // namespace ofc::stability
