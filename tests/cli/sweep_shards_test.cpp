// Shards of one sweep run as separate processes at the same time (GNU parallel, as on a machine
// without a scheduler) and merged with `ofc merge` give the bytes of a single `--jobs 1` process.
// Skipped when GNU parallel is not on PATH (Debian package `parallel`, scripts/install_deps.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

bool gnu_parallel_on_path() {
  // moreutils ships another `parallel` with other options: ask for GNU's banner.
  return std::system("parallel --version 2>/dev/null | grep -q 'GNU parallel'") == 0;
}

class SweepShards : public test::CliTest {};

TEST_F(SweepShards, ThreeShardsRunByGnuParallelMergeToTheBytesOfOneProcess) {
  if (!gnu_parallel_on_path())
    GTEST_SKIP() << "GNU parallel is not on PATH (Debian package `parallel`; scripts/install_deps.sh installs it)";
  json base = test::spacecraft_scenario();
  base["simulation"]["t_final"] = 1.0;
  write_scenario(base, "base.json");
  // 2 x 4 gains x 2 seeds = 16 runs: 16 is not a multiple of 3, so the shards differ in size.
  const json sweep = {{"base", "base.json"},
                      {"grid", {{"controller.Kp", {800, 3200}}, {"controller.Lv.attitude", {30, 60, 120, 240}}}},
                      {"seeds", {1, 2}}};
  test::write_text(path("sweep.json"), sweep.dump(2));

  auto single = test::run_ofc("sweep " + path("sweep.json") + " --jobs 1 -q --csv " + path("single.csv"));
  ASSERT_EQ(single.status, 0) << single.output;

  // One process per shard, all three at once; --halt: any failing shard fails the command.
  const std::string cmd = "parallel --will-cite --halt now,fail=1 -j 3 " + std::string(OFC_BINARY) + " sweep " +
                          path("sweep.json") + " --shard {}/3 --csv " + path("shard_{}.csv") +
                          " --jobs 1 -q ::: 1 2 3 </dev/null";
  auto par = test::shell(cmd);
  ASSERT_EQ(par.status, 0) << cmd << "\n" << par.output;
  for (int k = 1; k <= 3; ++k) {
    const std::string s = test::read_text(path("shard_" + std::to_string(k) + ".csv"));
    EXPECT_NE(s.find(" shard " + std::to_string(k) + "/3"), std::string::npos) << "shard " << k << ":\n" << s;
  }

  auto merged = test::run_ofc("merge " + path("shard_3.csv") + " " + path("shard_1.csv") + " " + path("shard_2.csv") + " --csv " +
                              path("merged.csv"));
  ASSERT_EQ(merged.status, 0) << merged.output;
  const std::string one = test::read_text(path("single.csv"));
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 2 + 16);
  EXPECT_EQ(test::read_text(path("merged.csv")), one);
  EXPECT_EQ(test::read_text(path("merged.summary.csv")), test::read_text(path("single.summary.csv")));
}

}  // namespace
}  // namespace ofc::cli
