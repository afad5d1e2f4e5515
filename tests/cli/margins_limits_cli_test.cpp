// `ofc margins`' limits judged independently of its search: for every stress of the table, a
// separate `ofc simulate` of a scenario file the test writes itself (the stress applied by editing
// the JSON: controller_model inertia, sensor.noise_power, sensor.bits, sampling.period, the arm's
// friction, actuator.delay, actuator.limit = f x the largest |command| read from the nominal run's
// CSV, actuator.gain; the arm's model_scale is left out) must meet the bound at the limit and fail it one step beyond
// (x or / (1 + resolution), one bit fewer, the delay + resolution x T); the bound (status ok, rms within rms_factor x the nominal
// run's) is computed here from a separate nominal `simulate`. Also --rms-factor (the curves' meets_bound column against the bound
// computed here) and --t-final (the same bytes as a scenario file with that t_final).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "io/sweep_csv.hpp"
#include "support/csv_rows.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

class MarginsLimitsCli : public test::CliTest {
 protected:
  struct Run {
    bool ok = false;
    double rms_pos = 0, rms_att = 0;
    bool has_pos = false;
  };
  /// The largest |actuator command component| over the rows of a run's CSV: the tau_ columns of
  /// the arm, else the u_ columns (the scenarios here log every control sample, so this is the
  /// metric max_command).
  double max_command(const std::string& name) {
    const auto rows = test::read_csv_rows(test::read_text(path(name + ".csv")));
    const std::string prefix = rows.at(0).count("tau_1") ? "tau_" : "u_";
    double m = 0;
    for (const auto& r : rows)
      for (const auto& [k, v] : r)
        if (k.rfind(prefix, 0) == 0) m = std::max(m, std::abs(std::stod(v)));
    return m;
  }
  Run simulate(const json& sc, const std::string& name) {
    const auto r = test::run_ofc("simulate " + write_scenario(sc, name + ".json") + " -q --csv " + path(name + ".csv") +
                                 " --metrics " + path(name + ".m.json"));
    Run out;
    if (r.status == 2) ADD_FAILURE() << name << ": " << r.output;
    const json m = read_json(name + ".m.json");
    out.ok = m["status"] == "ok";
    out.rms_att = m["rms_att"];
    out.has_pos = m.contains("rms_pos");
    if (out.has_pos) out.rms_pos = m["rms_pos"];
    return out;
  }
  /// The scenario with one stress at `value`, written into the JSON here.
  /// `command_max`: the nominal run's largest |command| (the limit stress is a fraction of it).
  static json stressed(json sc, const std::string& stress, double value, double command_max = 0) {
    if (stress == "model_scale") {
      if (sc.contains("controller_model")) {
        for (auto& x : sc["controller_model"]["inertia"]) x = x.get<double>() * value;
      } else {
        ADD_FAILURE() << "model_scale needs an explicit controller_model in the test's scenario";
      }
    } else if (stress == "noise_power") {
      sc["sensor"]["noise_power"] = value;
    } else if (stress == "bits") {
      sc["sensor"]["bits"] = std::lround(value);
    } else if (stress == "period") {
      sc["sampling"]["period"] = value;
    } else if (stress == "friction") {
      // The plant's joint friction (the robot file's unless the scenario gives its own) times value.
      const json robot = json::parse(test::read_text(sc["system"]["model"].get<std::string>()));
      json f = sc["system"].contains("friction") ? sc["system"]["friction"] : robot["friction"];
      for (const char* k : {"Fv", "Fc", "Fs"})
        for (auto& x : f[k]) x = x.get<double>() * value;
      sc["system"]["friction"] = {{"Fv", f["Fv"]}, {"Fc", f["Fc"]}, {"Fs", f["Fs"]}};
    } else if (stress == "delay") {
      sc["actuator"]["delay"] = value;
    } else if (stress == "limit") {
      sc["actuator"]["limit"] = value * command_max;
    } else if (stress == "gain") {
      sc["actuator"]["gain"] = value;
    } else {
      ADD_FAILURE() << "unknown stress " << stress;
    }
    return sc;
  }
};

