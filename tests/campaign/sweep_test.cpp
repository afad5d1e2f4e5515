// The campaign layer in-process: sweep expansion (grid, list, Monte Carlo, seeds), overrides by
// dotted path, the ordered thread pool, a sweep run against `simulate` of the same scenario, and
// the per-point summary against a hand computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <set>

#include "campaign/ordered_pool.hpp"
#include "campaign/sweep.hpp"
#include "io/output_file.hpp"
#include "io/sweep_csv.hpp"
#include "io/sweep_file.hpp"
#include "io/sweep_summary.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::campaign {
namespace {

using nlohmann::json;

class SweepTest : public test::CliTest {
 protected:
  SweepSpec spec(const json& sweep) {
    json base = test::spacecraft_scenario();
    base["simulation"]["t_final"] = 0.5;
    write_scenario(base, "base.json");
    json s = sweep;
    s["base"] = "base.json";
    test::write_text(path("sweep.json"), s.dump(2));
    return io::load_sweep(path("sweep.json"));
  }
};

TEST_F(SweepTest, GridRowCountIsTheProductOfItsListsTimesTheSeeds) {
  const SweepSpec s = spec(json::parse(R"({"grid": {"controller.Kp": [800, 1600, 3200], "controller.Lv": [60, 120]},
                                               "seeds": [1, 2, 3, 4]})"));
  const SweepPlan plan(s);
  EXPECT_EQ(plan.point_count(), 3 * 2);
  EXPECT_EQ(plan.run_count(), 3 * 2 * 4);
  // The last key varies fastest, then the seed: run 5 = point 1 (Kp 800, Lv 120), seed 2.
  const auto ov = plan.overrides(5);
  ASSERT_EQ(ov.size(), 3u);
  EXPECT_EQ(ov[0].path, "controller.Kp");
  EXPECT_EQ(ov[0].value.value.number, 800);
  EXPECT_EQ(ov[1].value.value.number, 120);
  EXPECT_EQ(ov[2].path, "sensor.seed");
  EXPECT_EQ(ov[2].value.value.number, 2);
  EXPECT_EQ(plan.overrides(23)[0].value.value.number, 3200);
  EXPECT_EQ(plan.source_key(5, 1), "grid.controller.Lv[1]");
}

TEST_F(SweepTest, GridKeepsTheFileKeyOrderNotTheAlphabet) {
  // "z..." before "a..." in the file: z must vary slowest.
  test::write_text(path("base.json"), test::spacecraft_scenario().dump());
  test::write_text(path("sweep.json"),
                   R"({"base": "base.json", "grid": {"sensor.seed": [1, 2], "controller.Kp": [800, 1600, 3200]}})");
  const SweepSpec s = io::load_sweep(path("sweep.json"));
  const SweepPlan plan(s);
  ASSERT_EQ(plan.paths()[0], "sensor.seed");
  EXPECT_EQ(plan.overrides(1)[0].value.value.number, 1);
  EXPECT_EQ(plan.overrides(1)[1].value.value.number, 1600);
}

TEST_F(SweepTest, MonteCarloDrawsAreReproducibleFromTheirSeedAndInsideTheirLaws) {
  const json mc = json::parse(R"({"monte_carlo": {"runs": 400, "seed": 7, "parameters": {
      "controller.Kp": {"log_uniform": [400, 6400]}, "controller.Kv": {"uniform": [10, 20]},
      "controller.Lambda_d": {"normal": [0.01, 0.001]}}}})");
  const SweepSpec a = spec(mc);
  const SweepPlan p1(a), p2(a);
  json other = mc;
  other["monte_carlo"]["seed"] = 8;
  const SweepSpec b = spec(other);
  const SweepPlan p3(b);
  double mean_log = 0, mean_kv = 0, mean_l = 0;
  for (long i = 0; i < 400; ++i) {
    const auto x = p1.overrides(i), y = p2.overrides(i);
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(x[k].value.value.number, y[k].value.value.number);
    const double kp = x[0].value.value.number, kv = x[1].value.value.number;
    EXPECT_GE(kp, 400);
    EXPECT_LE(kp, 6400);
    EXPECT_GE(kv, 10);
    EXPECT_LE(kv, 20);
    mean_log += std::log2(kp / 400) / 400;
    mean_kv += kv / 400;
    mean_l += x[2].value.value.number / 400;
  }
  EXPECT_NE(p3.overrides(0)[0].value.value.number, p1.overrides(0)[0].value.value.number);
  // Means within 4 standard errors: log2-uniform on [0, 4] (sd 4/sqrt 12), uniform [10, 20]
  // (sd 10/sqrt 12), normal (sd 0.001), n = 400.
  EXPECT_NEAR(mean_log, 2.0, 4 * (4 / std::sqrt(12.0)) / 20);
  EXPECT_NEAR(mean_kv, 15.0, 4 * (10 / std::sqrt(12.0)) / 20);
  EXPECT_NEAR(mean_l, 0.01, 4 * 0.001 / 20);
}

