// `ofc check` as a user runs it: the report, the JSON of docs/cli.md, exit statuses, --synthesize.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using CheckCli = test::CliTest;

const std::string kPaper = OFC_SOURCE_DIR "/configs/spacecraft_output_feedback.json";

TEST_F(CheckCli, TwoTranslatingBodiesHaveAFortyEightEntryZetaWhoseNormIsKnownAtRest) {
  // p = 12, so zeta (33) has 4p = 48 entries: more than a p-vector holds (this aborted on an
  // Eigen size assertion). At t = 0 the quintic's v_d = 0, the body is at rest, the observer
  // starts on the true state (e_e = 0, x_e = x so e_de = e_d) with v_e(0) = 0: sigma_d = Lambda_d
  // e_d, sigma_e = 0, and ||zeta||^2 = sum (1 + lambda_d^2) e_d^2 with lambda_d = 1 on positions
  // and 0.01 on attitudes (the file's gains), e_d from its initial state and desired start.
  const auto r = test::run_ofc("check " OFC_SOURCE_DIR "/configs/formation_two_spacecraft.json --json " + path("c.json"));
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.output;
  const double pos[6] = {0 - 0.02, 0 + 0.01, 0 - 0.0, 2 - 1.97, 0 - 0.03, 0 + 0.02};
  const double att[6] = {-0.0044, -0.0022, -0.0009, 0.01, -0.005, 0.002};
  double sq = 0;
  for (double e : pos) sq += (1 + 1.0 * 1.0) * e * e;
  for (double e : att) sq += (1 + 0.01 * 0.01) * e * e;
  EXPECT_NEAR(read_json("c.json")["initial_norm"].get<double>(), std::sqrt(sq), 1e-12 * std::sqrt(sq));
}

TEST_F(CheckCli, PaperSpacecraftHoldsUpToRhoMaxAndWritesTheJsonOfSpec7) {
  const auto r = test::run_ofc("check " + kPaper + " --json " + path("c.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rho_max = 0.74535599"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(B13) binds"), std::string::npos);
  EXPECT_NE(r.output.find("inside Omega_rho"), std::string::npos);
  EXPECT_NE(r.output.find("spectral radius = "), std::string::npos);
  const json j = read_json("c.json");
  for (const char* k : {"rho", "rho_max", "B11", "B12", "B13", "B14", "omega_radius", "initial_norm", "initial_inside"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["rho"], j["rho_max"]);  // R = rho_max when --rho is not given
  EXPECT_NEAR(j["rho_max"].get<double>(), std::sqrt(5.0) / 3.0, 1e-9);
  for (const char* k : {"B11", "B12", "B13", "B14"}) {
    EXPECT_TRUE(j[k]["holds"].get<bool>()) << k;
    EXPECT_GT(j[k]["lhs"].get<double>(), j[k]["rhs"].get<double>()) << k;
  }
  EXPECT_EQ(j["binding"], "(B13)");
  EXPECT_TRUE(j["initial_inside"].get<bool>());
  EXPECT_LT(j["initial_norm"].get<double>(), j["omega_radius"].get<double>());
  EXPECT_LT(j["linearisation"]["max_real_part"].get<double>(), 0.0);
  EXPECT_LT(j["linearisation"]["sampled"]["spectral_radius"].get<double>(), 1.0);
  EXPECT_EQ(j["linearisation"]["sampled"]["period"].get<double>(), 0.005);
}

TEST_F(CheckCli, AskedRhoDecidesTheExitStatus) {
  const auto below = test::run_ofc("check " + kPaper + " --rho 0.5 --json " + path("below.json"));
  EXPECT_EQ(below.status, 0) << below.output;
  EXPECT_EQ(read_json("below.json")["rho"].get<double>(), 0.5);
  const auto above = test::run_ofc("check " + kPaper + " --rho 0.8 --json " + path("above.json"));
  EXPECT_EQ(above.status, 1) << above.output;
  const json j = read_json("above.json");
  EXPECT_FALSE(j["B13"]["holds"].get<bool>());
  EXPECT_TRUE(j["B11"]["holds"].get<bool>());
  EXPECT_FALSE(j["initial_inside"].get<bool>());                                 // no guarantee when the conditions fail
  EXPECT_NE(above.output.find("sufficient, not necessary"), std::string::npos);  // said, not hidden
}

TEST_F(CheckCli, InvalidInputExitsWithTwoAndNamesTheProblem) {
  const auto rho = test::run_ofc("check " + kPaper + " --rho 1.5");
  EXPECT_EQ(rho.status, 2);
  EXPECT_NE(rho.output.find("--rho: expected a number in (0, 1), got 1.5"), std::string::npos) << rho.output;
  const auto passivity = test::run_ofc("check " + std::string(OFC_SOURCE_DIR "/configs/spacecraft_passivity_filter.json"));
  EXPECT_EQ(passivity.status, 2);
  EXPECT_NE(passivity.output.find("controller.type: expected \"output_feedback\""), std::string::npos) << passivity.output;
  auto j = test::spacecraft_scenario();
  j["controller"]["Lp"] = -1;
  const std::string bad = write_scenario(j);
  const auto gain = test::run_ofc("check " + bad);
  EXPECT_EQ(gain.status, 2);
  EXPECT_NE(gain.output.find(bad + ": controller.Lp: expected a positive number"), std::string::npos) << gain.output;
  EXPECT_EQ(test::run_ofc("check " + kPaper + " --synthesize").status, 2);  // needs --rho
  EXPECT_EQ(test::run_ofc("check").status, 2);
}

TEST_F(CheckCli, SynthesizeWritesAScenarioThatPassesTheCheckAtRho) {
  const auto r = test::run_ofc("check " + kPaper + " --synthesize --rho 0.5 --out " + path("syn.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const json doc = read_json("syn.json");
  EXPECT_EQ(doc["name"], "spacecraft_output_feedback_synthesized");
  EXPECT_EQ(doc["controller"]["Lambda_d"], 0.01);  // kept
  EXPECT_EQ(doc["controller_model"], json::parse(test::read_text(kPaper))["controller_model"]);
  const auto again = test::run_ofc("check " + path("syn.json") + " --rho 0.5 --json " + path("again.json"));
  EXPECT_EQ(again.status, 0) << again.output;
  const json j = read_json("again.json");
  for (const char* k : {"B11", "B12", "B13", "B14"}) {
    EXPECT_TRUE(j[k]["holds"].get<bool>()) << k;
    EXPECT_LT(j[k]["margin"].get<double>(), 1e-5 * j[k]["lhs"].get<double>()) << k << ": the gains are minimal";
  }
}

TEST_F(CheckCli, PaperArmFailsTheConditionsButIsLocallyStable) {
  // The arm's operational-space M mixes kg and kg m^2 (M_m ~ 0.4, M_M ~ 300): the paper's gains
  // fail (B12)-(B14) for every rho, yet the loop is locally exponentially stable.
  const std::string arm = OFC_SOURCE_DIR "/configs/manipulator_output_feedback.json";
  const auto r = test::run_ofc("check " + arm + " --json " + path("arm.json"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("No rho in (0, 1)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sufficient, not necessary"), std::string::npos);
  const json j = read_json("arm.json");
  EXPECT_TRUE(j["rho_max"].is_null());
  EXPECT_NE(j["bounds"]["method"].get<std::string>().find("sampled"), std::string::npos);
  EXPECT_LT(j["linearisation"]["max_real_part"].get<double>(), 0.0);
  EXPECT_LT(j["linearisation"]["sampled"]["spectral_radius"].get<double>(), 1.0);
}

}  // namespace
}  // namespace ofc::cli
