// The per-run budget (docs/reference/scenario.md `simulation.max_steps`, `max_seconds`): a run
// that would need more integrator steps (or wall time) than allowed ends as a failed run whose
// status names the budget and the time reached, instead of running on. The step budget is a
// count, so its edge is exact: a run given exactly the steps an unbudgeted run takes finishes
// with the same numbers, one step less does not.
#include <gtest/gtest.h>

#include <string>

#include "scenario/assembly.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::simulation {
namespace {

using nlohmann::json;

RunResult run_with(json j) {
  const scenario::Scenario sc = test::scenario_from(j);
  const scenario::Problem p = scenario::build_problem(sc);
  return scenario::run(p, scenario::build_instance(sc, p));
}

json short_run(const char* integrator) {
  json j = test::spacecraft_scenario();
  j["simulation"]["t_final"] = 0.5;  // 100 samples
  j["simulation"]["integrator"] = integrator;
  return j;
}

/// The time in "... at t=X".
double time_in(const std::string& status) { return std::stod(status.substr(status.rfind("at t=") + 5)); }

TEST(RunBudget, ExactlyTheStepsARunTakesSufficeAndOneLessEndsTheRun) {
  for (const char* integrator : {"cvode", "arkode_erk"}) {
    SCOPED_TRACE(integrator);
    const RunResult free = run_with(short_run(integrator));
    ASSERT_TRUE(free.ok()) << free.status;
    const long N = free.stats.steps;
    ASSERT_GT(N, 100);  // at least one step per sample

    json j = short_run(integrator);
    j["simulation"]["max_steps"] = N;
    const RunResult enough = run_with(j);
    ASSERT_TRUE(enough.ok()) << enough.status;
    // The budget only counts: the same steps, so the same numbers to the last bit.
    EXPECT_EQ(enough.stats.steps, N);
    EXPECT_EQ(enough.metrics.rms_att, free.metrics.rms_att);
    EXPECT_EQ(enough.rows, free.rows);

    j["simulation"]["max_steps"] = N - 1;
    const RunResult cut = run_with(j);
    EXPECT_EQ(cut.outcome, Outcome::budget_exceeded);
    EXPECT_TRUE(cut.status.starts_with("budget exceeded (simulation.max_steps " + std::to_string(N - 1) + ")")) << cut.status;
    // It ends in the last sample (the one step missing is that sample's), having taken no more
    // steps than allowed.
    EXPECT_LE(cut.stats.steps, N - 1);
    const double t = time_in(cut.status);
    EXPECT_GT(t, 0.5 - 0.005 - 1e-9);
    EXPECT_LT(t, 0.5);
  }
}

TEST(RunBudget, ASmallStepBudgetEndsTheRunEarlyWithTheTimeReached) {
  json j = short_run("arkode_erk");
  j["simulation"]["max_steps"] = 20;  // ERK takes about one step per 5 ms sample
  const RunResult r = run_with(j);
  EXPECT_EQ(r.outcome, Outcome::budget_exceeded);
  const double t = time_in(r.status);
  // At least one step per sample: 20 steps cannot reach past sample 20 (t = 0.1).
  EXPECT_LE(t, 20 * 0.005 + 1e-12) << r.status;
  EXPECT_GT(t, 0.0) << r.status;
  EXPECT_LE(r.stats.steps, 20);
  EXPECT_LE(r.samples, 21);
}

TEST(RunBudget, AWallTimeBudgetEndsTheRun) {
  json j = short_run("cvode");
  j["simulation"]["t_final"] = 3.0;
  j["simulation"]["max_seconds"] = 1e-7;  // less than any run's first sample costs
  const RunResult r = run_with(j);
  EXPECT_EQ(r.outcome, Outcome::budget_exceeded);
  EXPECT_TRUE(r.status.starts_with("budget exceeded (simulation.max_seconds 1e-07)")) << r.status;
  EXPECT_LT(time_in(r.status), 3.0);
  // A generous budget changes nothing.
  j["simulation"]["max_seconds"] = 1e4;
  EXPECT_TRUE(run_with(j).ok());
}

TEST(RunBudget, ContinuousTimeHonoursTheStepBudget) {
  json j = short_run("cvode");
  j.erase("sampling");
  j.erase("sensor");
  j["simulation"]["max_steps"] = 5;
  const RunResult r = run_with(j);
  EXPECT_EQ(r.outcome, Outcome::budget_exceeded) << r.status;
  EXPECT_LE(r.stats.steps, 5);
}

TEST(RunBudget, ABadBudgetIsAnInputErrorNamingTheKey) {
  for (const json& bad : {json(0), json(-3), json(2.5), json("many")}) {
    json j = short_run("cvode");
    j["simulation"]["max_steps"] = bad;
    try {
      test::scenario_from(j);
      ADD_FAILURE() << "accepted max_steps " << bad.dump();
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("simulation.max_steps"), std::string::npos) << e.what();
    }
  }
  json j = short_run("cvode");
  j["simulation"]["max_seconds"] = 0;
  EXPECT_THROW(test::scenario_from(j), std::exception);
}

class RunBudgetSweep : public test::CliTest {};

TEST_F(RunBudgetSweep, ARunOverItsBudgetIsAFailedRowWithItsReasonAndTheOthersRun) {
  json base = short_run("cvode");
  write_scenario(base, "base.json");
  // CVODE takes about 6 steps per 5 ms sample: 50 steps end the 0.5 s run early, 100 000 do not.
  const json sweep = {{"base", "base.json"}, {"grid", {{"simulation.max_steps", {50, 100000}}}}};
  test::write_text(path("sweep.json"), sweep.dump());
  const auto r = test::run_ofc("sweep " + path("sweep.json") + " --csv " + path("out.csv") + " -j 1 -q");
  ASSERT_EQ(r.status, 0) << r.output;  // failed rows are rows, not an error
  const std::string csv = test::read_text(path("out.csv"));
  EXPECT_NE(csv.find("\n0,50,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",budget exceeded (simulation.max_steps 50) at t="), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,100000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ok,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace ofc::simulation
