// `ofc sweep` and `ofc merge` as a user runs them: the same bytes for any --jobs and for shards
// merged back, --resume after kill -9, merge refusing shards that do not belong together, and
// exit 2 for an invalid varied value.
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

class SweepCli : public test::CliTest {
 protected:
  /// A 3 x 3 grid of the paper's spacecraft gains, `seeds` seeds, 1 s runs.
  std::string write_sweep(int seeds = 2, double t_final = 1.0, const std::string& name = "sweep.json") {
    json base = test::spacecraft_scenario();
    base["simulation"]["t_final"] = t_final;
    write_scenario(base, "base.json");
    json s = {{"base", "base.json"},
              {"grid", {{"controller.Kp", {800, 1600, 3200}}, {"controller.Lv.attitude", {60, 120, 240}}}}};
    for (int k = 1; k <= seeds; ++k) s["seeds"].push_back(k);
    test::write_text(path(name), s.dump(2));
    return path(name);
  }
};

TEST_F(SweepCli, SameBytesForAnyJobCountAndForShardsMergedBack) {
  const std::string sweep = write_sweep();
  auto r1 = test::run_ofc("sweep " + sweep + " --jobs 1 -q --csv " + path("j1.csv"));
  ASSERT_EQ(r1.status, 0) << r1.output;
  auto r2 = test::run_ofc("sweep " + sweep + " --jobs 2 -q --csv " + path("j2.csv"));
  ASSERT_EQ(r2.status, 0) << r2.output;
  const std::string a = test::read_text(path("j1.csv"));
  EXPECT_EQ(a, test::read_text(path("j2.csv")));
  EXPECT_EQ(test::read_text(path("j1.summary.csv")), test::read_text(path("j2.summary.csv")));
  // 1 comment line + header + 3 * 3 * 2 rows, and no partial file left behind.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 2 + 18);
  EXPECT_FALSE(fs::exists(path("j1.csv.partial")));
  for (int k = 1; k <= 3; ++k) {
    auto r = test::run_ofc("sweep " + sweep + " -q --jobs 1 --shard " + std::to_string(k) + "/3 --csv " +
                           path("s" + std::to_string(k) + ".csv"));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  auto m =
      test::run_ofc("merge " + path("s2.csv") + " " + path("s3.csv") + " " + path("s1.csv") + " --csv " + path("merged.csv"));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(test::read_text(path("merged.csv")), a);
  EXPECT_EQ(test::read_text(path("merged.summary.csv")), test::read_text(path("j1.summary.csv")));
}

TEST_F(SweepCli, MergeRefusesShardsOfAnotherSweepAndMissingOrRepeatedShards) {
  const std::string sweep = write_sweep(1);
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(test::run_ofc("sweep " + sweep + " -q --shard " + std::to_string(k) + "/2 --csv " +
                            path("a" + std::to_string(k) + ".csv"))
                  .status,
              0);
  const std::string other = write_sweep(2, 1.0, "other.json");
  ASSERT_EQ(test::run_ofc("sweep " + other + " -q --shard 2/2 --csv " + path("b2.csv")).status, 0);
  auto r = test::run_ofc("merge " + path("a1.csv") + " " + path("b2.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("another sweep"), std::string::npos) << r.output;
  r = test::run_ofc("merge " + path("a1.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("shard 2/2 is missing"), std::string::npos) << r.output;
  r = test::run_ofc("merge " + path("a1.csv") + " " + path("a1.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("given twice"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("m.csv")));
}

TEST_F(SweepCli, ResumeAfterKillNineEndsWithTheBytesOfAnUninterruptedSweep) {
  const std::string sweep = write_sweep(8, 3.0);  // 72 runs of 3 s
  ASSERT_EQ(test::run_ofc("sweep " + sweep + " -q --jobs 2 --csv " + path("full.csv")).status, 0);
  const std::string full = test::read_text(path("full.csv"));
  int resumed_from_partial = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    fs::remove(path("k.csv"));
    fs::remove(path("k.csv.partial"));
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(OFC_BINARY, OFC_BINARY, "sweep", sweep.c_str(), "-q", "--jobs", "2", "--csv", path("k.csv").c_str(), (char*)nullptr);
      _exit(127);
    }
    // Kill once some rows are on disk (the partial file grows), at a moment that varies.
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
      std::error_code ec;
      if (fs::exists(path("k.csv.partial")) && fs::file_size(path("k.csv.partial"), ec) > 600u + 150u * attempt) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_FALSE(fs::exists(path("k.csv")) && test::read_text(path("k.csv")) != full)
        << "a file under the final name must be complete";
    if (fs::exists(path("k.csv.partial"))) ++resumed_from_partial;
    auto r = test::run_ofc("sweep " + sweep + " -q --jobs 2 --resume --csv " + path("k.csv"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(test::read_text(path("k.csv")), full) << "attempt " << attempt;
    EXPECT_FALSE(fs::exists(path("k.csv.partial")));
  }
  EXPECT_GT(resumed_from_partial, 0);
}

class SweepSignal : public SweepCli, public ::testing::WithParamInterface<int> {};

TEST_P(SweepSignal, EndsWith128PlusTheSignalAndAResumeHint) {
  const int sig = GetParam();
  const std::string sweep = write_sweep(8, 3.0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = path("err.txt");
    freopen(log.c_str(), "w", stderr);
    execl(OFC_BINARY, OFC_BINARY, "sweep", sweep.c_str(), "-q", "--jobs", "1", "--csv", path("i.csv").c_str(), (char*)nullptr);
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(path("i.csv.partial")) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
  EXPECT_FALSE(fs::exists(path("i.csv")));
  EXPECT_NE(test::read_text(path("err.txt")).find("--resume"), std::string::npos) << test::read_text(path("err.txt"));
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, SweepSignal, ::testing::Values(SIGINT, SIGTERM));

TEST_F(SweepCli, AnInvalidVariedValueExitsTwoNamingItsPathBeforeAnyRun) {
  write_scenario(test::spacecraft_scenario(), "base.json");
  test::write_text(path("bad.json"), R"({"base": "base.json", "grid": {"controller.Kp": [1600, -3]}})");
  const auto r = test::run_ofc("sweep " + path("bad.json") + " --csv " + path("bad.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("grid.controller.Kp[1]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("bad.csv.partial")));
  test::write_text(path("bad2.json"), R"({"base": "base.json", "grid": {"controller.Kp": [1600]}, "sedes": [1]})");
  const auto r2 = test::run_ofc("sweep " + path("bad2.json"));
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.output.find("sedes"), std::string::npos) << r2.output;
}

}  // namespace
}  // namespace ofc::cli
