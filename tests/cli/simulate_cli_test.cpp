// `ofc simulate` as a user runs it: exit statuses, messages, determinism, atomic results.
#include <gtest/gtest.h>

#include <filesystem>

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
  const auto r = test::run_ofc("simulate " + s + " --csv " + (dir_ / "a.csv").string() + " --metrics " + (dir_ / "m.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = test::read_text((dir_ / "a.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,ed_1,ed_2,ed_3,ee_1,ee_2,ee_3,u_1,u_2,u_3,V");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 601);  // header + t = 0, 0.005, ..., 3
  const auto m = nlohmann::json::parse(test::read_text((dir_ / "m.json").string()));
  for (const char* k : {"rms_att", "max_att", "chatter", "status"}) EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["status"], "ok");
  EXPECT_FALSE(m.contains("rms_pos"));  // n = 0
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
  const auto r = test::run_ofc("simulate " + write_scenario(j) + " --csv " + (dir_ / "d.csv").string() + " --metrics " + (dir_ / "m.json").string());
  EXPECT_EQ(r.status, 1) << r.output;
  const auto m = nlohmann::json::parse(test::read_text((dir_ / "m.json").string()));
  EXPECT_NE(m["status"].get<std::string>().find("diverged"), std::string::npos) << m.dump();
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

}  // namespace
}  // namespace ofc::cli