TEST_F(MarginsLimitsCli, EachLimitMeetsTheBoundInASeparateRunAndTheNextStepDoesNot) {
  json sc = test::spacecraft_scenario();
  sc["simulation"]["t_final"] = 2.5;
  const double factor = 2.0, res = 0.1;
  const auto r =
      test::run_ofc("margins " + write_scenario(sc, "s.json") + " --seeds 1 --resolution 0.1 --max-factor 8 --jobs 2 --csv " +
                    path("m.csv") + " --json " + path("m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Run nominal = simulate(sc, "nominal");
  ASSERT_TRUE(nominal.ok);
  const double T = 0.005, c_max = max_command("nominal");
  const auto meets = [&](const Run& x) {
    return x.ok && x.rms_att <= factor * nominal.rms_att && (!x.has_pos || x.rms_pos <= factor * nominal.rms_pos);
  };
  const auto table = test::read_csv_rows(test::read_text(path("m.csv")));
  ASSERT_EQ(table.size(), 9u);  // model_scale down and up, noise_power, bits, period, delay, limit, gain down and up
  int bound_hits = 0;
  for (const auto& row : table) {
    const std::string stress = row.at("stress"), dir = row.at("direction");
    SCOPED_TRACE(stress + "/" + dir + ": limit " + row.at("limit") + ", " + row.at("reason"));
    const double limit = std::stod(row.at("limit"));
    const std::string tag = stress + "_" + dir;
    EXPECT_TRUE(meets(simulate(stressed(sc, stress, limit, c_max), tag + "_at"))) << "the limit itself fails the bound";
    if (row.at("bound_hit") == "1") {
      ++bound_hits;
      const double beyond = stress == "bits"    ? limit - 1
                            : stress == "delay" ? limit + res * T
                            : dir == "up"       ? limit * (1 + res)
                                                : limit / (1 + res);
      EXPECT_FALSE(meets(simulate(stressed(sc, stress, beyond, c_max), tag + "_beyond")))
          << "one step beyond still meets the bound";
    } else {
      // Not hit: the far end of the search meets the bound (a factor 8 away; noise x 1e6; the delay + 8 T).
      const double nominal_value = std::stod(row.at("nominal"));
      const double far = stress == "noise_power" ? nominal_value * 1e6
                         : stress == "delay"     ? nominal_value + 8 * T
                         : dir == "up"           ? nominal_value * 8
                                                 : nominal_value / 8;
      EXPECT_DOUBLE_EQ(limit, far);
    }
  }
  EXPECT_GE(bound_hits, 3) << "the spacecraft's bits, period and delay limits are inside the search (docs/studies)";
}

TEST_F(MarginsLimitsCli, ArmLimitsOfNoiseBitsPeriodAndFrictionHoldInSeparateRuns) {
  // The arm of Sec. IV.B, 4 s of its motion: the same judgement for its sensor, sampling and
  // friction stresses (its model_scale would need a scaled robot file; the spacecraft's test
  // covers that stress). The bound here includes rms_pos.
  json sc = json::parse(test::read_text(std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json"));
  sc["system"]["model"] = std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json";
  sc["simulation"]["t_final"] = 4.0;
  const double factor = 2.0, res = 0.2;
  const auto r =
      test::run_ofc("margins " + write_scenario(sc, "arm.json") + " --seeds 1 --resolution 0.2 --max-factor 4 --jobs 2 --csv " +
                    path("m.csv") + " --json " + path("m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Run nominal = simulate(sc, "nominal");
  ASSERT_TRUE(nominal.ok && nominal.has_pos);
  const double T = sc["sampling"]["period"], c_max = max_command("nominal");
  const auto meets = [&](const Run& x) {
    return x.ok && x.rms_att <= factor * nominal.rms_att && x.rms_pos <= factor * nominal.rms_pos;
  };
  int checked = 0, hits = 0;
  for (const auto& row : test::read_csv_rows(test::read_text(path("m.csv")))) {
    const std::string stress = row.at("stress"), dir = row.at("direction");
    if (stress == "model_scale") continue;
    SCOPED_TRACE(stress + "/" + dir + ": limit " + row.at("limit") + ", " + row.at("reason"));
    ++checked;
    const double limit = std::stod(row.at("limit"));
    EXPECT_TRUE(meets(simulate(stressed(sc, stress, limit, c_max), stress + "_at"))) << "the limit itself fails the bound";
    if (row.at("bound_hit") == "1") {
      ++hits;
      const double beyond = stress == "bits"    ? limit - 1
                            : stress == "delay" ? limit + res * T
                            : dir == "up"       ? limit * (1 + res)
                                                : limit / (1 + res);
      EXPECT_FALSE(meets(simulate(stressed(sc, stress, beyond, c_max), stress + "_beyond")))
          << "one step beyond still meets the bound";
    }
  }
  EXPECT_EQ(checked, 8);  // noise_power, bits, period, friction, delay, limit, gain down and up
  EXPECT_GE(hits, 2);     // bits and friction are limited inside the search (period and noise may not be, at x4)
}

TEST_F(MarginsLimitsCli, RmsFactorIsTheBoundOfEveryCurvePointAndTFinalOverridesTheScenario) {
  json sc = test::spacecraft_scenario();
  sc["simulation"]["t_final"] = 2.5;
  const std::string s = write_scenario(sc, "s.json");
  const std::string common = " --seeds 1 --resolution 0.3 --max-factor 4 --jobs 2";
  auto r = test::run_ofc("margins " + s + common + " --rms-factor 1.3 --t-final 1.5 --csv " + path("a.csv") + " --json " +
                         path("a.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  // --t-final 1.5 is the scenario with t_final 1.5: the same table and curves.
  json shorter = sc;
  shorter["simulation"]["t_final"] = 1.5;
  r = test::run_ofc("margins " + write_scenario(shorter, "s15.json") + common + " --rms-factor 1.3 --csv " + path("b.csv") +
                    " --json " + path("b.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::read_text(path("a.csv")), test::read_text(path("b.csv")));
  EXPECT_EQ(test::read_text(path("a_curves.csv")), test::read_text(path("b_curves.csv")));
  EXPECT_EQ(read_json("a.json")["t_final"], 1.5);
  EXPECT_EQ(read_json("a.json")["rms_factor"], 1.3);
  // Every point of the curves meets the bound exactly when its status is ok and its rms_att is
  // within 1.3 x the nominal's, the nominal from a separate simulate of the 1.5 s scenario.
  const Run nominal = simulate(shorter, "nominal");
  int met = 0, missed = 0;
  for (const auto& p : test::read_csv_rows(test::read_text(path("a_curves.csv")))) {
    const bool want = p.at("status") == "ok" && std::stod(p.at("rms_att")) <= 1.3 * nominal.rms_att;
    EXPECT_EQ(p.at("meets_bound"), want ? "1" : "0")
        << p.at("stress") << " at " << p.at("value") << ": rms_att " << p.at("rms_att");
    (want ? met : missed)++;
  }
  EXPECT_GT(met, 0);
  EXPECT_GT(missed, 0);
}

}  // namespace
}  // namespace ofc::cli
