// `ofc margins`' library:
//  1. the linearisation's sampling-period limit is where the hand-built per-axis sampled map
//     (tests/support/hand_axis_model.hpp, independent of src/) has spectral radius 1;
//  2. the simulated period limit of the noise-free loop lies at that crossing (below it the
//     loop is robustly stable, above it a multiplier beyond 1 grows the error without bound);
//  3. a model_scale stress multiplies the controller model's inertia and mass, nothing else;
//  4. the bits limit is an integer at which every seed meets the bound and one bit fewer fails;
//  5. the same table for 1 and 2 threads;
//  6. the simulated delay limit of the noise-free loop lies at the hand-built delayed map's
//     crossing, and the linearised delay limit is that crossing;
//  7. the limit stress is a fraction of the nominal run's max |command|: at 1 nothing is clamped.
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/margins.hpp"
#include "scenario/assembly.hpp"
#include "support/hand_axis_model.hpp"
#include "support/scenarios.hpp"

namespace ofc::campaign {
namespace {

Stress find_stress(const scenario::Scenario& sc, const std::string& name, const std::string& direction) {
  const StressChoice c = parse_stress_choice(name + "/" + direction);
  for (const Stress& s : stresses_for(sc, nominal_run(sc), {}))
    if (s.kind == c.kind && s.direction == *c.direction) return s;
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
  ASSERT_EQ(one.size(), stresses_for(sc, nominal, opt).size());
  ASSERT_EQ(two.size(), one.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(label(one[k].stress), label(two[k].stress));
    EXPECT_EQ(one[k].limit, two[k].limit);
    EXPECT_EQ(one[k].reason, two[k].reason);
    EXPECT_EQ(one[k].points.size(), two[k].points.size());
  }
}

/// The delay at which the hand-built delayed axis map (tests/support/hand_axis_model.hpp) reaches
/// spectral radius 1 for the spacecraft's gains at T, by bisection on d = m T + r.
double hand_delay_crossing(double factor, double T) {
  auto radius = [&](double d) {
    const long m = static_cast<long>(std::floor(d / T + 1e-12));
    return test::hand_delayed_spectral_radius(factor, T, m, d - static_cast<double>(m) * T);
  };
  double lo = 0, hi = T;
  while (radius(hi) < 1.0) lo = hi, hi += T;
  while (hi - lo > 1e-7 * T) {
    const double mid = 0.5 * (lo + hi);
    (radius(mid) < 1.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Margins, SimulatedDelayLimitOfTheNoiseFreeLoopIsAtTheHandCrossing) {
  auto j = test::spacecraft_scenario();
  j.erase("sensor");
  j["simulation"]["t_final"] = 4.0;
  const scenario::Scenario sc = test::scenario_from(j);
  const double T = 0.005, d_star = hand_delay_crossing(1.4, T);
  auto hand_radius = [&](double d) {
    const long m = static_cast<long>(std::floor(d / T));
    return test::hand_delayed_spectral_radius(1.4, T, m, d - static_cast<double>(m) * T);
  };
  // Above 1.15 d* the error grows by > 1e3 over the 4 s; below 0.85 d* the loop settles at
  // least as fast as a radius 0.99 per sample: the simulated limit (rms doubled) lies between.
  ASSERT_GT(std::pow(hand_radius(1.15 * d_star), 4.0 / T), 1e3);
  ASSERT_LT(hand_radius(0.85 * d_star), 0.99);
  MarginsOptions opt;
  opt.resolution = 0.05;  // of T: 0.25 ms
  opt.max_factor = 4;     // d up to 4 T, beyond the crossing
  const Stress st = find_stress(sc, "delay", "up");
  EXPECT_EQ(st.nominal, 0.0);
  const MarginRow row = margin_of(sc, st, nominal_run(sc), opt);
  EXPECT_TRUE(row.bound_hit) << row.reason;
  EXPECT_GT(row.limit, 0.85 * d_star) << row.reason;
  EXPECT_LT(row.limit, 1.15 * d_star) << row.reason;
  EXPECT_NEAR(row.resolution, 0.05 * T, 1e-15);
  // The linearised limit: check's augmented linearisation, bisected to 1e-4 T, against the hand
  // map's crossing (the two maps' multipliers agree to ~1e-5, delay_linearisation_test).
  const auto lin = linearised_delay_limit(sc);
  ASSERT_TRUE(lin.has_value());
  ASSERT_TRUE(lin->limit.has_value());
  EXPECT_NEAR(*lin->limit, d_star, 2e-4 * T + 1e-3 * d_star);
}

TEST(Margins, LimitStressIsAFractionOfTheNominalMaxCommand) {
  auto j = test::spacecraft_scenario();
  j["simulation"]["t_final"] = 2.5;
  const scenario::Scenario sc = test::scenario_from(j);
  const NominalRun nominal = nominal_run(sc);
  const Stress st = find_stress(sc, "limit", "down");
  EXPECT_EQ(st.unit, nominal.metrics.max_command);
  auto run = [&](double f) {
    const scenario::Scenario s = stressed(sc, st, f);
    EXPECT_TRUE(s.actuator.given);
    if (s.actuator.limit.size() != 1u) {
      ADD_FAILURE() << "expected one limit for every channel";
      return simulation::Metrics{};
    }
    EXPECT_DOUBLE_EQ(s.actuator.limit[0], f * nominal.metrics.max_command);
    const scenario::Problem p = scenario::build_problem(s);
    return scenario::run(p, scenario::build_instance(s, p)).metrics;
  };
  // At f = 1 the limit is the largest |c| of the run itself: clamp(c, -L, L) = c at every sample,
  // so the run is the nominal one, bit for bit, and nothing is saturated.
  const simulation::Metrics at_one = run(1.0);
  EXPECT_EQ(at_one.saturated, 0.0);
  EXPECT_EQ(at_one.rms_att, nominal.metrics.rms_att);
  EXPECT_EQ(at_one.chatter, nominal.metrics.chatter);
  // Just below, the largest command is clamped at least once.
  EXPECT_GT(run(0.999).saturated, 0.0);
}

}  // namespace
}  // namespace ofc::campaign