TEST(Override, ScalarGainSplitsIntoBlocksAndIndicesReachArrayElements) {
  json doc = test::spacecraft_scenario();
  io::apply_override(doc, "controller.Kp.attitude", 800, false, "s.json", "grid.controller.Kp.attitude");
  EXPECT_EQ(doc["controller"]["Kp"], json::parse(R"({"attitude": 800})"));
  json arm = json::parse(R"({"system": {"type": "manipulator"}, "controller": {"Kv": 50}})");
  io::apply_override(arm, "controller.Kv.attitude", 70, true, "s.json", "k");
  EXPECT_EQ(arm["controller"]["Kv"], json::parse(R"({"attitude": 70, "position": 50})"));
  io::apply_override(doc, "controller_model.inertia[1]", 0.9, false, "s.json", "k");
  EXPECT_EQ(doc["controller_model"]["inertia"][1], 0.9);
  io::apply_override(doc, "simulation.integrator", "arkode_erk", false, "s.json", "k");
  EXPECT_EQ(doc["simulation"]["integrator"], "arkode_erk");
  try {
    io::apply_override(doc, "name.x", 1, false, "sweep.json", "grid.name.x");
    FAIL() << "a path through a string must be refused";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "sweep.json");
    EXPECT_EQ(e.key_path(), "grid.name.x");
  }
  EXPECT_THROW(io::apply_override(doc, "controller_model.inertia[7]", 1, false, "s", "k"), io::InputError);
  EXPECT_THROW(io::apply_override(doc, "controller..Kp", 1, false, "s", "k"), io::InputError);
}

TEST_F(SweepTest, ARunHasTheMetricsOfSimulateOnTheSameScenario) {
  const SweepSpec s = spec(json::parse(R"({"grid": {"controller.Kp": [1200]}, "seeds": [3]})"));
  const Sweep sweep(s);
  const SweepRow row = sweep.run(0);
  json doc = test::spacecraft_scenario();
  doc["simulation"]["t_final"] = 0.5;
  doc["controller"]["Kp"] = 1200;
  doc["sensor"]["seed"] = 3;
  const simulation::RunResult r = scenario::simulate(test::scenario_from(doc, path("base.json")));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(row.status, "ok");
  EXPECT_EQ(row.metrics.rms_att, r.metrics.rms_att);  // the same computation, bit for bit
  EXPECT_EQ(row.metrics.chatter, r.metrics.chatter);
  EXPECT_EQ(row.metrics.final_att, r.metrics.final_att);
  EXPECT_EQ(sweep.run(0).metrics.chatter, row.metrics.chatter);  // the same run again: same result
  // Theorem 1's verdict for Kp = 1200 (Lambda_d K_p = 12 for all axes): by hand as in
  // conditions_test, (B13) l_pm = 24 > k_pM^2 / (k_pm sqrt(1 - rho^2)) = 12 / sqrt(1 - rho^2)
  // binds if nothing else does, at rho = sqrt(3)/2.
  ASSERT_TRUE(row.rho_max.has_value());
  EXPECT_LE(*row.rho_max, std::sqrt(3.0) / 2 + 1e-9);
}

TEST_F(SweepTest, ADivergingGainSetIsAFailedRowNotAnAbort) {
  // K_p 1e7 at T = 5 ms: the sampled loop's gain per sample is far beyond 2, so it diverges.
  const SweepSpec s = spec(json::parse(R"({"list": [{"controller.Kp": 1600}, {"controller.Kp": 1e7}]})"));
  const Sweep sweep(s);
  EXPECT_EQ(sweep.run(0).status, "ok");
  const SweepRow bad = sweep.run(1);
  EXPECT_EQ(bad.outcome, simulation::Outcome::diverged);
  EXPECT_EQ(bad.status.rfind("diverged", 0), 0u) << bad.status;
}

TEST_F(SweepTest, AnInvalidVariedValueNamesTheSweepFileThePathAndTheValue) {
  const SweepSpec s = spec(json::parse(R"({"grid": {"controller.Lv": [120, -5]}})"));
  const Sweep sweep(s);
  try {
    sweep.validate();
    FAIL() << "Lv = -5 must be refused before any run";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), path("sweep.json"));
    EXPECT_EQ(e.key_path(), "grid.controller.Lv[1]");
    EXPECT_NE(std::string(e.what()).find("-5"), std::string::npos) << e.what();
  }
}

