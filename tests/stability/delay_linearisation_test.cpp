/// `check`'s sampled linearisation with the actuator's delay (the state augmented with the
/// commands in flight) against the hand-built augmented discrete model of one principal axis of
/// the paper's spacecraft (tests/support/hand_axis_model.hpp), and its delay limit against the
/// hand model's and against simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario/assembly.hpp"
#include "stability/linearisation.hpp"
#include "support/hand_axis_model.hpp"
#include "support/scenarios.hpp"

namespace {

using nlohmann::json;
constexpr double kPeriod = 0.005;

ofc::stability::Linearisation linearise_with_delay(double d) {
  json j = ofc::test::spacecraft_scenario();
  j["actuator"] = {{"delay", d}};
  ofc::scenario::Setup st = ofc::scenario::build_setup(ofc::test::scenario_from(j));
  return ofc::stability::linearise(st);
}

/// The hand model's delay limit: the first T/4 grid point with radius >= 1, then bisection to 1e-7 T.
double hand_delay_limit() {
  auto radius = [](double d) {
    const double m = std::floor(d / kPeriod * (1 + 1e-12));
    double r = d - m * kPeriod;
    if (r < 1e-9 * kPeriod) r = 0;
    return ofc::test::hand_delayed_spectral_radius(1.4, kPeriod, static_cast<long>(m), r);
  };
  double lo = 0, hi = 0;
  for (int i = 1; i <= 160; ++i)
    if (radius(i * kPeriod / 4) >= 1) {
      hi = i * kPeriod / 4;
      lo = hi - kPeriod / 4;
      break;
    }
  EXPECT_GT(hi, 0.0) << "no delay limit within 40 T";
  while (hi - lo > 1e-7 * kPeriod) (radius(0.5 * (lo + hi)) < 1 ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

// The linearisation's entries carry the central-difference error (h = 1e-6 with rtol 1e-12 in the
// one-sample map: about 1e-6 relative); the existing undelayed comparison holds to 1e-5, which
// is kept here.
constexpr double kRadiusTol = 1e-5;

TEST(DelayLinearisation, SpectralRadiusMatchesTheHandAugmentedModel) {
  struct Case {
    double d;
    long m;
    double r;
  };
  // Below one sample, exactly one sample (no stop inside a sample), and beyond two samples.
  for (const Case c : {Case{0.002, 0, 0.002}, Case{0.005, 1, 0.0}, Case{0.0125, 2, 0.0025}}) {
    SCOPED_TRACE(c.d);
    const auto lin = linearise_with_delay(c.d);
    ASSERT_TRUE(lin.has_actuator);
    EXPECT_EQ(lin.delayed_commands, c.r > 0 ? c.m + 1 : c.m);
    // The undelayed chart (12: 4 states per axis) and 3 per command in flight.
    EXPECT_EQ(lin.dimension, 12);
    EXPECT_EQ(static_cast<int>(lin.multipliers.size()), 12 + 3 * lin.delayed_commands);
    EXPECT_NEAR(lin.spectral_radius, ofc::test::hand_delayed_spectral_radius(1.4, kPeriod, c.m, c.r), kRadiusTol);
  }
  // And the delay matters: at 2.5 T the radius is not the undelayed one.
  EXPECT_GT(
      std::abs(ofc::test::hand_delayed_spectral_radius(1.4, kPeriod, 2, 0.0025) - ofc::test::hand_spectral_radius(1.4, kPeriod)),
      1e-3);
}

TEST(DelayLinearisation, DelayLimitMatchesTheHandModelAndBracketsTheSimulation) {
  const auto lin = linearise_with_delay(0.0);
  ASSERT_TRUE(lin.stable_without_delay);
  ASSERT_TRUE(lin.delay_limit.has_value());
  const double d_star = hand_delay_limit();
  // The code bisects to 1e-4 T; the radius error of 1e-5 moves the crossing by 1e-5 / slope, with
  // the slope of the radius in d of order 1 / T near the crossing: 1e-3 T covers both.
  EXPECT_NEAR(*lin.delay_limit, d_star, 1e-3 * kPeriod);

  // The nonlinear, noisy loop: settled below the limit, not settled beyond it. After the motion
  // (2 s) the error decays (or grows) at the rate of the slowest multiplier.
  auto final_error = [](double d) {
    json j = ofc::test::spacecraft_scenario();
    j["actuator"] = {{"delay", d}};
    j["simulation"]["t_final"] = 6.0;
    const auto r = ofc::scenario::simulate(ofc::test::scenario_from(j));
    return r.ok() ? r.metrics.final_att : HUGE_VAL;
  };
  const double below = final_error(0.8 * d_star), beyond = final_error(1.2 * d_star);
  EXPECT_LT(below, 1e-3) << "d = " << 0.8 * d_star;
  EXPECT_GT(beyond, 10 * below) << "d = " << 1.2 * d_star;
}

}  // namespace
