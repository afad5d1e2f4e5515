// `ofc merge` (io::merge_sweep_shards) as a k-way merge: shards written by hand here (not by a
// sweep), so the expected file is built independently: the whole sweep's first line, the header
// row, then every run's row in index order, byte for byte. Uneven shards (runs not a multiple of
// N), a quoted field, shards given in any order; and a shard whose rows are not in the order ofc
// writes them (which a merge holding one row per shard cannot reorder) is refused naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/input_error.hpp"
#include "io/sweep_csv.hpp"

namespace ofc::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class MergeShards : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("ofc_merge_test_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  static std::string row(long i) {
    // A field with a comma (quoted) in some rows, so the lines are copied, not re-formed.
    return std::to_string(i) + "," + std::to_string(i * 0.5) + "," + (i % 3 == 0 ? "\"diverged, at t=1\"" : "ok");
  }
  static std::string first_line(long runs, int k, int n) {
    std::string s = "# ofc 9.9 sweep abcdef runs " + std::to_string(runs) + " per_point 1";
    if (n > 0) s += " shard " + std::to_string(k) + "/" + std::to_string(n);
    return s + " git 0123abc\n";
  }
  /// Shard k of n as ofc writes it: its runs i = k-1, k-1+n, ... in that order (or as `order` lists).
  std::string write_shard(long runs, int k, int n, std::vector<long> order = {}) {
    if (order.empty())
      for (long i = k - 1; i < runs; i += n) order.push_back(i);
    const std::string p = path("s" + std::to_string(k) + ".csv");
    std::ofstream o(p, std::ios::binary);
    o << first_line(runs, k, n) << "index,x,status\n";
    for (long i : order) o << row(i) << "\n";
    return p;
  }
};

TEST_F(MergeShards, GivesTheWholeSweepByteForByteWhateverTheShardOrder) {
  for (const auto& [runs, n] : std::vector<std::pair<long, int>>{{10, 3}, {7, 7}, {1000, 4}, {5, 1}}) {
    SCOPED_TRACE(std::to_string(runs) + " runs, " + std::to_string(n) + " shards");
    std::vector<std::string> shards;
    for (int k = n; k >= 1; --k) shards.push_back(write_shard(runs, k, n));  // given last shard first
    std::string expected = first_line(runs, 0, 0) + "index,x,status\n";
    for (long i = 0; i < runs; ++i) expected += row(i) + "\n";
    const SweepFileHeader h = merge_sweep_shards(shards, path("whole.csv"));
    EXPECT_EQ(h.runs, runs);
    EXPECT_EQ(slurp(path("whole.csv")), expected);
    for (const auto& s : shards) fs::remove(s);
  }
}

TEST_F(MergeShards, RefusesAShardWhoseRowsAreOutOfOrderOrRepeated) {
  const std::string s1 = write_shard(6, 1, 2);
  for (const std::vector<long>& bad : {std::vector<long>{3, 1, 5}, std::vector<long>{1, 1, 5}}) {
    const std::string s2 = write_shard(6, 2, 2, bad);
    try {
      merge_sweep_shards({s1, s2}, path("whole.csv"));
      ADD_FAILURE() << "merged a shard with rows out of order";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(s2), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected run"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("whole.csv")));  // nothing half written
  }
}

}  // namespace
}  // namespace ofc::io
