// `ofc tune`'s routes to a constrained optimum, on a problem whose answer is known: the paper's
// spacecraft with an exact sensor, one parameter Kp, J = rms_att (which falls as Kp grows, checked
// first) and Theorem 1's rho_max >= 0.8 as the constraint. With Kv, Lv fixed only (B13) depends on
// Kp: k_p / l_p = 0.01 Kp / 24 < sqrt(1 - 0.8^2) = 0.6, so the feasible set is Kp < 1440 and the
// constrained optimum is Kp* = 1440 (the other three inequalities hold at 0.8, checked in closed
// form, tests/support/theorem_one.hpp). Every route must end feasible (Kp < 1440) and near Kp*:
// native constraints (LN_COBYLA, GN_ISRES), the penalty for a global algorithm (GN_DIRECT_L),
// AUGLAG (LN_BOBYQA), an accepted constraint_method override, stability_rho (the same condition
// under its other name), and a local polish. Also: the spectral_radius constraint against the
// hand-built sampled map (tests/support/hand_axis_model.hpp), max_seconds, the holdout_seeds
// default, aggregate max and p95 against a sweep of the same seeds, and exit 1 when nothing is
// feasible.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "io/sweep_csv.hpp"
#include "support/csv_rows.hpp"
#include "support/hand_axis_model.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "support/theorem_one.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kKpStar = 1440.0;  // 2400 sqrt(1 - 0.8^2)

class TuneRoutesCli : public test::CliTest {
 protected:
  /// The base: exact sensor, 1 s runs, Lv = 240 so that (B14) does not bind at rho = 0.8.
  json base() {
    json b = test::spacecraft_scenario();
    b.erase("sensor");
    b["simulation"]["t_final"] = 1.0;
    b["controller"]["Lv"] = 240;
    return b;
  }
  std::string write_tune(const json& extra, const std::string& name = "t.json") {
    write_scenario(base(), "base.json");
    json t = json::parse(R"({"base": "base.json", "max_evals": 30,
      "parameters": {"controller.Kp": {"min": 400, "max": 3200, "log": true, "start": 800}},
      "objective": {"weights": {"rms_att": 1}}, "seeds": [1], "holdout_seeds": [2],
      "constraints": {"rho_max": 0.8}})");
    t.update(extra);
    test::write_text(path(name), t.dump(2));
    return path(name);
  }
  struct Tuned {
    test::Process run;
    double kp = NAN;
  };
  Tuned tune(const json& extra, const std::string& tag) {
    Tuned t;
    t.run = test::run_ofc("tune " + write_tune(extra, tag + ".json") + " -q --jobs 1 --out " + path(tag + "_out.json") +
                          " --evaluations " + path(tag + "_ev.csv"));
    if (fs::exists(path(tag + "_out.json"))) t.kp = read_json(tag + "_out.json")["controller"]["Kp"].get<double>();
    return t;
  }
};

