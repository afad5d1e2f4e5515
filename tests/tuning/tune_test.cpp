// The tuning layer in-process: J(p) against `simulate` of the same gains (bit-equal metrics), a
// one-parameter problem whose interior minimum a fine grid of J locates and the tuner finds
// within the grid's resolution, a constraint that excludes the unconstrained optimum, bounds,
// determinism, and the tune file's contract (errors naming the key).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/tune_file.hpp"
#include "io/tune_results.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "tuning/objective.hpp"
#include "tuning/pareto.hpp"
#include "tuning/tuner.hpp"

namespace ofc::tuning {
namespace {

using nlohmann::json;

/// rms_att + w chatter over Kv in [kv_lo, kv_hi] (log), on 0.8 s runs of the paper's spacecraft.
/// Small Kv: poorly damped tracking (rms_att grows); large Kv: the quantised, noisy velocity
/// estimate passes into u (chatter grows), so the sum has an interior minimum.
constexpr double kWeight = 4e-4;
constexpr double kKvLo = 5.0, kKvHi = 160.0;

class TuneTest : public test::CliTest {
 protected:
  json base() const {
    json b = test::spacecraft_scenario();
    b["simulation"]["t_final"] = 0.8;
    return b;
  }
  json tune_doc() const {
    return json::parse(R"({"base": "base.json", "algorithm": "LN_BOBYQA", "max_evals": 40, "xtol_rel": 1e-3, "ftol_rel": 1e-7,
      "parameters": {"controller.Kv": {"min": 5, "max": 160, "log": true, "start": 20}},
      "objective": {"weights": {"rms_att": 1, "chatter": 0.0004}}, "seeds": [1, 2]})");
  }
  TuneSpec spec(const json& t) {
    write_scenario(base(), "base.json");
    test::write_text(path("tune.json"), t.dump(2));
    return io::load_tune(path("tune.json")).spec;
  }
  /// The grid minimiser of J over Kv (log grid of `n` points) and the grid's ratio.
  std::pair<double, double> grid_minimum(const Objective& J, int n) {
    double best_kv = 0, best = HUGE_VAL;
    const double ratio = std::pow(kKvHi / kKvLo, 1.0 / (n - 1));
    for (int i = 0; i < n; ++i) {
      const double kv = kKvLo * std::pow(ratio, i);
      const double v = J({kv}).J;
      if (v < best) best = v, best_kv = kv;
    }
    return {best_kv, ratio};
  }
};

TEST_F(TuneTest, JOfPEqualsSimulateOfTheSameGainsBitForBit) {
  json t = tune_doc();
  t["seeds"] = {3, 7};
  t["parameters"]["controller.Lv"] = {{"min", 30}, {"max", 480}, {"log", true}, {"tie", {"controller.Lp"}}};
  const TuneSpec s = spec(t);
  const Objective J(s, 2);
  const Evaluation e = J({27.5, 150.0});
  ASSERT_EQ(e.runs.size(), 2u);
  double sum_att = 0, sum_ch = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    json doc = base();
    doc["controller"]["Kv"] = 27.5;
    doc["controller"]["Lv"] = 150.0;
    doc["controller"]["Lp"] = 150.0;  // tied
    doc["sensor"]["seed"] = t["seeds"][k];
    const simulation::RunResult r = scenario::simulate(io::parse_scenario(doc, path("base.json")));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(e.runs[k].metrics.rms_att, r.metrics.rms_att);  // bit-equal: the same run
    EXPECT_EQ(e.runs[k].metrics.max_att, r.metrics.max_att);
    EXPECT_EQ(e.runs[k].metrics.chatter, r.metrics.chatter);
    EXPECT_EQ(e.runs[k].metrics.final_att, r.metrics.final_att);
    EXPECT_EQ(e.runs[k].metrics.max_command, r.metrics.max_command);
    sum_att += r.metrics.rms_att;
    sum_ch += r.metrics.chatter;
  }
  EXPECT_EQ(e.failed, 0);
  EXPECT_TRUE(e.feasible);
  // J = mean rms_att + 4e-4 mean chatter, to rounding of the sums' order.
  EXPECT_NEAR(e.J, sum_att / 2 + kWeight * sum_ch / 2, 1e-15);
  EXPECT_GT(e.runs[0].metrics.chatter, 0.0);
  EXPECT_NE(e.runs[0].metrics.chatter, e.runs[1].metrics.chatter);  // the seeds differ
}

