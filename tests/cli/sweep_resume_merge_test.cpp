// The journal's contracts as a user meets them, through the binary: `ofc sweep --resume` keeps
// every complete row of FILE.partial (it does not recompute them) and recomputes only a row cut
// by a kill; `ofc merge` refuses an unfinished shard, a shard whose last line was cut, and a
// first line whose `shard K/N` is not two whole numbers, naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "io/sweep_csv.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string join(const std::vector<std::string>& f) {
  std::string s;
  for (std::size_t k = 0; k < f.size(); ++k) s += (k ? "," : "") + f[k];
  return s;
}

class SweepJournalCli : public test::CliTest {
 protected:
  /// 3 gains x 2 seeds of the paper's spacecraft, 1 s runs: 6 rows.
  std::string write_sweep() {
    json base = test::spacecraft_scenario();
    base["simulation"]["t_final"] = 1.0;
    write_scenario(base, "base.json");
    const json s = {{"base", "base.json"}, {"grid", {{"controller.Kp", {800, 1600, 3200}}}}, {"seeds", {1, 2}}};
    test::write_text(path("sweep.json"), s.dump(2));
    return path("sweep.json");
  }
};

TEST_F(SweepJournalCli, ResumeKeepsTheCompleteRowsAndRecomputesOnlyTheCutOne) {
  const std::string sweep = write_sweep();
  ASSERT_EQ(test::run_ofc("sweep " + sweep + " -q --jobs 1 --csv " + path("full.csv")).status, 0);
  const std::vector<std::string> full = lines_of(test::read_text(path("full.csv")));
  ASSERT_EQ(full.size(), 2u + 6u);  // first line, header, 6 rows
  const std::vector<std::string> cols = io::split_csv_line(full[1]);
  const auto rms = std::find(cols.begin(), cols.end(), "rms_att") - cols.begin();
  ASSERT_LT(rms, static_cast<long>(cols.size()));

  // The partial file of a sweep killed while writing its 5th row (index 4): rows 0-3 complete,
  // row 1 doctored to a valid but different rms_att (a recomputation would restore the true
  // one), row 4 cut in the middle of a number.
  std::vector<std::string> doctored = io::split_csv_line(full[2 + 1]);
  doctored[rms] = "123.5";
  ASSERT_NE(io::split_csv_line(full[2 + 1])[rms], "123.5");
  std::string partial =
      full[0] + "\n" + full[1] + "\n" + full[2] + "\n" + join(doctored) + "\n" + full[4] + "\n" + full[5] + "\n";
  partial += full[6].substr(0, full[6].size() / 2);  // no newline: cut by the kill
  test::write_text(path("k.csv.partial"), partial);

  const auto r = test::run_ofc("sweep " + sweep + " --jobs 2 --resume --csv " + path("k.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  // Four rows were complete: the printed count is theirs, not the cut fifth one's.
  EXPECT_NE(r.output.find(": 6 runs (4 resumed)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("k.csv.partial")));
  const std::vector<std::string> k = lines_of(test::read_text(path("k.csv")));
  ASSERT_EQ(k.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (i == 3) EXPECT_EQ(k[i], join(doctored)) << "the complete row 1 was recomputed, not resumed";
    else
      EXPECT_EQ(k[i], full[i]) << "line " << i + 1 << (i == 6 ? " (the cut row, to be recomputed)" : "");
  }
}

TEST_F(SweepJournalCli, ResumeOfACompleteFileRunsNothing) {
  const std::string sweep = write_sweep();
  ASSERT_EQ(test::run_ofc("sweep " + sweep + " -q --jobs 1 --csv " + path("full.csv")).status, 0);
  // Doctor a row of the finished file: --resume must leave it, not run the sweep again.
  std::string text = test::read_text(path("full.csv"));
  std::vector<std::string> l = lines_of(text);
  std::vector<std::string> f = io::split_csv_line(l[2]);
  f[io::split_csv_line(l[1]).size() - 2] = "0.5";  // rho_max, a valid number
  l[2] = join(f);
  text.clear();
  for (const auto& x : l) text += x + "\n";
  test::write_text(path("full.csv"), text);
  const auto r = test::run_ofc("sweep " + sweep + " --jobs 1 --resume --csv " + path("full.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("already complete (6 runs)"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(path("full.csv")), text);
}

TEST_F(SweepJournalCli, MergeRefusesAnUnfinishedOrCutShardAndAMalformedShardHeader) {
  const std::string sweep = write_sweep();
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(test::run_ofc("sweep " + sweep + " -q --jobs 1 --shard " + std::to_string(k) + "/2 --csv " +
                            path("s" + std::to_string(k) + ".csv"))
                  .status,
              0);
  const std::string s1 = test::read_text(path("s1.csv")), s2 = test::read_text(path("s2.csv"));
  ASSERT_EQ(test::run_ofc("merge " + path("s1.csv") + " " + path("s2.csv") + " --csv " + path("ok.csv")).status, 0);

  // Shard 2 without its last row: complete lines, one run short (an interrupted shard renamed by hand).
  const std::size_t last = s2.rfind('\n', s2.size() - 2);
  test::write_text(path("short.csv"), s2.substr(0, last + 1));
  auto r = test::run_ofc("merge " + path("s1.csv") + " " + path("short.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path("short.csv") + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("holds 2 of its 3 runs: an unfinished shard"), std::string::npos) << r.output;

  // Its last line cut in the middle.
  test::write_text(path("cut.csv"), s2.substr(0, s2.size() - 5));
  r = test::run_ofc("merge " + path("s1.csv") + " " + path("cut.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path("cut.csv") + ": line 5: a cut last line"), std::string::npos) << r.output;

  // `shard x/y` in the first line (once std::stoi's exception, exit 1): exit 2 naming line 1.
  std::string bad = s1;
  bad.replace(bad.find(" shard 1/2"), 10, " shard x/y");
  test::write_text(path("xy.csv"), bad);
  r = test::run_ofc("merge " + path("xy.csv") + " " + path("s2.csv") + " --csv " + path("m.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(path("xy.csv") + ": line 1: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("whole numbers, got `x/y`"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("m.csv")));
}

}  // namespace
}  // namespace ofc::cli
