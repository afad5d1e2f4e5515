// `ofc tune` as a user runs it: the tuned scenario is valid input to `simulate` and `check` and
// reproduces the reported search metrics, the evaluations CSV has one row per evaluation, and bad
// tune files exit 2 naming the file and the key.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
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
  const auto r =
      test::run_ofc("tune " + tune + " --out " + path("out/tuned.json") + " --evaluations " + path("ev.csv") + " --jobs 2");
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

TEST_F(TuneCli, ParetoWritesTheFrontWithTheBaseGainsAndOneScenarioPerPoint) {
  const std::string tune = write_tune({{"max_evals", 6}});
  const auto r = test::run_ofc("tune " + tune + " -q --pareto 2 --pareto-weights 1e-4,1e-2 --jobs 2 --out " + path("out/t.json") +
                               " --evaluations " + path("ev.csv") + " --front " + path("front.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("base gains:"), std::string::npos) << r.output;
  const std::string front = test::read_text(path("front.csv"));
  EXPECT_EQ(front.rfind("# ofc " OFC_VERSION, 0), 0u) << front;  // provenance, then the header row
  EXPECT_EQ(front.find("\npoint,chatter_weight,controller.Kv,controller.Lv,evaluations,"), front.find('\n')) << front;
  EXPECT_EQ(std::count(front.begin(), front.end(), '\n'), 2 + 3);  // comment, header, base, two points
  EXPECT_NE(front.find("\nbase,,"), std::string::npos);
  for (const auto& [point, weight] : {std::pair{"0", 1e-4}, std::pair{"1", 1e-2}}) {  // the two ends of --pareto-weights
    const std::size_t at = front.find(std::string("\n") + point + ",");
    ASSERT_NE(at, std::string::npos) << front;
    EXPECT_DOUBLE_EQ(std::stod(front.substr(at + 3)), weight) << front;
  }
  const std::string ev = test::read_text(path("ev.csv"));
  EXPECT_EQ(ev.find("\npoint,eval,controller.Kv,"), ev.find('\n')) << ev;
  EXPECT_EQ(std::count(ev.begin(), ev.end(), '\n'), 2 + 2 * 6);  // comment, header, every evaluation of both tunings
  for (const char* f : {"out/t_0.json", "out/t_1.json"}) {
    const auto sim = test::run_ofc("simulate " + path(f) + " --csv " + path("s.csv") + " -q");
    EXPECT_EQ(sim.status, 0) << f << ": " << sim.output;
  }
  // Without --pareto-weights the front spans the file's chatter weight (4e-4 here) /8 .. x8.
  const auto dflt = test::run_ofc("tune " + tune + " -q --pareto 3 --jobs 2 --out " + path("d/t.json") + " --evaluations " +
                                  path("d/ev.csv") + " --front " + path("d/front.csv"));
  ASSERT_EQ(dflt.status, 0) << dflt.output;
  const std::string df = test::read_text(path("d/front.csv"));
  for (const auto& [point, weight] : {std::pair{"0", 4e-4 / 8}, std::pair{"1", 4e-4}, std::pair{"2", 4e-4 * 8}}) {
    const std::size_t at = df.find(std::string("\n") + point + ",");
    ASSERT_NE(at, std::string::npos) << df;
    EXPECT_NEAR(std::stod(df.substr(at + 3)), weight, 1e-15) << df;
  }
  const auto bad = test::run_ofc("tune " + tune + " -q --pareto 2 --pareto-weights 1e-2,1e-4 --front " + path("f2.csv"));
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--pareto-weights"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(path("f2.csv")));
}

/// SIGINT and SIGTERM stop a tuning after the evaluation under way: 128 + the signal, the
/// best feasible point so far written and valid, the evaluations CSV complete for what was run.
class TuneSignal : public TuneCli, public ::testing::WithParamInterface<int> {};

TEST_P(TuneSignal, EndsCleanlyWithTheBestPointSoFar) {
  const int sig = GetParam();
  const std::string tune = write_tune({{"max_evals", 400}, {"xtol_rel", 0}, {"ftol_rel", 0}});
  const std::string out = path("t.json"), ev = path("ev.csv"), log = path("log.txt");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen(log.c_str(), "w", stdout);
    execl(OFC_BINARY, OFC_BINARY, "tune", tune.c_str(), "-q", "--jobs", "1", "--out", out.c_str(), "--evaluations", ev.c_str(),
          (char*)nullptr);
    _exit(127);
  }
  // Wait for a few evaluations in the CSV's temporary file (streamed line by line).
  const std::string tmp = ev + ".tmp." + std::to_string(pid);
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    if (fs::exists(tmp)) {
      const std::string t = test::read_text(tmp);
      if (std::count(t.begin(), t.end(), '\n') >= 4) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
  const std::string printed = test::read_text(log);
  EXPECT_NE(printed.find("interrupted"), std::string::npos) << printed;
  const std::string csv = test::read_text(ev);
  const long lines = std::count(csv.begin(), csv.end(), '\n');
  EXPECT_GE(lines, 2 + 3);  // comment, header, at least three evaluations
  EXPECT_LT(lines, 1 + 400) << "the tuning must stop early";
  EXPECT_FALSE(fs::exists(tmp));
  const auto sim = test::run_ofc("simulate " + out + " -q --csv " + path("s.csv"));
  EXPECT_EQ(sim.status, 0) << sim.output;
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, TuneSignal, ::testing::Values(SIGINT, SIGTERM));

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