TEST_F(TuneTest, WithAnActuatorJWeighsChatterAppliedAndSaturatedIsAConstraint) {
  // The base with a torque limit below the paper gains' 7 N m peak and a 2 ms delay: J is the
  // mean rms_att + w mean chatter_applied of separate simulations, g_saturated their largest
  // `saturated` minus the bound, and the evaluation CSV has a column for every field.
  json b = base();
  b["actuator"] = {{"limit", 2.0}, {"delay", 0.002}};
  write_scenario(b, "actuated.json");
  json t = tune_doc();
  t["base"] = "actuated.json";
  t["objective"]["weights"] = {{"rms_att", 1}, {"chatter_applied", kWeight}};
  t["constraints"] = {{"saturated", 0.05}};
  test::write_text(path("tune_a.json"), t.dump(2));
  const TuneSpec s = io::load_tune(path("tune_a.json")).spec;
  const Objective J(s, 2);
  ASSERT_TRUE(J.has_actuator());
  const Evaluation e = J({30.0});
  double sum_att = 0, sum_ch = 0, max_sat = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    json doc = b;
    doc["controller"]["Kv"] = 30.0;
    doc["sensor"]["seed"] = t["seeds"][k];
    const simulation::RunResult r = scenario::simulate(io::parse_scenario(doc, path("actuated.json")));
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(r.metrics.has_actuator);
    sum_att += r.metrics.rms_att;
    sum_ch += r.metrics.chatter_applied;
    max_sat = std::max(max_sat, r.metrics.saturated);
  }
  EXPECT_GT(max_sat, 0.0);                                                   // the 2 N m limit clamps the initial transient
  EXPECT_NE(sum_ch, e.runs[0].metrics.chatter + e.runs[1].metrics.chatter);  // applied, not commanded
  EXPECT_NEAR(e.J, sum_att / 2 + kWeight * sum_ch / 2, 1e-15);
  ASSERT_EQ(J.constraint_names(), std::vector<std::string>{"saturated"});
  EXPECT_EQ(e.constraints[0], max_sat - 0.05);
  EXPECT_EQ(io::evaluation_columns(J).size(), io::evaluation_fields(0, e).size());
  // Without the block the actuator's metrics are refused, naming the key.
  t["base"] = "base.json";
  t.erase("constraints");
  write_scenario(base(), "base.json");
  test::write_text(path("tune_b.json"), t.dump(2));
  try {
    const Objective bad(io::load_tune(path("tune_b.json")).spec);
    ADD_FAILURE() << "accepted chatter_applied without an actuator";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("objective.weights.chatter_applied"), std::string::npos) << err.what();
  }
}

