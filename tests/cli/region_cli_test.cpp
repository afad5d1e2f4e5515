// `ofc region` and `ofc margins` as a user runs them: files written with their columns, exit
// statuses (0 done, 1 nothing converges / the nominal run fails, 2 bad input), --jobs invariance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using RegionCli = test::CliTest;

/// The paper's spacecraft with a short run: a few milliseconds per simulation.
TEST_F(RegionCli, WritesCsvJsonAndSliceAndIsTheSameForAnyJobs) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const std::string common = "region " + s + " --directions 3 --resolution 0.2 --slice-directions 4 -q";
  const auto one = test::run_ofc(common + " --jobs 1 --csv " + path("r1.csv") + " --json " + path("r1.json") + " --slice-csv " +
                                 path("s1.csv"));
  ASSERT_EQ(one.status, 0) << one.output;
  const auto two = test::run_ofc(common + " --jobs 2 --csv " + path("r2.csv") + " --json " + path("r2.json") + " --slice-csv " +
                                 path("s2.csv"));
  ASSERT_EQ(two.status, 0) << two.output;
  EXPECT_EQ(test::read_text(path("r1.csv")), test::read_text(path("r2.csv")));
  EXPECT_EQ(test::read_text(path("s1.csv")), test::read_text(path("s2.csv")));
  const std::string csv = test::read_text(path("r1.csv"));
  EXPECT_EQ(csv.rfind("direction,radius,capped,reason,d_1,", 0), 0u) << csv;
  EXPECT_NE(csv.find(",d_12\n"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(test::read_text(path("s1.csv")).rfind("angle,radius,x,y\n", 0), 0u);
  const json j = read_json("r1.json");
  for (const char* k : {"ofc_version", "scenario", "name", "directions", "seed", "tolerance", "resolution", "max_scale",
                        "theorem_radius", "rho", "min", "median", "max", "slice"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["directions"], 3);
  EXPECT_EQ(j["seed"], 1);                                   // the scenario's sensor.seed
  EXPECT_EQ(j["slice"]["components"], json::array({4, 1}));  // e_d[1], sigma_d[1] (p = 3)
  EXPECT_EQ(j["slice"]["csv"], "s1.csv");
  // Theorem 1 holds for the paper spacecraft (rho_max = sqrt(5)/3, `check`): a finite radius.
  EXPECT_NEAR(j["rho"].get<double>(), std::sqrt(5.0) / 3, 1e-9);
  EXPECT_GT(j["theorem_radius"].get<double>(), 0.0);
  EXPECT_LE(j["min"].get<double>(), j["median"].get<double>());
  EXPECT_LE(j["median"].get<double>(), j["max"].get<double>());
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

/// The last row of a simulate CSV as name -> value.
std::map<std::string, double> last_row(const std::string& csv) {
  std::istringstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::map<std::string, double> row;
  std::istringstream h(header), v(last);
  std::string name, value;
  while (std::getline(h, name, ',') && std::getline(v, value, ',')) row[name] = std::stod(value);
  return row;
}

TEST_F(RegionCli, SliceRadiusConvergesInASeparateSimulateAndTheNextScaleDoesNot) {
  // The slice (sigma_d[1], e_d[1]) at angle 0 is a pure body-rate error sigma_d[1] = s with
  // e_d = e_e = 0: by (28)-(29) the plant starts at v = v_d - s e_1 = -s e_1 (v_d(0) = 0 on
  // the quintic) and the observer at v_e = v, which a scenario file can state
  // (initial.velocity, controller.initial_velocity_estimate). So `ofc simulate` runs the same
  // initial state independently of `region`'s own map: it must converge at the radius and not
  // at radius x (1 + resolution).
  const json base = test::spacecraft_scenario(2.5);
  const auto r = test::run_ofc("region " + write_scenario(base) + " --directions 1 --slice 1,4 --slice-directions 4 " +
                               "--max-scale 1000 --resolution 0.1 -q --csv " + path("r.csv") + " --json " + path("r.json") +
                               " --slice-csv " + path("s.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string slice = test::read_text(path("s.csv"));
  std::istringstream in(slice);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);  // angle 0
  ASSERT_EQ(line.rfind("0,", 0), 0u) << slice;
  const double radius = std::stod(line.substr(2, line.find(',', 2) - 2));
  ASSERT_GT(radius, 1.0);           // far beyond Theorem 1's 0.00714
  ASSERT_LT(radius, 1000.0 / 1.1);  // not capped, so the next scale up was seen to fail
  auto converges = [&](double s, const std::string& name) {
    json j = base;
    j["initial"]["velocity"] = json::array({json::array({-s, 0.0, 0.0})});
    j["controller"]["initial_velocity_estimate"] = {-s, 0.0, 0.0};
    const auto run = test::run_ofc("simulate " + write_scenario(j, name + ".json") + " -q --csv " + path(name + ".csv") +
                                   " --metrics " + path(name + ".m.json"));
    if (run.status != 0) return false;
    const json m = read_json(name + ".m.json");
    const auto last = last_row(test::read_text(path(name + ".csv")));
    const double e_e =
        std::sqrt(last.at("ee_1") * last.at("ee_1") + last.at("ee_2") * last.at("ee_2") + last.at("ee_3") * last.at("ee_3"));
    return m["status"] == "ok" && m["final_att"].get<double>() < 0.01 && e_e < 0.01;
  };
  EXPECT_TRUE(converges(radius, "at"));
  EXPECT_FALSE(converges(radius * 1.1, "above"));
}

TEST_F(RegionCli, BadInputIsExitTwoAndNothingIsWritten) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const std::string out = " --csv " + path("r.csv") + " --json " + path("r.json") + " --slice-csv " + path("s.csv");
  for (const char* slice : {"1", "0,2", "1,13", "3,3", "a,b", "1,2,3"}) {
    const auto r = test::run_ofc("region " + s + " --directions 1 --slice " + slice + out);
    EXPECT_EQ(r.status, 2) << slice << ": " << r.output;
    EXPECT_NE(r.output.find("--slice"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("expected two component indices"), std::string::npos) << r.output;
  }
  EXPECT_EQ(test::run_ofc("region " + s + " --directions 0" + out).status, 2);
  EXPECT_EQ(test::run_ofc("region " + s + " --tolerance -1" + out).status, 2);
  EXPECT_EQ(test::run_ofc("region " + path("missing.json") + out).status, 2);
  auto passivity = test::spacecraft_scenario(2.5);
  passivity["controller"] = {{"type", "passivity"}, {"Kp", 1600}, {"Kv", 35}, {"Lambda_d", 0.01}, {"velocity", "true"}};
  const auto p = test::run_ofc("region " + write_scenario(passivity, "p.json") + " --directions 1" + out);
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("controller.type"), std::string::npos) << p.output;
  EXPECT_FALSE(fs::exists(path("r.csv")));
  EXPECT_FALSE(fs::exists(path("r.json")));
}

TEST_F(RegionCli, NothingConvergingAtTheSmallestScaleIsExitOne) {
  // A tolerance far below what the noisy 12-bit sensor leaves at t_final: no scale converges.
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const auto r = test::run_ofc("region " + s + " --directions 2 --tolerance 1e-9 --slice-directions 0 --csv " + path("r.csv") +
                               " --json " + path("r.json"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(test::read_text(path("r.csv")).find("at min_scale"), std::string::npos);
  EXPECT_TRUE(read_json("r.json")["slice"].is_null());
}

TEST_F(RegionCli, MarginsWritesTheTableCurvesAndJsonTheSameForAnyJobs) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const std::string common = "margins " + s + " --seeds 2 --resolution 0.2 --max-factor 4";
  const auto one = test::run_ofc(common + " --jobs 1 --csv " + path("m1.csv") + " --json " + path("m1.json"));
  ASSERT_EQ(one.status, 0) << one.output;
  const auto two = test::run_ofc(common + " --jobs 2 --csv " + path("m2.csv") + " --json " + path("m2.json"));
  ASSERT_EQ(two.status, 0) << two.output;
  EXPECT_EQ(test::read_text(path("m1.csv")), test::read_text(path("m2.csv")));
  EXPECT_EQ(test::read_text(path("m1_curves.csv")), test::read_text(path("m2_curves.csv")));
  const std::string table = test::read_text(path("m1.csv"));
  EXPECT_EQ(table.rfind("stress,direction,nominal,limit,bound_hit,binding_metric,reason,resolution\n", 0), 0u);
  for (const char* row : {"model_scale,down,", "model_scale,up,", "noise_power,up,", "bits,down,12,", "period,up,0.005,",
                          "delay,up,0,", "limit,down,1,", "gain,down,1,", "gain,up,1,"})
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  EXPECT_EQ(test::read_text(path("m1_curves.csv")).rfind("stress,value,seed,status,rms_pos,rms_att,chatter,meets_bound\n", 0),
            0u);
  const json j = read_json("m1.json");
  EXPECT_EQ(j["table"].size(), 9u);  // the seven stresses above and the actuator gain down and up
  EXPECT_TRUE(j["spectral_radius_period_limit"].is_object());
  // The delay limit's value is checked against the hand-built delayed map in margins_test; here
  // that it is written: between T and 2 T for the paper's gains (1.64 T, docs/studies/actuators.md).
  ASSERT_TRUE(j["spectral_radius_delay_limit"].is_object());
  EXPECT_GT(j["spectral_radius_delay_limit"]["delay"].get<double>(), 0.005);
  EXPECT_LT(j["spectral_radius_delay_limit"]["delay"].get<double>(), 0.010);
  EXPECT_NEAR(j["spectral_radius_period_limit"]["period"].get<double>(), 0.01757, 0.0002);  // README "Sampling period"
  EXPECT_EQ(j["nominal"]["status"], "ok");
}

TEST_F(RegionCli, MarginsBadInputIsTwoAndAFailingNominalRunIsOne) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const std::string out = " --csv " + path("m.csv") + " --json " + path("m.json");
  EXPECT_EQ(test::run_ofc("margins " + s + " --rms-factor -2" + out).status, 2);
  EXPECT_EQ(test::run_ofc("margins " + s + " --seeds 0" + out).status, 2);
  EXPECT_EQ(test::run_ofc("margins " + path("missing.json") + out).status, 2);
  // Gains far beyond what 5 ms sampling supports (simulate_cli_test): the nominal run diverges.
  auto j = test::spacecraft_scenario(2.5);
  j["controller"]["Kv"] = 10000;
  j["controller"]["Kp"] = 1e6;
  j["simulation"]["t_final"] = 30.0;
  const auto r = test::run_ofc("margins " + write_scenario(j, "d.json") + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("the nominal run fails"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("m.csv")));
}

}  // namespace
}  // namespace ofc::cli