TEST_F(TuneRoutesCli, EveryConstraintRouteEndsFeasibleNearTheKnownOptimum) {
  // The premises. (1) rms_att falls as Kp grows through Kp* (a sweep of the base).
  write_scenario(base(), "base.json");
  test::write_text(path("sw.json"), R"({"base": "base.json", "grid": {"controller.Kp": [1000, 1300, 1440, 1600, 2000]}})");
  ASSERT_EQ(test::run_ofc("sweep " + path("sw.json") + " -q --jobs 2 --csv " + path("sw.csv")).status, 0);
  const auto rows = test::read_csv_rows(test::read_text(path("sw.csv")), 1);
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t k = 1; k < rows.size(); ++k) ASSERT_LT(std::stod(rows[k].at("rms_att")), std::stod(rows[k - 1].at("rms_att")));
  // (2) (B13) is the only inequality that binds at 0.8 near Kp*: the closed form, bounds from check.
  ASSERT_NE(test::run_ofc("check " + path("base.json") + " --json " + path("c.json")).status, 2);
  const json b = read_json("c.json")["bounds"];
  for (const double kp : {1300.0, 1439.0}) {
    const auto v = test::by_hand({kp, 35, 2400, 240, 0.01}, b["M_M"], b["C_M"], b["v_dM"]);
    ASSERT_EQ(v.binding, 2) << kp;
    ASSERT_GT(v.rho, 0.8) << kp;
  }

  struct Route {
    const char* tag;
    json extra;
    const char* handling;  // what `tune` prints on its constraints line
    double tolerance;      // relative distance to Kp* allowed by the budget
  };
  // Tolerances: in log-coordinates u = ln(Kp / 400) / ln 8 the optimum is u* = 0.616; a local
  // method converges to NLopt's xtol within 30 evaluations (1 %); DIRECT's trisection reaches
  // cells of 3^-3 = 0.037 in u (a 7.7 % step in Kp) after about 20 of them; ISRES is a stochastic
  // population method, 60 evaluations are three generations: 10 %.
  const std::vector<Route> routes = {
      {"cobyla", {{"algorithm", "LN_COBYLA"}}, "constraints: NLopt inequality constraints: rho_max", 0.01},
      {"isres", {{"algorithm", "GN_ISRES"}, {"max_evals", 60}}, "constraints: NLopt inequality constraints: rho_max", 0.10},
      {"direct", {{"algorithm", "GN_DIRECT_L"}}, "constraints: penalty: rho_max", 0.08},
      {"bobyqa", {{"algorithm", "LN_BOBYQA"}}, "constraints: NLopt inequality constraints via AUGLAG around LN_BOBYQA", 0.01},
      {"override", {{"algorithm", "LN_BOBYQA"}, {"constraint_method", "penalty"}}, "constraints: penalty: rho_max", 0.02},
      {"stability_rho",
       {{"algorithm", "LN_COBYLA"}, {"constraints", {{"stability_rho", 0.8}}}},
       "constraints: NLopt inequality constraints: stability_rho",
       0.01},
      {"polish",
       {{"algorithm", "GN_DIRECT_L"}, {"local_algorithm", "LN_COBYLA"}},
       "constraints: penalty (polish NLopt inequality constraints): rho_max",
       0.01},
  };
  for (const auto& route : routes) {
    SCOPED_TRACE(route.tag);
    const Tuned t = tune(route.extra, route.tag);
    ASSERT_EQ(t.run.status, 0) << t.run.output;
    EXPECT_NE(t.run.output.find(route.handling), std::string::npos) << t.run.output;
    EXPECT_LT(t.kp, kKpStar) << "infeasible answer";
    EXPECT_GT(t.kp, kKpStar * (1 - route.tolerance)) << t.run.output;
  }
  // The polish: the global stage has two thirds of the budget (19 after the start point), the
  // local one the rest, and its stop reason is reported.
  const auto polish = test::read_csv_rows(test::read_text(path("polish_ev.csv")), 1);
  EXPECT_GT(polish.size(), 20u);
  EXPECT_LE(polish.size(), 30u);
}

TEST_F(TuneRoutesCli, NoFeasiblePointIsExitOneAndNoTunedFile) {
  // rho_max >= 0.99 needs k_p / l_p < 0.141, Kp < 338: outside [400, 3200].
  const Tuned t = tune({{"algorithm", "LN_COBYLA"}, {"max_evals", 6}, {"constraints", {{"rho_max", 0.99}}}}, "none");
  EXPECT_EQ(t.run.status, 1) << t.run.output;
  EXPECT_NE(t.run.output.find("no feasible point found"), std::string::npos) << t.run.output;
  EXPECT_FALSE(fs::exists(path("none_out.json")));
  const auto ev = test::read_csv_rows(test::read_text(path("none_ev.csv")), 1);
  ASSERT_FALSE(ev.empty());
  for (const auto& e : ev) EXPECT_EQ(e.at("feasible"), "0");
}