TEST_F(TuneTest, PredictedFidelityIsTheSensorFreeRunPlusChecksNoisePrediction) {
  // J(p) under "fidelity": "predicted" from its parts, each computed here by another route: the
  // scenario file without its sensor through `simulate`, and check's predicted.end of the file
  // with it, combined as sqrt(nominal^2 + predicted^2).
  json t = tune_doc();
  t["fidelity"] = "predicted";
  const TuneSpec s = spec(t);
  EXPECT_EQ(s.fidelity, Fidelity::predicted);
  const Objective J(s, 1, true);
  const Evaluation e = J({30.0});
  ASSERT_TRUE(e.predicted);
  ASSERT_EQ(e.runs.size(), 1u);
  json doc = base();
  doc["controller"]["Kv"] = 30.0;
  const std::string with = write_scenario(doc, "kv30.json");
  json quiet = doc;
  quiet.erase("sensor");
  const simulation::RunResult r = scenario::simulate(io::parse_scenario(quiet, path("quiet.json")));
  ASSERT_TRUE(r.ok());
  const auto chk = test::run_ofc("check " + with + " --json " + path("kv30.check.json"));
  ASSERT_NE(chk.status, 2) << chk.output;
  const json end = read_json("kv30.check.json")["predicted"]["end"];
  const double rms_att = std::hypot(r.metrics.rms_att, end["rms_att"].get<double>());
  const double chatter = std::hypot(r.metrics.chatter, end["chatter"].get<double>());
  EXPECT_NEAR(e.runs[0].metrics.rms_att, rms_att, 1e-15 + 1e-12 * rms_att);
  EXPECT_NEAR(e.runs[0].metrics.chatter, chatter, 1e-12 * chatter);
  EXPECT_NEAR(e.J, rms_att + kWeight * chatter, 1e-12 * e.J);
  // Held-out evaluations stay simulated.
  EXPECT_FALSE(J.evaluate({30.0}, {11, 12}).predicted);
}

TEST_F(TuneTest, PredictedChatterRanksGainsAsTheSimulationDoes) {
  // The surrogate is for searching: over Kv = 10, 35, 120 the predicted chatter must rise as the
  // simulated mean chatter over 4 seeds does (the velocity estimate's noise passes into u through
  // Kv), and stay within 30% of it (docs/studies/prediction.md: -4% to +19% on this loop).
  json t = tune_doc();
  t["seeds"] = {1, 2, 3, 4};
  const TuneSpec s = spec(t);
  const Objective J(s, 2, true);
  double prev_pred = 0, prev_sim = 0;
  for (const double kv : {10.0, 35.0, 120.0}) {
    const double pred = J({kv}).runs[0].metrics.chatter;
    const Evaluation sim = J.evaluate({kv}, s.seeds);
    const double simulated = *sim.metrics[*simulation::metric_index("chatter")];
    EXPECT_GT(pred, prev_pred) << "Kv " << kv;
    EXPECT_GT(simulated, prev_sim) << "Kv " << kv;
    EXPECT_NEAR(pred / simulated, 1.0, 0.3) << "Kv " << kv << ": predicted " << pred << ", simulated " << simulated;
    prev_pred = pred;
    prev_sim = simulated;
  }
}

TEST_F(TuneTest, FidelityNeedsASampledSensorAndIsNamedWhenWrong) {
  json t = tune_doc();
  t["fidelity"] = "fast";
  write_scenario(base(), "base.json");
  test::write_text(path("t1.json"), t.dump(2));
  try {
    io::load_tune(path("t1.json"));
    ADD_FAILURE() << "accepted fidelity \"fast\"";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("fidelity"), std::string::npos) << err.what();
  }
  json b = base();
  b.erase("sensor");
  write_scenario(b, "nosensor.json");
  t["fidelity"] = "two_stage";
  t["base"] = "nosensor.json";
  test::write_text(path("t2.json"), t.dump(2));
  const TuneSpec s = io::load_tune(path("t2.json")).spec;
  try {
    const Objective J(s, 1, true);
    ADD_FAILURE() << "predicted without a sensor";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("fidelity"), std::string::npos) << err.what();
  }
}

