// `ofc simulate` as a user runs it: exit statuses, messages, determinism, atomic results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;

using SimulateCli = test::CliTest;

TEST_F(SimulateCli, SameScenarioAndSeedGiveIdenticalCsv) {
  const auto s = write_scenario(test::spacecraft_scenario());
  const auto a = test::run_ofc("simulate " + s + " --csv " + (dir_ / "a.csv").string());
  const auto b = test::run_ofc("simulate " + s + " --csv " + (dir_ / "b.csv").string());
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  const std::string ca = test::read_text((dir_ / "a.csv").string());
  EXPECT_GT(ca.size(), 10000u);
  EXPECT_EQ(ca, test::read_text((dir_ / "b.csv").string()));
  // Another seed draws other noise: the comparison above can fail.
  auto j = test::spacecraft_scenario();
  j["sensor"]["seed"] = 2;
  const auto c = test::run_ofc("simulate " + write_scenario(j, "s2.json") + " --csv " + (dir_ / "c.csv").string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(ca, test::read_text((dir_ / "c.csv").string()));
}

TEST_F(SimulateCli, CsvHasTheColumnsOfSpec5AndMetricsFile) {
  const auto s = write_scenario(test::spacecraft_scenario());
  const auto r =
      test::run_ofc("simulate " + s + " --csv " + (dir_ / "a.csv").string() + " --metrics " + (dir_ / "m.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = test::read_text((dir_ / "a.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,ed_1,ed_2,ed_3,ee_1,ee_2,ee_3,u_1,u_2,u_3,V");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 601);  // header + t = 0, 0.005, ..., 3
  const auto m = nlohmann::json::parse(test::read_text((dir_ / "m.json").string()));
  for (const char* k : {"rms_att", "max_att", "final_att", "chatter", "status"}) EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["status"], "ok");
  for (const char* k : {"rms_pos", "max_pos", "final_pos"}) EXPECT_FALSE(m.contains(k)) << k;  // n = 0
  EXPECT_TRUE(m.contains("ofc_version"));  // provenance (tests/cli/version_cli_test.cpp checks its value)
  EXPECT_EQ(m.size(), 6u);                 // nothing else
}

/// A CSV written by `ofc simulate`: header names and rows of numbers (shortest round-trip text,
/// so strtod gives back the very doubles that were written).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << name;
    return static_cast<std::size_t>(it - columns.begin());
  }
  /// Indices of the columns named prefix1, prefix2, ... (e.g. u_1 .. u_p).
  std::vector<std::size_t> group(const std::string& prefix) const {
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < columns.size(); ++j)
      if (columns[j].rfind(prefix, 0) == 0) out.push_back(j);
    return out;
  }
};

Csv read_csv(const std::string& file) {
  Csv c;
  std::istringstream in(test::read_text(file));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) c.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    EXPECT_EQ(row.size(), c.columns.size());
    c.rows.push_back(row);
  }
  return c;
}

/// docs/reference/outputs.md, by hand: sqrt of the mean over successive rows of ||c_k - c_k-1||^2.
double chatter_of(const Csv& c, const std::vector<std::size_t>& cols, std::size_t stride = 1) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = stride; k < c.rows.size(); k += stride, ++n)
    for (std::size_t j : cols) sum += std::pow(c.rows[k][j] - c.rows[k - stride][j], 2);
  return std::sqrt(sum / n);
}

double norm_of(const std::vector<double>& row, const std::vector<std::size_t>& cols) {
  double s = 0.0;
  for (std::size_t j : cols) s += row[j] * row[j];
  return std::sqrt(s);
}

