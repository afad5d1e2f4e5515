// The plant-input `gain` of `ofc margins` against `ofc loop`'s gain margins: the spacecraft's
// loop-at-a-time high gain margin of each channel, confirmed in the nonlinear sampled loop — the
// command of that channel times 0.95 of the margin settles (the error after the motion shrinks),
// times 1.05 does not (it grows) — and the margins search on the gain stress stops within a few
// percent of the all-channel margin.
// Deliberate breaks seen failing (each compiled into a copy of the library, 2026-12-24): the
// actuator gain ignored by the simulation (EachChannels..., MarginsSearch...), the gain of channel 0
// applied to every channel (EachChannels...), gain[i]'s channel ignored by the stress's knob (the
// search then stresses every channel: OneChannelsSearch...).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "campaign/margins.hpp"
#include "scenario/assembly.hpp"
#include "scenario/input_error.hpp"
#include "stability/loop_analysis.hpp"
#include "support/scenarios.hpp"

namespace ofc::campaign {
namespace {

nlohmann::json quiet_spacecraft(double t_final) {
  nlohmann::json j = test::spacecraft_scenario(t_final);
  j.erase("sensor");  // no noise floor: a stable loop's error decays, an unstable one's grows
  return j;
}

/// max |e_d| over [a, b) of a run of `j`.
struct Window {
  double early = 0, late = 0;
  std::string status;
};
Window error_growth(const nlohmann::json& j) {
  const scenario::Scenario sc = test::scenario_from(j);
  const scenario::Problem p = scenario::build_problem(sc);
  scenario::Instance in = scenario::build_instance(sc, p);
  const simulation::RunResult r = scenario::run(p, in);
  Window w;
  w.status = r.status;
  const std::size_t nc = r.columns.size();
  for (std::size_t row = 0; row * nc < r.data.size(); ++row) {
    const double t = r.data[row * nc];
    double e = 0;
    for (int k = 1; k <= 3; ++k) e = std::max(e, std::abs(r.data[row * nc + static_cast<std::size_t>(k)]));  // ed_1..ed_3
    if (t >= 2.5 && t < 3.5) w.early = std::max(w.early, e);
    if (t >= 5.0 && t < 6.0) w.late = std::max(w.late, e);
  }
  return w;
}

TEST(GainStress, EachChannelsGainMarginIsWhereTheSimulatedLoopStopsSettling) {
  const stability::LoopAnalysis a = stability::analyse_loop(test::scenario_from(quiet_spacecraft(6.0)));
  ASSERT_EQ(a.per_channel.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(a.per_channel[i].gain_high.value);
    const double k = *a.per_channel[i].gain_high.value;
    for (double f : {0.95, 1.05}) {
      nlohmann::json j = quiet_spacecraft(6.0);
      j["actuator"] = {{"gain", {1.0, 1.0, 1.0}}};
      j["actuator"]["gain"][i] = f * k;
      const Window w = error_growth(j);
      SCOPED_TRACE("channel " + std::to_string(i + 1) + " at " + std::to_string(f) + " x the margin " + std::to_string(k));
      if (f < 1) {
        EXPECT_EQ(w.status, "ok");
        EXPECT_LT(w.late, w.early);
      } else {
        EXPECT_TRUE(w.status != "ok" || w.late > w.early) << w.status << " " << w.early << " " << w.late;
      }
    }
  }
}

TEST(GainStress, MarginsSearchStopsBelowTheAllChannelGainMargin) {
  const scenario::Scenario sc = test::scenario_from(quiet_spacecraft(4.0));
  const stability::LoopAnalysis a = stability::analyse_loop(sc);
  // Every channel at once: the loop's high gain margin is at most the smallest loop-at-a-time one
  // (the spacecraft's axes decouple, so it is that one).
  double k = 1e300;
  for (const auto& c : a.per_channel) k = std::min(k, *c.gain_high.value);
  MarginsOptions opt;
  opt.rms_factor = 4.0;
  opt.resolution = 0.02;
  const NominalRun nominal = nominal_run(sc);
  const auto stresses = stresses_for(sc, nominal, opt);
  const auto it = std::find_if(stresses.begin(), stresses.end(),
                               [](const Stress& s) { return s.kind == StressKind::gain && s.direction == Direction::up; });
  ASSERT_NE(it, stresses.end());
  const MarginRow row = margin_of(sc, *it, nominal, opt);
  EXPECT_TRUE(row.bound_hit);
  // A finite run's rms bound is not a stability test: just beyond the margin the slowest mode's
  // modulus exceeds 1 by a fraction of a percent and the error grows too slowly to break the bound
  // in 4 s (measured: limit 3.728 = 1.012 k with resolution 2%). So the search stops within a few
  // percent of the margin on either side, which a margin wrong by 10% would miss.
  EXPECT_LE(row.limit, 1.05 * k);
  EXPECT_GE(row.limit, 0.9 * k);
}

TEST(GainStress, OneChannelsSearchStopsAtThatChannelsMarginNotTheSmallest) {
  // `--stress gain[i]/up`: channel i's gain alone. The spacecraft's axes have inertias 1, 0.63,
  // 0.85 and the same gains, so their margins differ (measured: the largest is 4.160, 1.13 x the
  // smallest, 3.684, near which the all-channel search stops: 1.012 x it above): the search on
  // gain[i] of the channel with the largest margin must stop within a few percent of that margin,
  // 0.97 k to 1.05 k (resolution 2%, the rms bound crossed just past the margin, as above), which
  // excludes the smallest margin by 8%.
  const scenario::Scenario sc = test::scenario_from(quiet_spacecraft(4.0));
  const stability::LoopAnalysis a = stability::analyse_loop(sc);
  int widest = 0;
  double smallest = 1e300;
  for (int i = 0; i < 3; ++i) {
    smallest = std::min(smallest, *a.per_channel[i].gain_high.value);
    if (*a.per_channel[i].gain_high.value > *a.per_channel[widest].gain_high.value) widest = i;
  }
  const double k = *a.per_channel[widest].gain_high.value;
  ASSERT_GT(k, 1.1 * smallest) << "the test needs channels whose margins differ";
  MarginsOptions opt;
  opt.rms_factor = 4.0;
  opt.resolution = 0.02;
  opt.only = {parse_stress_choice("gain[" + std::to_string(widest) + "]/up")};
  EXPECT_EQ(opt.only[0].channel, widest);
  const NominalRun nominal = nominal_run(sc);
  const std::vector<Stress> list = selected_stresses(sc, nominal, opt);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(label(list[0]), "gain[" + std::to_string(widest) + "]/up");
  const MarginRow row = margin_of(sc, list[0], nominal, opt);
  EXPECT_TRUE(row.bound_hit);
  EXPECT_LE(row.limit, 1.05 * k);
  EXPECT_GE(row.limit, 0.97 * k);
  // A channel the plant does not have, and a malformed index, are refused naming the stress.
  opt.only = {parse_stress_choice("gain[3]")};
  try {
    selected_stresses(sc, nominal, opt);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "gain[3]/down");
  }
  for (const char* bad : {"gain[x]", "gain[1", "delay[0]", "gain[]"})
    EXPECT_THROW(parse_stress_choice(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace ofc::campaign