TEST_F(TuneTest, FindsTheInteriorMinimumWithinTheGridResolution) {
  const TuneSpec s = spec(tune_doc());
  const Objective J(s, 2);
  const auto [kv_grid, ratio] = grid_minimum(J, 41);
  ASSERT_GT(kv_grid, kKvLo * ratio) << "the minimum must be interior";
  ASSERT_LT(kv_grid, kKvHi / ratio) << "the minimum must be interior";
  const TuneResult r = tune(J);
  ASSERT_TRUE(r.best);
  const double kv = r.evaluations[*r.best].p[0];
  // Within one grid step of the grid's minimiser (a factor `ratio` = 1.09 in Kv).
  EXPECT_LT(std::abs(std::log(kv / kv_grid)), std::log(ratio) * 1.0001) << "tuned Kv " << kv << ", grid " << kv_grid;
  EXPECT_LE(r.evaluations[*r.best].J, J({kv_grid}).J * (1 + 1e-3));
  EXPECT_LE(static_cast<long>(r.evaluations.size()), s.max_evals);
}

double max_command(const Evaluation& e) {
  double c = 0;
  for (const auto& run : e.runs) c = std::max(c, run.metrics.max_command);
  return c;
}

/// The unconstrained optimum of tune_doc() and a max |u| bound halfway between its max |u| and the
/// least max |u| on a grid over Kv: feasible points exist, the optimum is not one.
struct ExcludedOptimum {
  Evaluation opt;
  double bound = 0.0;
};

ExcludedOptimum excluded_optimum(const Objective& J_free) {
  const TuneResult free_r = tune(J_free);
  if (!free_r.best) {
    ADD_FAILURE() << "the unconstrained tuning found no feasible point";
    return {};
  }
  ExcludedOptimum x{free_r.evaluations[*free_r.best]};
  double least = HUGE_VAL;
  for (int i = 0; i < 11; ++i) least = std::min(least, max_command(J_free({kKvLo * std::pow(kKvHi / kKvLo, i / 10.0)})));
  EXPECT_LT(least, max_command(x.opt)) << "max |u| must depend on Kv for this test";
  x.bound = 0.5 * (least + max_command(x.opt));
  return x;
}

TEST_F(TuneTest, AConstraintThatExcludesTheUnconstrainedOptimumIsRespected) {
  const TuneSpec free_spec = spec(tune_doc());
  const auto [opt, bound] = excluded_optimum(Objective(free_spec, 2));

  json t = tune_doc();
  t["algorithm"] = "LN_COBYLA";
  t["constraints"] = {{"max_command", bound}};
  const TuneSpec s = spec(t);
  const Objective J(s, 2);
  EXPECT_FALSE(J(opt.p).feasible) << "the unconstrained optimum must be excluded";
  const TuneResult r = tune(J);
  ASSERT_TRUE(r.best) << "bound " << bound << ", optimum's " << max_command(opt) << " at Kv " << opt.p[0];
  const Evaluation& e = r.evaluations[*r.best];
  EXPECT_LE(max_command(e), bound);
  EXPECT_LE(e.constraints[0], 0.0);
  EXPECT_GE(e.J, opt.J);  // a constrained minimum is no better than the free one
  EXPECT_EQ(r.constraint_handling, "LN_COBYLA: NLopt inequality constraints");
}

TEST_F(TuneTest, AuglagAroundBobyqaRespectsAConstraintThatExcludesTheUnconstrainedOptimum) {
  // The same construction as above, with a local algorithm that takes no constraints itself.
  const TuneSpec free_spec = spec(tune_doc());
  const auto [opt, bound] = excluded_optimum(Objective(free_spec, 2));
  json t = tune_doc();
  t["constraints"] = {{"max_command", bound}};
  t["max_evals"] = 60;
  const TuneSpec s = spec(t);
  const Objective J(s, 2);
  const TuneResult r = tune(J);
  EXPECT_EQ(r.constraint_handling, "LN_BOBYQA: NLopt inequality constraints via AUGLAG around LN_BOBYQA");
  ASSERT_TRUE(r.best);
  const Evaluation& e = r.evaluations[*r.best];
  EXPECT_LE(max_command(e), bound);
  EXPECT_GE(e.J, opt.J);
  // Not just feasible: at the constrained optimum within the resolution of a 41-point log grid
  // (a factor 1.09 in Kv), i.e. within one step of the feasible grid point of least J.
  double grid_best = HUGE_VAL, kv_grid = 0.0;
  const double ratio = std::pow(kKvHi / kKvLo, 1.0 / 40);
  for (int i = 0; i <= 40; ++i) {
    const double kv = kKvLo * std::pow(ratio, i);
    const Evaluation g = J({kv});
    if (g.feasible && g.J < grid_best) grid_best = g.J, kv_grid = kv;
  }
  EXPECT_LT(std::abs(std::log(e.p[0] / kv_grid)), std::log(ratio) * 1.0001)
      << "AUGLAG's Kv " << e.p[0] << " (J " << e.J << "), best feasible grid Kv " << kv_grid << " (J " << grid_best << ")";
}