TEST_F(SimulateCli, ChatterUsesEveryControlSampleWhateverIsLogged) {
  // A log_every = 1 run's CSV holds u at every control sample, so chatter follows from it by hand;
  // a log_every = 5 run is the same run (logging does not feed back) and must report the same
  // chatter, taken over all 600 differences, not over its 120 logged rows. Same sums of the same
  // doubles in possibly another order: 1e-12 relative. Two variants: the paper's spacecraft
  // (quantised, noisy: u jumps every sample) and exact measurements, where u is smooth and the
  // chatter of the logged rows alone is ~5 times larger (one step of 5 samples instead of 5 steps
  // of one), which the test must tell apart from the right value.
  for (const bool exact : {false, true}) {
    SCOPED_TRACE(exact ? "exact sensor" : "paper's sensor");
    auto j = test::spacecraft_scenario();
    if (exact) j.erase("sensor");
    j["simulation"]["log_every"] = 1;
    const auto one = test::run_ofc("simulate " + write_scenario(j, "one.json") + " -q --csv " + path("one.csv") + " --metrics " +
                                   path("one.m.json"));
    j["simulation"]["log_every"] = 5;
    const auto five = test::run_ofc("simulate " + write_scenario(j, "five.json") + " -q --csv " + path("five.csv") +
                                    " --metrics " + path("five.m.json"));
    ASSERT_EQ(one.status, 0) << one.output;
    ASSERT_EQ(five.status, 0) << five.output;
    const Csv all = read_csv(path("one.csv")), sparse = read_csv(path("five.csv"));
    ASSERT_EQ(all.rows.size(), 601u);
    ASSERT_EQ(sparse.rows.size(), 121u);
    const auto u = all.group("u_");
    ASSERT_EQ(u.size(), 3u);
    const double by_hand = chatter_of(all, u);
    EXPECT_NEAR(read_json("one.m.json")["chatter"].get<double>(), by_hand, 1e-12 * by_hand);
    EXPECT_NEAR(read_json("five.m.json")["chatter"].get<double>(), by_hand, 1e-12 * by_hand);
    if (exact) {
      EXPECT_GT(chatter_of(sparse, sparse.group("u_")), 3.0 * by_hand);
    }
    // The same numbers at the logged instants: rows 5k of the full run.
    for (std::size_t k = 0; k < sparse.rows.size(); ++k) ASSERT_EQ(sparse.rows[k], all.rows[5 * k]) << "row " << k;
  }
}