TEST(OrderedPool, EmitsEveryResultInIndexOrderWhateverTheThreadCount) {
  std::atomic<bool> stop{false};
  for (int jobs : {1, 2, 5}) {
    std::vector<long> seen;
    const std::function<long(long)> work = [](long k) {
      volatile double x = 0;  // uneven work, so completion order differs from index order
      for (long i = 0; i < (k % 7) * 20000; ++i) x = x + 1;
      return k * k;
    };
    const std::function<void(long, long&)> emit = [&](long k, long& r) {
      EXPECT_EQ(r, k * k);
      seen.push_back(k);
    };
    EXPECT_EQ(ordered_parallel<long>(300, jobs, stop, work, emit, 8), 300);
    ASSERT_EQ(seen.size(), 300u);
    for (long k = 0; k < 300; ++k) ASSERT_EQ(seen[k], k);
  }
}

TEST(OrderedPool, AStopStartsNothingNewAndEmitsAContiguousPrefix) {
  std::atomic<bool> stop{false};
  std::atomic<long> started{0};
  std::vector<long> seen;
  const std::function<long(long)> work = [&](long k) {
    ++started;
    if (k == 50) stop = true;
    return k;
  };
  const std::function<void(long, long&)> emit = [&](long k, long&) { seen.push_back(k); };
  const long n = ordered_parallel<long>(100000, 2, stop, work, emit);
  EXPECT_LT(started.load(), 100000);
  EXPECT_EQ(static_cast<long>(seen.size()), n);
  for (long k = 0; k < n; ++k) ASSERT_EQ(seen[k], k);
  EXPECT_GE(n, 50);
}

TEST(Summary, MeanNearestRankP95AndMaxPerParameterSetByHand) {
  const std::vector<std::string> cols{"index",     "controller.Kp", "sensor.seed", "rms_pos", "max_pos", "rms_att", "max_att",
                                      "final_pos", "final_att",     "chatter",     "status",  "rho_max", "binding"};
  io::SummaryBuilder b(cols, 4);
  const double att[8] = {1, 2, 3, 10, 5, 6, 7, 8};
  for (int i = 0; i < 8; ++i)
    b.add(std::vector<std::string>{std::to_string(i), i < 4 ? "800" : "1600", std::to_string(i % 4 + 1), "", "",
                                   io::format_double(att[i]), "1", "", "0.5", "2", i == 7 ? "diverged at t=1" : "ok", "",
                                   "(B13)"});
  const auto rows = b.finish();
  const auto c = b.columns();
  ASSERT_EQ(rows.size(), 2u);
  auto at = [&](int r, const std::string& name) { return rows[r][std::find(c.begin(), c.end(), name) - c.begin()]; };
  EXPECT_EQ(at(0, "controller.Kp"), "800");
  EXPECT_EQ(std::find(c.begin(), c.end(), "sensor.seed"), c.end());
  EXPECT_EQ(at(0, "runs"), "4");
  EXPECT_EQ(at(0, "rms_att_mean"), "4");  // (1 + 2 + 3 + 10) / 4
  EXPECT_EQ(at(0, "rms_att_p95"), "10");  // ceil(0.95 * 4) = 4th smallest
  EXPECT_EQ(at(0, "rms_att_max"), "10");
  EXPECT_EQ(at(1, "failed"), "1");
  EXPECT_EQ(at(1, "rms_att_mean"), "6");  // the failed run (8) is left out: (5 + 6 + 7) / 3
  EXPECT_EQ(at(1, "rms_pos_mean"), "");   // n = 0: no position metrics
}

TEST(SweepCsv, QuotingRoundTripsAndShardSlicesCoverEveryRunOnce) {
  const std::vector<std::string> f{"1", "a,b", "say \"hi\"", "", "[1,2]"};
  std::string line = io::csv_line(f);
  line.pop_back();
  EXPECT_EQ(io::split_csv_line(line), f);
  for (int n : {1, 3, 7})
    for (long runs : {0L, 1L, 10L, 23L}) {
      std::set<long> all;
      for (int k = 1; k <= n; ++k)
        for (long j = 0; j < io::shard_run_count(runs, k, n); ++j) EXPECT_TRUE(all.insert(io::shard_run_index(j, k, n)).second);
      EXPECT_EQ(static_cast<long>(all.size()), runs);
      if (runs) {
        EXPECT_EQ(*all.rbegin(), runs - 1);
      }
    }
}

}  // namespace
}  // namespace ofc::campaign