TEST(TuneFront, WeightsAreLogSpacedAndDominanceIsPareto) {
  const std::vector<double> w = front_weights(1e-4, 1e-2, 3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[0], 1e-4);
  EXPECT_NEAR(w[1], 1e-3, 1e-15);
  EXPECT_NEAR(w[2], 1e-2, 1e-15);
  EXPECT_EQ(front_weights(2.0, 5.0, 1), std::vector<double>{2.0});
  // (1,3) (2,2) (3,1) are mutually non-dominated; (3,3) is dominated by (2,2); (2,2) twice: each
  // equal point dominates neither.
  const std::vector<bool> on = non_dominated({{1, 3}, {2, 2}, {3, 1}, {3, 3}, {2, 2}});
  EXPECT_EQ(on, (std::vector<bool>{true, true, true, false, true}));
}

TEST_F(TuneTest, AFrontTradesErrorForChatterAsTheChatterWeightGrows) {
  // Weighted-sum scalarisation: if x_a minimises E + w_a c and x_b minimises E + w_b c with
  // w_a < w_b, adding the two optimality inequalities gives (w_b - w_a)(c(x_b) - c(x_a)) <= 0 and
  // then E(x_b) >= E(x_a). With weights a decade apart the steps are far larger than the
  // optimiser's tolerance, so the search-seed metrics must be ordered that way.
  json t = tune_doc();
  const TuneSpec s = spec(t);
  const std::deque<FrontPoint> front = tune_front(s, {4e-5, 4e-4, 4e-3});
  ASSERT_EQ(front.size(), 3u);
  std::vector<double> E, c;
  for (const auto& pt : front) {
    ASSERT_TRUE(pt.result.best);
    ASSERT_TRUE(pt.holdout);
    const Evaluation& b = pt.result.evaluations[*pt.result.best];
    EXPECT_EQ(b.runs.size(), s.seeds.size());
    EXPECT_EQ(pt.holdout->runs.size(), s.holdout_seeds.size());
    E.push_back(*error_part(pt.spec, b));
    c.push_back(*chatter_of(b));
    EXPECT_EQ(*error_part(pt.spec, b), *b.metrics[2]);  // E = rms_att (weight 1) here
    EXPECT_NEAR(b.J, E.back() + pt.chatter_weight * c.back(), 1e-12 * b.J);
  }
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_LT(c[k], c[k - 1]) << "chatter must fall as its weight grows";
    EXPECT_GT(E[k], E[k - 1]) << "and the error rise";
  }
  json no_chatter = tune_doc();
  no_chatter["objective"]["weights"].erase("chatter");
  try {
    tune_front(spec(no_chatter), {1e-4});
    ADD_FAILURE() << "a front needs a chatter weight";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.key_path(), "objective.weights.chatter");
  }
}