TEST_F(TuneRoutesCli, SpectralRadiusConstraintIsTheHandBuiltSampledMapsRadius) {
  // T in [4, 30] ms, from 25 ms (infeasible); the hand map's radius crosses 0.99 inside (1 at
  // 17.6 ms), and chatter grows with T, so the search crosses from infeasible to feasible. The
  // code's multipliers agree with the hand map's to 1e-5 (tests/stability/linearisation_test.cpp).
  json b = test::spacecraft_scenario();
  b.erase("sensor");
  b["simulation"]["t_final"] = 1.0;
  write_scenario(b, "base.json");
  test::write_text(path("t.json"), R"({"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 12,
    "parameters": {"sampling.period": {"min": 0.004, "max": 0.03, "start": 0.025}},
    "objective": {"weights": {"chatter": 1}}, "seeds": [1], "holdout_seeds": [2],
    "constraints": {"spectral_radius": 0.99}})");
  const auto r =
      test::run_ofc("tune " + path("t.json") + " -q --jobs 1 --out " + path("o.json") + " --evaluations " + path("ev.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto ev = test::read_csv_rows(test::read_text(path("ev.csv")), 1);
  ASSERT_GE(ev.size(), 3u);
  int feasible = 0, infeasible = 0;
  for (const auto& e : ev) {
    const double T = std::stod(e.at("sampling.period"));
    const double radius = test::hand_spectral_radius(1.4, T);
    const double g = std::stod(e.at("g_spectral_radius"));
    EXPECT_NEAR(g, (radius - 0.99) / 0.99, 2e-5) << "T = " << T;
    if (std::abs(radius - 0.99) > 2e-5) {  // braces: gtest's EXPECT is an if-else
      EXPECT_EQ(e.at("feasible"), e.at("failed") == "0" && radius < 0.99 ? "1" : "0") << "T = " << T;
    }
    (e.at("feasible") == "1" ? feasible : infeasible)++;
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
  const double T = read_json("o.json")["sampling"]["period"];
  EXPECT_LT(test::hand_spectral_radius(1.4, T), 0.99 + 2e-5);
}

TEST_F(TuneRoutesCli, MaxSecondsStopsASearchWhoseEvaluationBudgetIsFarAway) {
  const auto start = std::chrono::steady_clock::now();
  // No tolerance may end it first (both 0): only the clock or the budget.
  const Tuned t =
      tune({{"algorithm", "GN_DIRECT_L"}, {"max_evals", 100000}, {"max_seconds", 1.0}, {"xtol_rel", 0}, {"ftol_rel", 0}}, "time");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(t.run.status, 0) << t.run.output;
  EXPECT_NE(t.run.output.find("stopped: max_seconds reached after "), std::string::npos) << t.run.output;
  // 1 s of search plus start-up and the final held-out evaluation (two 1 s runs): well under 20 s
  // even on a loaded machine, against about 100000 x 2 ms = 200 s for the evaluation budget.
  EXPECT_LT(wall, 20.0);
  EXPECT_LT(test::read_csv_rows(test::read_text(path("time_ev.csv")), 1).size(), 100000u);
}

class TuneSeedsCli : public TuneRoutesCli {
 protected:
  /// The paper's noisy sensor: the seeds matter. 0.5 s runs.
  void write_noisy_base() {
    json b = test::spacecraft_scenario();
    b["simulation"]["t_final"] = 0.5;
    write_scenario(b, "noisy.json");
  }
  /// `metric` of the base gains for each sensor seed in [first, last], from `ofc sweep`.
  std::vector<double> metric_by_seed(int first, int last, const std::string& metric = "chatter") {
    json seeds = json::array();
    for (int s = first; s <= last; ++s) seeds.push_back(s);
    test::write_text(path("seeds.json"),
                     json({{"base", "noisy.json"}, {"grid", {{"controller.Kp", {1600}}}}, {"seeds", seeds}}).dump());
    EXPECT_EQ(test::run_ofc("sweep " + path("seeds.json") + " -q --jobs 2 --csv " + path("seeds.csv")).status, 0);
    std::vector<double> out;
    for (const auto& r : test::read_csv_rows(test::read_text(path("seeds.csv")), 1)) out.push_back(std::stod(r.at(metric)));
    return out;
  }
};

TEST_F(TuneSeedsCli, AggregateMaxAndP95AreTheOrderStatisticsOfTheSeedsRuns) {
  write_noisy_base();
  const std::vector<double> c = metric_by_seed(1, 20);
  ASSERT_EQ(c.size(), 20u);
  std::vector<double> sorted = c;
  std::sort(sorted.begin(), sorted.end());
  // p95 of 20 values: the ceil(0.95 x 20) = 19th smallest; max: the 20th.
  for (const auto& [aggregate, want] : {std::pair{"max", sorted[19]}, std::pair{"p95", sorted[18]}}) {
    SCOPED_TRACE(aggregate);
    json seeds = json::array();
    for (int s = 1; s <= 20; ++s) seeds.push_back(s);
    const json t = {{"base", "noisy.json"},
                    {"algorithm", "LN_COBYLA"},
                    {"max_evals", 1},
                    {"parameters", {{"controller.Kp", {{"min", 800}, {"max", 3200}}}}},
                    {"objective", {{"weights", {{"chatter", 1}}}, {"aggregate", aggregate}}},
                    {"seeds", seeds},
                    {"holdout_seeds", {21}}};
    test::write_text(path("agg.json"), t.dump());
    const auto r = test::run_ofc("tune " + path("agg.json") + " -q --jobs 2 --out " + path("agg_out.json") + " --evaluations " +
                                 path("agg.csv"));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto ev = test::read_csv_rows(test::read_text(path("agg.csv")), 1);
    ASSERT_EQ(ev.size(), 1u);  // the start point, the base's Kp = 1600
    EXPECT_EQ(std::stod(ev[0].at("controller.Kp")), 1600.0);
    EXPECT_EQ(std::stod(ev[0].at("J")), want);
    EXPECT_EQ(std::stod(ev[0].at("chatter")), want);
  }
}

TEST_F(TuneSeedsCli, HeldOutSeedsDefaultToTheTwentyAfterTheLargestSearchSeed) {
  write_noisy_base();
  const json t = json::parse(R"({"base": "noisy.json", "algorithm": "LN_COBYLA", "max_evals": 1,
    "parameters": {"controller.Kp": {"min": 800, "max": 3200}},
    "objective": {"weights": {"final_att": 1}}, "seeds": [5, 3]})");
  test::write_text(path("h.json"), t.dump());
  const auto r =
      test::run_ofc("tune " + path("h.json") + " -q --jobs 2 --out " + path("h_out.json") + " --evaluations " + path("h.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 search seeds, 20 held-out seeds"), std::string::npos) << r.output;
  // The base's held-out row: mean final_att over seeds 6..25 (the 20 after the largest, 5),
  // printed to 4 digits. final_att is set by the last samples' noise, so it differs from seed to
  // seed by tens of per cent: seeds 5..24 give a mean that differs beyond the printed digits
  // (asserted, so that the comparison can tell the two apart).
  const std::size_t at = r.output.find("base, 20 held-out");
  ASSERT_NE(at, std::string::npos) << r.output;
  std::istringstream row(r.output.substr(at + std::string("base, 20 held-out").size()));
  double printed = 0;
  row >> printed;  // the first column shown: the objective's metric, final_att
  const std::vector<double> c = metric_by_seed(6, 25, "final_att");
  double mean = 0;
  for (double x : c) mean += x / c.size();
  EXPECT_NEAR(printed, mean, 5e-4 * mean) << r.output;
  const std::vector<double> shifted = metric_by_seed(5, 24, "final_att");
  double other = 0;
  for (double x : shifted) other += x / shifted.size();
  ASSERT_GT(std::abs(other - mean), 2e-3 * mean) << "seeds 5..24 are not told apart from 6..25 at this precision";
}

}  // namespace
}  // namespace ofc::cli
