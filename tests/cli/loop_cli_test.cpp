// `ofc loop` as a user runs it: the JSON of docs/reference/loop.md (every key, margins as factors,
// null where none exists with the reason in the text), the CSV's columns and its Nyquist points
// against the JSON's crossings, and bad input (continuous time, a skew out of range) exiting 2 naming the key.
// Deliberate breaks seen failing (each compiled into a copy of ofc, 2026-12-24): a null margin
// written as 0 (JsonHasEveryKey), the csv's Li_re written with its sign flipped (NyquistPoints; L_ii
// in its place would not be seen: the spacecraft's axes decouple), the continuous-time error naming
// `sampling` (ContinuousTime), the skew's check written so that nan passes (SkewOutOfRange).
#include <gtest/gtest.h>

#include <cmath>

#include "io/sweep_csv.hpp"
#include "support/csv_rows.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

class LoopCli : public test::CliTest {};

TEST_F(LoopCli, JsonHasEveryKeyAndTheTextTheReasonsForNulls) {
  const std::string s = write_scenario(test::spacecraft_scenario());
  const auto p = test::run_ofc("loop " + s + " --json " + path("m.json") + " --csv " + path("m.csv") + " --points 400");
  ASSERT_EQ(p.status, 0) << p.output;
  const json j = read_json("m.json");
  ASSERT_EQ(j["channels"].size(), 3u);
  for (const auto& c : j["channels"]) {
    ASSERT_TRUE(c["gain_margin"].is_array() && c["gain_margin"].size() == 2);
    EXPECT_TRUE(c["gain_margin"][0].is_null());  // the double integrator: no lower crossing
    EXPECT_GT(c["gain_margin"][1].get<double>(), 1.0);
    EXPECT_TRUE(c["gain_margin_frequency"][0].is_null());
    EXPECT_GT(c["phase_margin"].get<double>(), 0.0);
    EXPECT_GT(c["phase_margin_frequency"].get<double>(), 0.0);
    EXPECT_GT(c["delay_margin"].get<double>(), 0.0);
    const auto& d = c["disk"];
    EXPECT_GT(d["alpha"].get<double>(), 0.0);
    EXPECT_LT(d["gain"][0].get<double>(), 1.0);
    EXPECT_GT(d["gain"][1].get<double>(), 1.0);
    EXPECT_GT(d["phase"].get<double>(), 0.0);
    EXPECT_GT(d["frequency"].get<double>(), 0.0);
  }
  const auto& all = j["all"]["disk"];
  EXPECT_LE(all["alpha_lower"].get<double>(), all["alpha_upper"].get<double>() * (1 + 1e-9));
  EXPECT_TRUE(all["gain"].is_array() && all["phase"].is_number());
  EXPECT_TRUE(j["delay_margin_exact"].is_number());
  EXPECT_EQ(j["skew"].get<double>(), 0.0);
  // The text says why the low gain margin is null, and gives the gains in dB too.
  EXPECT_NE(p.output.find("gain margin low : none: no phase crossing"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find(" dB)"), std::string::npos);
}

TEST_F(LoopCli, NyquistPointsOfTheCsvCrossTheNegativeAxisAtTheGainMargin) {
  const std::string s = write_scenario(test::spacecraft_scenario());
  ASSERT_EQ(test::run_ofc("loop " + s + " --json " + path("m.json") + " --csv " + path("m.csv") + " --points 3000").status, 0);
  const json j = read_json("m.json");
  const auto rows = test::read_csv_rows(test::read_text(path("m.csv")));
  ASSERT_EQ(rows.size(), 3000u);
  for (const char* col :
       {"w", "Lii_db_1", "Lii_deg_3", "Li_db_2", "Li_deg_1", "Li_re_3", "Li_im_1", "sigma_L_1", "sigma_S_3", "mu_upper"})
    ASSERT_TRUE(rows[0].count(col)) << col;
  // The high gain margin k: the Nyquist curve passes through -1/k; on the csv's grid, the point
  // nearest the negative real axis (Im changes sign, Re < 0) lies within the grid's spacing of it.
  for (int i = 1; i <= 3; ++i) {
    const double k = j["channels"][i - 1]["gain_margin"][1].get<double>();
    double best = 1e300;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::string re = "Li_re_" + std::to_string(i), im = "Li_im_" + std::to_string(i);
      const double im0 = std::stod(rows[r - 1].at(im)), im1 = std::stod(rows[r].at(im)), re1 = std::stod(rows[r].at(re));
      if (im0 * im1 <= 0 && re1 < 0) best = std::min(best, std::abs(re1 + 1.0 / k));
    }
    EXPECT_LT(best, 0.01 / k) << "channel " << i;
  }
}

TEST_F(LoopCli, ContinuousTimeScenarioExitsTwoNamingThePeriod) {
  json j = test::spacecraft_scenario();
  j["sampling"]["period"] = 0.0;
  j.erase("sensor");
  const auto p = test::run_ofc("loop " + write_scenario(j));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("sampling.period"), std::string::npos) << p.output;
}

// A passivity law fed with a difference quotient exists on samples only: its loop used to end as
// "the run failed" (exit 1, a logic_error from the continuous-time estimator), then was refused
// (exit 2). Its equilibrium is now the one-sample map's fixed point, and it has margins. Seen
// failing (exit 2) with the refusal put back in analyse_loop; the numbers are checked against a
// hand model in LoopAnalysis.SpacecraftDifferenceLawIsTheHandAxisModel.
TEST_F(LoopCli, DifferenceVelocityHasItsMargins) {
  json j = test::spacecraft_scenario();
  j["controller"] = {{"type", "passivity"}, {"velocity", "difference"}, {"Kp", 1600.0}, {"Kv", 35.0}, {"Lambda_d", 0.01}};
  const auto p = test::run_ofc("loop " + write_scenario(j) + " --json " + path("d.json"));
  ASSERT_EQ(p.status, 0) << p.output;
  const json d = read_json("d.json");
  ASSERT_EQ(d["channels"].size(), 3u);
  for (const auto& c : d["channels"]) {
    EXPECT_GT(c["gain_margin"][1].get<double>(), 1.0);
    EXPECT_GT(c["phase_margin"].get<double>(), 0.0);
    EXPECT_GT(c["disk"]["alpha"].get<double>(), 0.0);
  }
  EXPECT_LT(d["spectral_radius"].get<double>(), 1.0);
}

TEST_F(LoopCli, SkewOutOfRangeExitsTwoNamingTheOption) {
  const std::string s = write_scenario(test::spacecraft_scenario());
  for (const char* bad : {"1.5", "-2", "nan"}) {
    const auto p = test::run_ofc("loop " + s + " --skew " + bad);
    EXPECT_EQ(p.status, 2) << bad << ": " << p.output;
    EXPECT_NE(p.output.find("--skew"), std::string::npos) << p.output;
  }
}

}  // namespace
}  // namespace ofc::cli
