// The paper's headline comparisons (Sec. IV), on short seeded runs of the shipped configs with the
// paper's sensors: the output-feedback law (22)+(24) against the passivity baselines (docs/model.md
// §2.2).
//   Spacecraft: the filtered baseline chatters more than output feedback (the paper's claim) and
//   tracks comparably.
//   Arm: the differenced baseline's torques chatter about 20 times more; it tracks better, the
//   output feedback's rms_pos about twice the baseline's (the friction the controller does not
//   know sets both errors).
// The bands are the claims with room for seed-to-seed spread and for the shorter runs, wide enough
// to pass on any correct build and narrow enough that losing the effect (a ratio near 1, or the
// baseline's chatter source removed) fails; each is justified beside it.
#include <gtest/gtest.h>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

class HeadlineCli : public test::CliTest {
 protected:
  /// Mean metrics of a shipped config over `seeds`, with t_final overridden.
  json mean_metrics(const std::string& config, double t_final, int seeds) {
    json sc = json::parse(test::read_text(std::string(OFC_SOURCE_DIR) + "/configs/" + config + ".json"));
    sc["simulation"]["t_final"] = t_final;
    if (sc["system"].contains("model"))
      sc["system"]["model"] = std::string(OFC_SOURCE_DIR) + "/configs/" + sc["system"]["model"].get<std::string>();
    json mean = {{"rms_pos", 0.0}, {"rms_att", 0.0}, {"chatter", 0.0}};
    for (int seed = 1; seed <= seeds; ++seed) {
      sc["sensor"]["seed"] = seed;
      const std::string name = config + "_" + std::to_string(seed);
      const auto r = test::run_ofc("simulate " + write_scenario(sc, name + ".json") + " -q --csv " + path(name + ".csv") +
                                   " --metrics " + path(name + ".m.json"));
      EXPECT_EQ(r.status, 0) << r.output;
      const json m = read_json(name + ".m.json");
      EXPECT_EQ(m["status"], "ok");
      for (auto& [k, v] : mean.items())
        if (m.contains(k)) v = v.get<double>() + m[k].get<double>() / seeds;
    }
    return mean;
  }
};

TEST_F(HeadlineCli, SpacecraftFilteredBaselineChattersMoreAndTracksComparably) {
  // The full 3 s of Sec. IV.A (a run is milliseconds), seeds 1-2 of the paper's 12-bit + noise sensor.
  const json of = mean_metrics("spacecraft_output_feedback", 3.0, 2);
  const json pf = mean_metrics("spacecraft_passivity_filter", 3.0, 2);
  const double chatter = pf["chatter"].get<double>() / of["chatter"].get<double>();
  const double tracking = pf["rms_att"].get<double>() / of["rms_att"].get<double>();
  // The claim is a ratio > 1. Per quantiser level crossing (q = 2/4096 per quaternion component)
  // (22) moves u by at most k_p q / 2 = 0.4 N m, the baseline adds K_v times a differentiated step,
  // 2.3 N m (README, the paper's comparison): between 1 and ~6 times more; 1.5 is the floor.
  EXPECT_GT(chatter, 1.5) << "filtered baseline " << pf.dump() << ", output feedback " << of.dump();
  EXPECT_LT(chatter, 6.0);
  // "Comparable" tracking: both laws have the same K_p, K_v, Lambda_d on the same motion; the
  // error is set by the 40 % model error, not by the velocity source: within 30 %.
  EXPECT_GT(tracking, 0.7);
  EXPECT_LT(tracking, 1.3);
}

TEST_F(HeadlineCli, ArmDifferencedBaselineChattersTwentyTimesMoreAndTracksTwiceBetter) {
  // The full 22 s of Sec. IV.B at 1 kHz (under a second a run), seeds 1-2 of the 16-bit + noise encoders.
  const json of = mean_metrics("manipulator_output_feedback", 22.0, 2);
  const json pd = mean_metrics("manipulator_passivity_difference", 22.0, 2);
  const double chatter = pd["chatter"].get<double>() / of["chatter"].get<double>();
  const double tracking = of["rms_pos"].get<double>() / pd["rms_pos"].get<double>();
  // K_v = 300 on a differenced 16-bit step (0.096 rad/s per count over 1 ms) against the observer's
  // filtered estimate: a ratio of order 20 (the paper's); a factor 2 either way is the band.
  EXPECT_GT(chatter, 10.0) << "differenced baseline " << pd.dump() << ", output feedback " << of.dump();
  EXPECT_LT(chatter, 40.0);
  // The baseline tracks better ("slightly better" in the paper, twice here): the output feedback's
  // rms_pos is between 1.3 and 3 times the baseline's.
  EXPECT_GT(tracking, 1.3);
  EXPECT_LT(tracking, 3.0);
}

}  // namespace
}  // namespace ofc::cli
