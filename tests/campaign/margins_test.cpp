// `ofc margins`' library:
//  1. the linearisation's sampling-period limit is where the hand-built per-axis sampled map
//     (tests/support/hand_axis_model.hpp, independent of src/) has spectral radius 1;
//  2. the simulated period limit of the noise-free loop lies at that crossing (below it the
//     loop is robustly stable, above it a multiplier beyond 1 grows the error without bound);
//  3. a model_scale stress multiplies the controller model's inertia and mass, nothing else;
//  4. the bits limit is an integer at which every seed meets the bound and one bit fewer fails;
//  5. the same table for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/margins.hpp"
#include "scenario/assembly.hpp"
#include "support/hand_axis_model.hpp"
#include "support/scenarios.hpp"

namespace ofc::campaign {
namespace {

Stress find_stress(const scenario::Scenario& sc, const std::string& name, const std::string& direction) {
  for (const Stress& s : stresses_for(sc, {}))
    if (s.name == name && s.direction == direction) return s;
  ADD_FAILURE() << "no stress " << name << "/" << direction;
  return {};
}

TEST(Margins, SpectralRadiusPeriodLimitIsTheHandModelsCrossing) {
  // The code's multipliers agree with the hand map to 1e-5 (linearisation_test); the radius
  // changes by ~0.5 per T* near the crossing (0.977 at 0.95 T*, 1.025 at 1.05 T*), so the
  // crossings agree to ~2e-5 relative: 1e-4 of slack on each side of the bracket.
  const scenario::Scenario sc = test::scenario_from(test::spacecraft_scenario());
  const auto lim = spectral_radius_period_limit(sc, 1e-3);
  ASSERT_TRUE(lim.has_value());
  const double T_star = test::critical_period(1.4);
  EXPECT_LE(lim->lo, T_star * (1 + 1e-4));
  EXPECT_GE(lim->hi, T_star * (1 - 1e-4));
  EXPECT_LE(lim->hi / lim->lo, 1 + 1e-3 + 1e-12);
  EXPECT_NEAR(lim->spectral_radius_nominal, test::hand_spectral_radius(1.4, 0.005), 1e-5);
}

TEST(Margins, SimulatedPeriodLimitOfTheNoiseFreeLoopIsAtTheSpectralCrossing) {
  // The paper's spacecraft without its sensor, 4 s runs. Above 1.1 T* the hand radius is
  // > 1.045 per sample, a growth > 1e3 over the 4 s (as agreement_test reads it), far beyond a
  // doubled rms; at 0.85 T* it is < 0.97 and the loop returns to its tracking, so the limit
  // lies between.
  auto j = test::spacecraft_scenario();
  j.erase("sensor");
  j["simulation"]["t_final"] = 4.0;
  const scenario::Scenario sc = test::scenario_from(j);
  const double T_star = test::critical_period(1.4);
  ASSERT_GT(std::pow(test::hand_spectral_radius(1.4, 1.1 * T_star), 4.0 / (1.1 * T_star)), 1e3);
  ASSERT_LT(test::hand_spectral_radius(1.4, 0.85 * T_star), 0.97);
  MarginsOptions opt;
  opt.resolution = 0.02;
  opt.max_factor = 5;  // T up to 25 ms (radius 1.26): beyond it the tumbling runs are slow and say nothing new
  const MarginRow row = margin_of(sc, find_stress(sc, "period", "up"), nominal_run(sc), opt);
  EXPECT_TRUE(row.bound_hit) << row.reason;
  EXPECT_GT(row.limit, 0.85 * T_star) << row.reason;
  EXPECT_LT(row.limit, 1.1 * T_star) << row.reason;
}

TEST(Margins, ModelScaleMultipliesTheControllersInertiaAndMassOnly) {
  for (bool own_model : {true, false}) {
    auto j = test::spacecraft_scenario();
    if (!own_model) j.erase("controller_model");
    const scenario::Scenario sc = test::scenario_from(j);
    const Stress st = find_stress(sc, "model_scale", "down");
    const scenario::Problem base = scenario::build_problem(sc), scaled = scenario::build_problem(stressed(sc, st, 0.3));
    auto M = [](const scenario::Problem& p) {
      auto pt = p.model->make_point();
      const double y[4] = {1, 0, 0, 0};
      p.model->evaluate(y, *pt);
      return Mat(pt->M);
    };
    auto Mp = [](const scenario::Problem& p) {
      auto pt = p.plant->make_point();
      const double y[4] = {1, 0, 0, 0};
      p.plant->evaluate(y, *pt);
      return Mat(pt->M);
    };
    EXPECT_LT((M(scaled) - 0.3 * M(base)).norm(), 1e-12);
    EXPECT_LT((Mp(scaled) - Mp(base)).norm(), 1e-15);  // the plant is untouched
  }
  // Free bodies with translation: the model's mass scales too.
  auto f = nlohmann::json::parse(R"({
    "name": "one_translating_body",
    "system": { "type": "rigid_bodies", "translation": true, "bodies": [ { "inertia": [1.0, 0.63, 0.85], "mass": 2.0 } ] },
    "trajectory": { "duration": 1.0, "attitude": [ { "axis": [0, 0, 1], "angle": 0.1 } ] },
    "controller": { "type": "output_feedback", "Kp": 10, "Kv": 5, "Lambda_d": 1, "Lp": 20, "Lv": 10, "Lambda_e": 1 },
    "simulation": { "t_final": 1.0 } })");
  const scenario::Scenario sc = test::scenario_from(f);
  const scenario::Problem scaled = scenario::build_problem(stressed(sc, find_stress(sc, "model_scale", "up"), 3.0));
  auto pt = scaled.model->make_point();
  const double y[7] = {0, 0, 0, 1, 0, 0, 0};
  scaled.model->evaluate(y, *pt);
  EXPECT_NEAR(pt->M(0, 0), 6.0, 1e-12);
  EXPECT_NEAR(pt->M(3, 3), 3.0, 1e-12);
}

TEST(Margins, BitsLimitIsAnIntegerWhereOneBitFewerFails) {
  auto j = test::spacecraft_scenario();
  j["simulation"]["t_final"] = 2.5;
  const scenario::Scenario sc = test::scenario_from(j);
  MarginsOptions opt;
  opt.seeds = {1, 2};
  const NominalRun nominal = nominal_run(sc);
  const Stress st = find_stress(sc, "bits", "down");
  EXPECT_EQ(st.nominal, 12.0);
  const MarginRow row = margin_of(sc, st, nominal, opt);
  ASSERT_TRUE(row.bound_hit) << row.reason;
  EXPECT_EQ(row.limit, std::round(row.limit));
  ASSERT_GT(row.limit, 1.0);
  // Independent evaluations at the limit and one bit fewer, over both seeds.
  const auto at = evaluate(sc, st, row.limit, nominal, opt), below = evaluate(sc, st, row.limit - 1, nominal, opt);
  ASSERT_EQ(at.size(), 2u);
  for (const auto& p : at) EXPECT_TRUE(p.meets) << p.status << " rms_att " << p.metrics.rms_att;
  EXPECT_TRUE(!below[0].meets || !below[1].meets);
  for (const auto& p : at) EXPECT_LE(p.metrics.rms_att, 2.0 * nominal.metrics.rms_att);
}

TEST(Margins, SameTableForAnyNumberOfThreads) {
  auto j = test::spacecraft_scenario();
  j["simulation"]["t_final"] = 2.5;
  const scenario::Scenario sc = test::scenario_from(j);
  MarginsOptions opt;
  opt.seeds = {1, 2};
  opt.resolution = 0.2;
  opt.max_factor = 4;
  const NominalRun nominal = nominal_run(sc);
  std::atomic<bool> stop{false};
  opt.jobs = 1;
  const auto one = margins(sc, nominal, opt, stop);
  opt.jobs = 2;
  const auto two = margins(sc, nominal, opt, stop);
  ASSERT_EQ(one.size(), stresses_for(sc, opt).size());
  ASSERT_EQ(two.size(), one.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].stress.name, two[k].stress.name);
    EXPECT_EQ(one[k].limit, two[k].limit);
    EXPECT_EQ(one[k].reason, two[k].reason);
    EXPECT_EQ(one[k].points.size(), two[k].points.size());
  }
}

}  // namespace
}  // namespace ofc::campaign
