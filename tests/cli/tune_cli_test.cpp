// `ofc tune` as a user runs it: the tuned scenario is valid input to `simulate` and `check` and
// reproduces the reported search metrics, the evaluations CSV has one row per evaluation, and bad
// tune files exit 2 naming the file and the key.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

class TuneCli : public test::CliTest {
 protected:
  std::string write_tune(const json& extra = json::object()) {
    json base = test::spacecraft_scenario();
    base["simulation"]["t_final"] = 0.8;
    write_scenario(base, "base.json");
    json t = json::parse(R"({"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 12,
      "parameters": {"controller.Kv": {"min": 10, "max": 80, "log": true},
                     "controller.Lv": {"min": 60, "max": 240, "log": true}},
      "objective": {"weights": {"rms_att": 1, "chatter": 0.0004}}, "seeds": [1, 2], "holdout_seeds": [5],
      "constraints": {"rho_max": 0.01}})");
    t.update(extra);
    test::write_text(path("tune.json"), t.dump(2));
    return path("tune.json");
  }
};

TEST_F(TuneCli, TunedScenarioRunsAndEveryEvaluationIsARow) {
  const std::string tune = write_tune();
  const auto r = test::run_ofc("tune " + tune + " --out " + path("out/tuned.json") + " --evaluations " + path("ev.csv") + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("constraints: NLopt inequality constraints"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("held-out"), std::string::npos);
  EXPECT_NE(r.output.find("rho_max"), std::string::npos);
  const json tuned = json::parse(test::read_text(path("out/tuned.json")));
  EXPECT_EQ(tuned["name"], "test_spacecraft_tuned");
  const double kv = tuned["controller"]["Kv"].get<double>();
  EXPECT_GE(kv, 10.0);
  EXPECT_LE(kv, 80.0);
  const std::string csv = test::read_text(path("ev.csv"));
  EXPECT_EQ(csv.rfind("# ofc " OFC_VERSION, 0), 0u) << csv;  // provenance comment line, then the header row
  EXPECT_EQ(csv.find("\neval,controller.Kv,controller.Lv,rms_pos,max_pos,rms_att,"), csv.find('\n')) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 12);  // comment + header + max_evals
  const auto sim = test::run_ofc("simulate " + path("out/tuned.json") + " --csv " + path("t.csv") + " -q");
  EXPECT_EQ(sim.status, 0) << sim.output;
  const auto chk = test::run_ofc("check " + path("out/tuned.json"));
  EXPECT_EQ(chk.status, 0) << chk.output;  // rho_max >= 0.01 was a constraint
}

TEST_F(TuneCli, BadTuneFilesExitTwoNamingTheFileAndKey) {
  struct Case {
    json extra;
    std::string key;
  };
  const std::vector<Case> cases{
      {{{"algorithm", "LN_NOSUCH"}}, "algorithm"},
      {{{"local_algorithm", "LN_BOBYQA"}}, "local_algorithm"},  // a polish after a local algorithm
      {{{"parameters", {{"controller.Kv", {{"min", 80}, {"max", 10}}}}}}, "parameters.controller.Kv.max"},
      {{{"objective", {{"weights", {{"rms", 1}}}}}}, "objective.weights.rms"},
      {{{"objective", {{"weights", {{"rms_att", 1}}}, {"aggregate", "median"}}}}, "objective.aggregate"},
      {{{"constraints", {{"rho", 0.1}}}}, "constraints"},
      {{{"max_evals", 0}}, "max_evals"},
  };
  for (const auto& c : cases) {
    const std::string tune = write_tune(c.extra);
    const auto r = test::run_ofc("tune " + tune + " -q --out " + path("x.json") + " --evaluations " + path("x.csv"));
    EXPECT_EQ(r.status, 2) << c.key << ": " << r.output;
    EXPECT_NE(r.output.find(tune + ": " + c.key), std::string::npos) << c.key << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(path("x.csv")));
  }
}

}  // namespace
}  // namespace ofc::cli
