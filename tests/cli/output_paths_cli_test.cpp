// Where ofc writes and what it prints, as a user runs it from a working folder: every command's
// default output paths (results/<name>...), exactly those files and no others; the stale
// NAME.tmp.PID files of killed processes removed when NAME is next written (those of live
// processes kept); what -q suppresses (simulate, sweep, region; tune's -q drops only a progress
// line drawn on a terminal, which a test through a pipe cannot see); `simulate --stats`;
// `sweep --summary`, `merge --summary`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class OutputPathsCli : public test::CliTest {
 protected:
  /// `ofc ARGS` run with the test folder as the working folder (stdout and stderr together).
  test::Process run_here(const std::string& args) { return test::run_ofc_in(dir_.string(), args); }
  /// Files under the test folder (relative paths), the inputs the test wrote excluded.
  std::set<std::string> written() const {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.is_regular_file() && e.path().parent_path() != dir_) out.insert(fs::relative(e.path(), dir_).string());
    return out;
  }
  void clear_results() { fs::remove_all(dir_ / "results"); }
  json short_spacecraft(double t_final = 0.5) {
    json j = test::spacecraft_scenario();
    j["simulation"]["t_final"] = t_final;
    return j;
  }
};

TEST_F(OutputPathsCli, EveryCommandWritesItsDocumentedDefaultPathsAndNothingElse) {
  write_scenario(short_spacecraft(), "s.json");  // name "test_spacecraft"
  ASSERT_EQ(run_here("simulate s.json -q").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/test_spacecraft.csv"}));
  clear_results();

  ASSERT_NE(run_here("check s.json --synthesize --rho 0.5").status, 2);
  EXPECT_EQ(written(), (std::set<std::string>{"results/test_spacecraft_synthesized.json"}));
  clear_results();

  // A sweep without "name" is named after its file's stem.
  test::write_text(path("grid.json"), R"({"base": "s.json", "grid": {"controller.Kp": [800, 1600]}})");
  ASSERT_EQ(run_here("sweep grid.json -q --jobs 1").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/grid.csv", "results/grid.summary.csv"}));
  clear_results();
  ASSERT_EQ(run_here("sweep grid.json -q --jobs 1 --shard 1/2").status, 0);
  ASSERT_EQ(run_here("sweep grid.json -q --jobs 1 --shard 2/2").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/grid.shard1of2.csv", "results/grid.shard2of2.csv"}));
  ASSERT_EQ(run_here("merge results/grid.shard1of2.csv results/grid.shard2of2.csv --csv m.csv").status, 0);
  EXPECT_TRUE(fs::exists(path("m.summary.csv")));  // <csv stem>.summary.csv
  clear_results();

  test::write_text(path("t.json"), R"({"name": "tn", "base": "s.json", "algorithm": "LN_COBYLA", "max_evals": 2,
    "parameters": {"controller.Kv": {"min": 20, "max": 50}}, "objective": {"weights": {"rms_att": 1, "chatter": 1e-4}},
    "seeds": [1], "holdout_seeds": [2]})");
  ASSERT_EQ(run_here("tune t.json -q --jobs 1").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/tn_tuned.json", "results/tn.evaluations.csv"}));
  clear_results();
  ASSERT_EQ(run_here("tune t.json -q --jobs 1 --pareto 2").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/tn_tuned_0.json", "results/tn_tuned_1.json", "results/tn.evaluations.csv",
                                              "results/tn.front.csv"}));
  clear_results();

  ASSERT_EQ(run_here("region s.json -q --directions 1 --slice-directions 2 --resolution 0.5 --jobs 1").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/test_spacecraft_region.csv", "results/test_spacecraft_region.json",
                                              "results/test_spacecraft_region_slice.csv"}));
  clear_results();

  ASSERT_EQ(run_here("margins s.json --seeds 1 --resolution 0.5 --max-factor 2 --jobs 1").status, 0);
  EXPECT_EQ(written(), (std::set<std::string>{"results/test_spacecraft_margins.csv", "results/test_spacecraft_margins_curves.csv",
                                              "results/test_spacecraft_margins.json"}));
}

/// The PID of a process that has ended (forked, exited, reaped): no process has it right after.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int st = 0;
  waitpid(pid, &st, 0);
  return pid;
}

TEST_F(OutputPathsCli, StaleTemporariesOfDeadProcessesAreRemovedWhenTheNameIsWrittenAgain) {
  const std::string s = write_scenario(short_spacecraft());
  const std::string dead = std::to_string(dead_pid()), alive = std::to_string(::getpid());
  const std::vector<std::string> stale = {"a.csv.tmp." + dead, "m.json.tmp." + dead};
  // Kept: a live process's temporary (it may still rename it), another name's, and names that
  // are not NAME.tmp.DIGITS.
  const std::vector<std::string> kept = {"a.csv.tmp." + alive, "b.csv.tmp." + dead, "a.csv.tmp.12x", "a.csv.tmp.",
                                         "xa.csv.tmp." + dead};
  for (const auto& f : stale) test::write_text(path(f), "left by a killed ofc");
  for (const auto& f : kept) test::write_text(path(f), "not ofc's to remove");
  ASSERT_EQ(test::run_ofc("simulate " + s + " -q --csv " + path("a.csv") + " --metrics " + path("m.json")).status, 0);
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(path(f))) << f;
  for (const auto& f : kept) EXPECT_TRUE(fs::exists(path(f))) << f;
}