TEST_F(TuneTest, EveryEvaluationIsWithinTheBounds) {
  json t = tune_doc();
  t["algorithm"] = "GN_CRS2_LM";
  t["max_evals"] = 25;
  t["parameters"]["controller.Lambda_d"] = {{"min", 0.004}, {"max", 0.02}};  // linear scale, start = the base's 0.01
  const TuneSpec s = spec(t);
  const Objective J(s, 2);
  const TuneResult r = tune(J);
  ASSERT_EQ(r.evaluations.size(), 25u);
  for (const auto& e : r.evaluations) {
    EXPECT_GE(e.p[0], kKvLo);
    EXPECT_LE(e.p[0], kKvHi);
    EXPECT_GE(e.p[1], 0.004);
    EXPECT_LE(e.p[1], 0.02);
  }
  EXPECT_EQ(r.evaluations[0].p, (std::vector<double>{20.0, 0.01}));  // the start first
}

TEST_F(TuneTest, SameSeedAndSettingsGiveTheSameResult) {
  json t = tune_doc();
  t["algorithm"] = "GN_ISRES";
  t["max_evals"] = 15;
  t["seed"] = 11;
  const TuneSpec s = spec(t);
  const TuneResult a = tune(Objective(s, 2));
  const TuneResult b = tune(Objective(s, 1));
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t k = 0; k < a.evaluations.size(); ++k) {
    EXPECT_EQ(a.evaluations[k].p, b.evaluations[k].p);
    EXPECT_EQ(a.evaluations[k].J, b.evaluations[k].J);
  }
}

TEST_F(TuneTest, BadFilesAreErrorsNamingTheKey) {
  auto key_of = [&](const json& t) -> std::string {
    try {
      const TuneSpec s = spec(t);
      check_algorithms(s);
      Objective J(s);
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), path("tune.json"));
      return e.key_path();
    }
    return "(accepted)";
  };
  json t = tune_doc();
  t["algorithm"] = "LN_BOBYQUA";
  EXPECT_EQ(key_of(t), "algorithm");
  t = tune_doc();
  t["algorithm"] = "LD_MMA";
  EXPECT_EQ(key_of(t), "algorithm");  // needs gradients
  t = tune_doc();
  t["parameters"]["controller.Kv"]["min"] = 200;
  EXPECT_EQ(key_of(t), "parameters.controller.Kv.max");
  t = tune_doc();
  t["objective"]["weights"]["rms_attitude"] = 1;
  EXPECT_EQ(key_of(t), "objective.weights.rms_attitude");
  t = tune_doc();
  t["objectives"] = t["objective"];
  EXPECT_EQ(key_of(t), "objectives");
  t = tune_doc();
  t["parameters"]["controller.Kv"]["min"] = -5;  // a negative damping gain: an invalid scenario
  t["parameters"]["controller.Kv"].erase("log");
  EXPECT_EQ(key_of(t), "parameters.controller.Kv");
  t = tune_doc();
  t["parameters"]["controller.Kpp"] = {{"min", 1}, {"max", 2}};  // no start, no base value
  EXPECT_EQ(key_of(t), "parameters.controller.Kpp");
  t = tune_doc();
  t["constraints"] = {{"max_command", 10}};
  t["constraint_method"] = "native";  // BOBYQA takes no constraints
  EXPECT_EQ(key_of(t), "constraint_method");
  t["constraint_method"] = "lagrange";
  EXPECT_EQ(key_of(t), "constraint_method");
}

TEST(TuneFile, NumberAtPathReadsAGainWrittenAsOneNumberForItsBlocks) {
  const json d = test::spacecraft_scenario();
  EXPECT_EQ(io::number_at_path(d, "controller.Kp"), 1600.0);
  EXPECT_EQ(io::number_at_path(d, "controller.Kp.attitude"), 1600.0);
  EXPECT_EQ(io::number_at_path(d, "system.inertia[1]"), 0.63);
  EXPECT_FALSE(io::number_at_path(d, "system.inertia"));
  EXPECT_FALSE(io::number_at_path(d, "controller.Kq"));
}

}  // namespace
}  // namespace ofc::tuning
