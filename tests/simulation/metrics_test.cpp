// The metrics of docs/reference/outputs.md against hand computations: over the logged rows for the tracking
// errors, over every control sample for `chatter`, and the last logged row for final_pos/att.
#include "simulation/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "scenario/assembly.hpp"
#include "support/run_columns.hpp"
#include "support/scenarios.hpp"

namespace ofc::simulation {
namespace {

TEST(Metrics, AccumulatorFollowsTheDefinitionsOnAHandSequence) {
  // Commands (3, 4), (0, 0), (1, 1): differences of squared norm 25 and 2, chatter sqrt(27 / 2).
  // Tracking rows (pos, att) = (3, 1), (4, 0), (0, 2): rms_pos = sqrt(25 / 3), max_pos = 4,
  // rms_att = sqrt(5 / 3), max_att = 2, final values those of the last row. Sums of a few exact
  // small integers: only the final sqrt rounds, 1 ulp (EXPECT_DOUBLE_EQ).
  MetricsAccumulator acc(true);
  const double c[3][2] = {{3, 4}, {0, 0}, {1, 1}};
  for (const auto& ck : c) acc.add_command(ck, 2);
  acc.add_tracking(3, 1);
  acc.add_tracking(4, 0);
  acc.add_tracking(0, 2);
  const Metrics m = acc.result();
  EXPECT_TRUE(m.has_position);
  EXPECT_DOUBLE_EQ(m.chatter, std::sqrt(27.0 / 2.0));
  EXPECT_DOUBLE_EQ(m.rms_pos, std::sqrt(25.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.rms_att, std::sqrt(5.0 / 3.0));
  EXPECT_EQ(m.max_pos, 4.0);
  EXPECT_EQ(m.max_att, 2.0);
  EXPECT_EQ(m.final_pos, 0.0);
  EXPECT_EQ(m.final_att, 2.0);
  // One command gives no difference: chatter 0, not NaN.
  MetricsAccumulator single(false);
  single.add_command(c[0], 2);
  EXPECT_EQ(single.result().chatter, 0.0);
}

/// docs/reference/outputs.md by hand over the logged rows of the columns prefix1..prefix_count.
double chatter_of(const RunResult& r, const std::string& prefix, int count) {
  const std::size_t w = r.columns.size();
  double sum = 0.0;
  for (std::size_t k = 1; k < r.row_count(); ++k)
    for (int j = 1; j <= count; ++j) {
      const std::size_t c = test::column(r, prefix + std::to_string(j));
      sum += std::pow(r.data[k * w + c] - r.data[(k - 1) * w + c], 2);
    }
  return std::sqrt(sum / static_cast<double>(r.row_count() - 1));
}

nlohmann::json paper_arm_scenario() {
  std::ifstream in(std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json");
  return nlohmann::json::parse(in);
}

TEST(Metrics, ArmChatterIsThatOfTheJointTorquesAtEverySample) {
  // docs/reference/outputs.md: the actuator command of the manipulator is tau, not u. 0.3 s of the paper's arm
  // (16-bit noisy encoders, 1 ms): chatter by hand from the tau_1..tau_6 columns of a log_every = 1
  // run equals the metric of that run and of a log_every = 5 run (same run, other logging), to
  // 1e-12 relative (the same sums in another order). The u columns (N, N m in operational space)
  // give another value, by more than 10%, so the test sees which command is used.
  const std::string file = std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json";
  nlohmann::json j = paper_arm_scenario();
  j["simulation"]["t_final"] = 0.3;
  j["simulation"]["log_every"] = 1;
  const RunResult all = simulate(test::scenario_from(j, file));
  j["simulation"]["log_every"] = 5;
  const RunResult sparse = simulate(test::scenario_from(j, file));
  ASSERT_TRUE(all.ok()) << all.status;
  ASSERT_TRUE(sparse.ok()) << sparse.status;
  ASSERT_EQ(all.row_count(), 301u);
  ASSERT_EQ(sparse.row_count(), 61u);
  const double by_hand = chatter_of(all, "tau_", 6);
  EXPECT_NEAR(all.metrics.chatter, by_hand, 1e-12 * by_hand);
  EXPECT_NEAR(sparse.metrics.chatter, by_hand, 1e-12 * by_hand);
  EXPECT_GT(std::abs(chatter_of(all, "u_", 6) - by_hand), 0.1 * by_hand);
}

TEST(Metrics, ContinuousTimeChatterIsOverTheLoggedRows) {
  // docs/model.md §3: in continuous time the command is evaluated at the logged instants (log_period), and
  // chatter is taken over those rows. Paper's spacecraft without sampling, 1 s, rows every 2 ms.
  nlohmann::json j = test::spacecraft_scenario();
  j["sampling"]["period"] = 0.0;
  j.erase("sensor");
  j["simulation"] = {{"t_final", 1.0}, {"log_period", 0.002}};
  const RunResult r = simulate(test::scenario_from(j));
  ASSERT_TRUE(r.ok()) << r.status;
  ASSERT_EQ(r.row_count(), 501u);
  const double by_hand = chatter_of(r, "u_", 3);
  EXPECT_NEAR(r.metrics.chatter, by_hand, 1e-12 * by_hand);
  // And rms_att / max_att / final_att over the same rows, by hand from ed_1..ed_3.
  double sum = 0.0, mx = 0.0, last = 0.0;
  const std::size_t w = r.columns.size();
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    double e2 = 0.0;
    for (int i = 1; i <= 3; ++i) e2 += std::pow(r.data[k * w + test::column(r, "ed_" + std::to_string(i))], 2);
    sum += e2;
    mx = std::max(mx, std::sqrt(e2));
    last = std::sqrt(e2);
  }
  EXPECT_NEAR(r.metrics.rms_att, std::sqrt(sum / r.row_count()), 1e-12 * mx);
  EXPECT_NEAR(r.metrics.max_att, mx, 1e-15 * mx);
  EXPECT_NEAR(r.metrics.final_att, last, 1e-15 * mx);
  EXPECT_FALSE(r.metrics.has_position);
}

}  // namespace
}  // namespace ofc::simulation