TEST_F(OutputPathsCli, QuietSuppressesEverythingButErrorsAndStatsPrintsTheRunsCounts) {
  const std::string s1 = write_scenario(short_spacecraft(1.0), "one.json");
  const std::string s2 = write_scenario(short_spacecraft(2.0), "two.json");
  const auto loud = test::run_ofc("simulate " + s1 + " --csv " + path("a.csv"));
  ASSERT_EQ(loud.status, 0) << loud.output;
  EXPECT_NE(loud.output.find("test_spacecraft: ok, "), std::string::npos) << loud.output;
  const auto quiet = test::run_ofc("simulate " + s1 + " -q --csv " + path("a.csv"));
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.output, "");
  // --stats with -q: the stats line alone. samples counts the sampling instants kT of the run:
  // doubling t_final from 1 s to 2 s at T = 5 ms adds exactly 1 / 0.005 = 200 of them, whatever
  // the convention at the ends. Every sample restarts the integrator (the control is piecewise
  // constant), so steps >= samples and each step evaluates the right-hand side at least once.
  const std::regex line(
      R"(stats: samples (\d+), steps (\d+), rhs_evals (\d+), reinits (\d+), in-process time ([0-9.e+-]+) ms\n)");
  long samples[2] = {0, 0};
  int k = 0;
  for (const std::string& s : {s1, s2}) {
    const auto st = test::run_ofc("simulate " + s + " -q --stats --csv " + path("b.csv"));
    ASSERT_EQ(st.status, 0) << st.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(st.output, m, line)) << st.output;
    samples[k++] = std::stol(m[1]);
    const long steps = std::stol(m[2]), rhs = std::stol(m[3]), reinits = std::stol(m[4]);
    EXPECT_GE(steps, std::stol(m[1]) - 1);
    EXPECT_GE(rhs, steps);
    EXPECT_GE(reinits, std::stol(m[1]) - 1);
    EXPECT_GT(std::stod(m[5]), 0.0);
  }
  EXPECT_EQ(samples[1] - samples[0], 200);
  EXPECT_GE(samples[0], 200);
  EXPECT_LE(samples[0], 201);

  // sweep: the summary line without -q, nothing with it (the progress line needs a terminal).
  write_scenario(short_spacecraft(), "base.json");
  test::write_text(path("sw.json"), R"({"base": "base.json", "grid": {"controller.Kp": [800, 1600]}})");
  const auto sw = test::run_ofc("sweep " + path("sw.json") + " --jobs 1 --csv " + path("sw.csv"));
  ASSERT_EQ(sw.status, 0);
  EXPECT_NE(sw.output.find("sw: 2 runs, 0 failed this session -> "), std::string::npos) << sw.output;
  const auto swq = test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --csv " + path("sw.csv"));
  ASSERT_EQ(swq.status, 0);
  EXPECT_EQ(swq.output, "");

  // region: -q drops the line per direction and keeps the summary.
  const std::string region = "region " + s1 + " --directions 2 --resolution 0.5 --slice-directions 0 --jobs 1 --csv " +
                             path("r.csv") + " --json " + path("r.out.json");
  const auto rl = test::run_ofc(region), rq = test::run_ofc(region + " -q");
  ASSERT_EQ(rl.status, 0) << rl.output;
  ASSERT_EQ(rq.status, 0) << rq.output;
  EXPECT_NE(rl.output.find("  direction   1: radius "), std::string::npos) << rl.output;
  EXPECT_NE(rl.output.find("  direction   2: radius "), std::string::npos) << rl.output;
  EXPECT_EQ(rq.output.find("  direction "), std::string::npos) << rq.output;
  EXPECT_NE(rq.output.find("radius of convergence over 2 directions: "), std::string::npos) << rq.output;
}

TEST_F(OutputPathsCli, SummaryOptionsWriteTheSameSummaryWhereTheyAreTold) {
  write_scenario(short_spacecraft(), "base.json");
  test::write_text(path("sw.json"), R"({"base": "base.json", "grid": {"controller.Kp": [800, 1600]}, "seeds": [1, 2]})");
  ASSERT_EQ(test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --csv " + path("d.csv")).status, 0);
  ASSERT_EQ(
      test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --csv " + path("e.csv") + " --summary " + path("sub/e_sum.csv"))
          .status,
      0);
  EXPECT_FALSE(fs::exists(path("e.summary.csv")));
  const std::string summary = test::read_text(path("d.summary.csv"));
  ASSERT_FALSE(summary.empty());
  EXPECT_EQ(test::read_text(path("sub/e_sum.csv")), summary);
  // Two parameter sets over two seeds: first line, header, one row each.
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 4);
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --shard " + std::to_string(k) + "/2 --csv " +
                            path("s" + std::to_string(k) + ".csv"))
                  .status,
              0);
  ASSERT_EQ(test::run_ofc("merge " + path("s1.csv") + " " + path("s2.csv") + " --csv " + path("m.csv") + " --summary " +
                          path("m_sum.csv"))
                .status,
            0);
  EXPECT_FALSE(fs::exists(path("m.summary.csv")));
  EXPECT_EQ(test::read_text(path("m_sum.csv")), summary);
}

}  // namespace
}  // namespace ofc::cli