TEST_F(SimulateCli, FinalErrorsAreThoseOfTheLastLoggedRow) {
  // docs/reference/outputs.md: final_pos = ||x~_d||, final_att = ||eps~_d|| at the last logged instant. With
  // log_every = 7 over 600 samples the last logged row is t = 2.975 s, not t_final: the metric
  // must follow the log. Two translating bodies: x~_d = ed_1..ed_6, eps~_d = ed_7..ed_12. The
  // norms of the same doubles: 1e-15 relative.
  nlohmann::json j =
      nlohmann::json::parse(test::read_text(std::string(OFC_SOURCE_DIR) + "/configs/formation_two_spacecraft.json"));
  j["simulation"]["log_every"] = 7;
  const auto r = test::run_ofc("simulate " + write_scenario(j) + " -q --csv " + path("f.csv") + " --metrics " + path("m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = read_csv(path("f.csv"));
  ASSERT_EQ(c.rows.size(), 86u);  // k = 0, 7, ..., 595
  EXPECT_DOUBLE_EQ(c.rows.back()[c.col("t")], 2.975);
  std::vector<std::size_t> pos, att;
  for (int i = 1; i <= 6; ++i) pos.push_back(c.col("ed_" + std::to_string(i)));
  for (int i = 7; i <= 12; ++i) att.push_back(c.col("ed_" + std::to_string(i)));
  const auto m = read_json("m.json");
  for (const char* k : {"rms_pos", "max_pos", "final_pos", "rms_att", "max_att", "final_att", "chatter", "status"})
    EXPECT_TRUE(m.contains(k)) << k;
  const double fp = norm_of(c.rows.back(), pos), fa = norm_of(c.rows.back(), att);
  EXPECT_NEAR(m["final_pos"].get<double>(), fp, 1e-15 * fp);
  EXPECT_NEAR(m["final_att"].get<double>(), fa, 1e-15 * fa);
  // Teeth: the final errors differ from the first row's and from the maxima.
  EXPECT_LT(fp, 0.5 * norm_of(c.rows.front(), pos));
  EXPECT_LT(m["final_att"].get<double>(), 0.5 * m["max_att"].get<double>());
}

TEST_F(SimulateCli, UnwritableOutputExitsWithTwoAndLeavesThePreviousFiles) {
  // Exit 2 (the command line named an unusable file, like invalid input), not 1 (a negative
  // answer): a folder given as --csv, and a --metrics file under a regular file. Checked before
  // the run, so the CSV that could be written is not replaced either; no temporary file remains.
  const auto s = write_scenario(test::spacecraft_scenario());
  fs::create_directories(path("folder"));
  const auto a = test::run_ofc("simulate " + s + " -q --csv " + path("folder"));
  EXPECT_EQ(a.status, 2) << a.output;
  EXPECT_NE(a.output.find("ofc: error: " + path("folder") + ": "), std::string::npos) << a.output;
  EXPECT_TRUE(fs::is_empty(path("folder")));

  const std::string csv = path("out.csv");
  test::write_text(csv, "previous\n");
  test::write_text(path("plain"), "x");
  const auto b = test::run_ofc("simulate " + s + " -q --csv " + csv + " --metrics " + path("plain/m.json"));
  EXPECT_EQ(b.status, 2) << b.output;
  EXPECT_NE(b.output.find("ofc: error: " + path("plain/m.json") + ": "), std::string::npos) << b.output;
  EXPECT_EQ(test::read_text(csv), "previous\n");
  EXPECT_EQ(test::read_text(path("plain")), "x");
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  // The same command with a usable metrics path succeeds and replaces the CSV.
  const auto c = test::run_ofc("simulate " + s + " -q --csv " + csv + " --metrics " + path("m.json"));
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_NE(test::read_text(csv), "previous\n");
}

TEST_F(SimulateCli, BadInputExitsWithTwoAndNamesTheKey) {
  auto j = test::spacecraft_scenario();
  j["controller"]["Lv"] = -120;
  const std::string s = write_scenario(j);
  const std::string csv = (dir_ / "out.csv").string();
  test::write_text(csv, "previous\n");
  const auto r = test::run_ofc("simulate " + s + " --csv " + csv);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(s + ": controller.Lv: expected a positive number, got -120"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(csv), "previous\n");  // the previous result is untouched
  const auto missing = test::run_ofc("simulate " + (dir_ / "nope.json").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("cannot open"), std::string::npos);
  test::write_text((dir_ / "broken.json").string(), "{ \"name\": ");
  const auto broken = test::run_ofc("simulate " + (dir_ / "broken.json").string());
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.output.find("not valid JSON"), std::string::npos);
  EXPECT_EQ(test::run_ofc("simulate").status, 2);  // missing argument
}

TEST_F(SimulateCli, DivergingRunIsAFailedRunWithItsReason) {
  // Gains far beyond what 5 ms sampling supports (k_v T / m ~ 50): the sampled loop is unstable.
  auto j = test::spacecraft_scenario();
  j["controller"]["Kv"] = 10000;
  j["controller"]["Kp"] = 1e6;
  j["simulation"]["t_final"] = 30.0;
  const auto r = test::run_ofc("simulate " + write_scenario(j) + " --csv " + (dir_ / "d.csv").string() + " --metrics " +
                               (dir_ / "m.json").string());
  EXPECT_EQ(r.status, 1) << r.output;
  const auto m = nlohmann::json::parse(test::read_text((dir_ / "m.json").string()));
  EXPECT_NE(m["status"].get<std::string>().find("diverged"), std::string::npos) << m.dump();
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

}  // namespace
}  // namespace ofc::cli
