// Knob indices as a user meets them: a sweep and a tune over `actuator.limit[6]` of the 7-joint
// Panda run (issue 29: refused before with "expected an index below 6, got 12"), and an index
// 5 past the plant's actuator channels exits 2 naming that index and the count on every
// system type (counts from the models: spacecraft 3 torques, two translating spacecraft 12
// forces and torques, the DH and URDF arms 6 joint torques, the Panda 7). Plus `ofc margins
// --stress` with a misspelt stress: exit 2 naming the option and every allowed stress, never
// taken for the period stress.
//
// Broken on purpose to see these fail: the old fixed count of 6 torques for every arm (the
// Panda sweep and tune exited 2), and parse_stress_choice accepting any word as `period` (the
// misspelt --stress ran).
#include <gtest/gtest.h>

#include <fstream>

#include "support/csv_rows.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

const std::string kConfigs = std::string(OFC_SOURCE_DIR) + "/configs/";

json config(const std::string& name) {
  std::ifstream f(kConfigs + name);
  json j = json::parse(f);
  if (j["system"].contains("model")) j["system"]["model"] = kConfigs + j["system"]["model"].get<std::string>();
  return j;
}

class KnobSizesCli : public test::CliTest {
 protected:
  /// The Panda preset, 50 samples long, with an actuator limit of 1e6 N m on joints 1-6 and 20 N m
  /// on joint 7 (one per joint: the tuned scenario is the base document with element [6] written).
  std::string panda_base() {
    json b = config("panda_joint_output_feedback.json");
    b["simulation"]["t_final"] = 0.05;
    std::vector<double> limit(7, 1e6);
    limit[6] = 20.0;  // a tune starts from the base's value, which must lie in [min, max]
    b["actuator"] = {{"limit", limit}};
    return write_scenario(b, "base.json");
  }
};

TEST_F(KnobSizesCli, APandaSweepOverItsSeventhLimitClampsTheSeventhTorque) {
  panda_base();
  test::write_text(path("sw.json"), R"({"base": "base.json", "grid": {"actuator.limit[6]": [1e-9, 1e6]}})");
  const auto r = test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --csv " + path("sw.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = test::read_csv_rows(test::read_text(path("sw.csv")), 1);  // after the `# ofc ...` line
  ASSERT_EQ(rows.size(), 2u);
  // `saturated` is the fraction of the 51 samples (t = 0 .. 0.05 s, T = 1 ms) with a channel
  // clamped (docs/reference/outputs.md): a 1e-9 N m limit clamps the seventh torque at every
  // sample after the first (the sensor's noise, ~1e-6 rad through K_p and the observer, moves
  // it by far more; at t = 0 the exact start may leave it below), a 1e6 N m limit no torque of
  // the Panda ever reaches.
  EXPECT_GE(std::stod(rows[0].at("saturated")), 50.0 / 51.0 - 1e-15) << r.output;
  EXPECT_EQ(std::stod(rows[1].at("saturated")), 0.0) << r.output;
  EXPECT_EQ(rows[0].at("status"), "ok");
}

TEST_F(KnobSizesCli, APandaTuneOverItsSeventhLimitWritesItBackAsTheSeventhOfSeven) {
  panda_base();
  test::write_text(path("tune.json"), R"({"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 3,
    "parameters": {"actuator.limit[6]": {"min": 5, "max": 50}},
    "objective": {"weights": {"rms_pos": 1}}, "seeds": [1]})");
  const auto r = test::run_ofc("tune " + path("tune.json") + " -q --jobs 1 --out " + path("tuned.json") + " --evaluations " +
                               path("ev.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const json tuned = read_json("tuned.json");
  const json limit = tuned.at("actuator").at("limit");
  ASSERT_EQ(limit.size(), 7u) << limit;
  for (int j = 0; j < 6; ++j) EXPECT_EQ(limit[j].get<double>(), 1e6) << j;
  EXPECT_GE(limit[6].get<double>(), 5.0);
  EXPECT_LE(limit[6].get<double>(), 50.0);
}

TEST_F(KnobSizesCli, AnIndexPastTheActuatorChannelsExitsTwoNamingIt) {
  json ur5e = config("manipulator_output_feedback.json");
  ur5e["system"]["model"] = kConfigs + "robots/ur5e.urdf";
  const std::vector<std::pair<json, int>> bases{{test::spacecraft_scenario(), 3},
                                                {config("formation_two_spacecraft.json"), 12},
                                                {config("manipulator_output_feedback.json"), 6},
                                                {ur5e, 6},
                                                {config("panda_joint_output_feedback.json"), 7}};
  for (const auto& [base, channels] : bases) {
    write_scenario(base, "base.json");
    const std::string knob = "actuator.limit[" + std::to_string(channels + 5) + "]";
    test::write_text(path("sw.json"), json{{"base", "base.json"}, {"grid", {{knob, {1.0}}}}}.dump());
    const auto r = test::run_ofc("sweep " + path("sw.json") + " --jobs 1 -q --csv " + path("sw.csv"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(knob), std::string::npos) << r.output;
    const std::string expected = "expected an index below " + std::to_string(channels) + " (" + std::to_string(channels) +
                                 " actuator channels), got " + std::to_string(channels + 5);
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  }
}

TEST_F(KnobSizesCli, AMisspeltMarginsStressExitsTwoNamingTheAllowedOnes) {
  const std::string sc = write_scenario(test::spacecraft_scenario(0.2));
  const auto r = test::run_ofc("margins " + sc + " --stress perod --csv " + path("m.csv") + " --json " + path("m.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--stress"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("perod"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("model_scale, noise_power, bits, period, friction, delay, limit"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(path("m.csv")).good());  // nothing written
  const auto dir = test::run_ofc("margins " + sc + " --stress period/sideways --csv " + path("m.csv"));
  EXPECT_EQ(dir.status, 2) << dir.output;
  EXPECT_NE(dir.output.find("(optionally"), std::string::npos) << dir.output;  // the message names both directions, up and down
  EXPECT_NE(dir.output.find("up or"), std::string::npos) << dir.output;
  // A stress that does not apply to this scenario (no arm friction) is refused as well.
  const auto na = test::run_ofc("margins " + sc + " --stress friction --csv " + path("m.csv") + " --json " + path("m.json"));
  EXPECT_EQ(na.status, 2) << na.output;
  EXPECT_NE(na.output.find("not applicable"), std::string::npos) << na.output;
}

TEST_F(KnobSizesCli, MarginsStressSelectsThatStressAlone) {
  const std::string sc = write_scenario(test::spacecraft_scenario(0.3));
  const auto r = test::run_ofc("margins " + sc + " --stress period --seeds 1 --max-factor 2 --resolution 0.5 --csv " +
                               path("m.csv") + " --json " + path("m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = test::read_csv_rows(test::read_text(path("m.csv")));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("stress"), "period");
  EXPECT_EQ(rows[0].at("direction"), "up");
}

}  // namespace
}  // namespace ofc::cli
