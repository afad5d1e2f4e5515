// `ofc region` radii that the bisection actually found (not capped at max_scale or |eps~| = 1):
// the same bytes for 1, 2 and 3 threads; --seed, --min-scale and --t-final do what docs/cli.md
// says; on the arm, the configuration-space reasons (joint limit, singularity) name a joint
// outside the robot file's limits.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "io/sweep_csv.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;

/// Rows of the per-direction CSV: radius, capped, reason, and the direction.
struct Radius {
  double radius;
  bool capped;
  std::string reason;
  std::vector<double> d;
};
std::vector<Radius> read_radii(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<Radius> out;
  while (std::getline(in, line)) {
    const auto f = io::split_csv_line(line);
    Radius r{std::stod(f[1]), f[2] == "1", f[3], {}};
    for (std::size_t k = 4; k < f.size(); ++k) r.d.push_back(std::stod(f[k]));
    out.push_back(r);
  }
  return out;
}

using RegionRadiiCli = test::CliTest;

/// The paper's spacecraft with an exact sensor and 0.5 s runs under a 1e-3 tolerance: every
/// direction stops converging at a scale of a few 1e-2, far below |eps~| = 1 (with 1 s runs and
/// the default tolerance 1e-2 most directions converge up to that cap).
json short_exact_spacecraft() {
  json j = test::spacecraft_scenario();
  j.erase("sensor");
  j["simulation"]["t_final"] = 0.5;
  return j;
}

TEST_F(RegionRadiiCli, BisectedRadiiAreTheSameForOneTwoAndThreeThreads) {
  const std::string s = write_scenario(short_exact_spacecraft());
  std::string first;
  for (int jobs : {1, 2, 3}) {
    const std::string csv = path("r" + std::to_string(jobs) + ".csv");
    const auto r =
        test::run_ofc("region " + s + " --directions 5 --tolerance 1e-3 --resolution 0.02 --slice-directions 0 -q --jobs " +
                      std::to_string(jobs) + " --csv " + csv + " --json " + path("r.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string text = test::read_text(csv);
    if (jobs == 1) {
      first = text;
      const auto radii = read_radii(text);
      ASSERT_EQ(radii.size(), 5u);
      for (const auto& x : radii) {
        ASSERT_FALSE(x.capped) << x.reason;  // else the comparison is of the cap, not of the search
        EXPECT_GT(x.radius, 1e-3) << x.reason;
        EXPECT_NE(x.reason.find(">= tolerance"), std::string::npos) << x.reason;
      }
      EXPECT_EQ(read_json("r.json")["capped"], 0);
    } else {
      EXPECT_EQ(text, first) << jobs << " threads";
    }
  }
}

TEST_F(RegionRadiiCli, SeedMinScaleAndTFinalOptions) {
  json sc = short_exact_spacecraft();
  sc["sensor"] = {{"seed", 7}};  // an exact sensor whose seed the directions default to
  const std::string s = write_scenario(sc);
  const std::string common = " --directions 2 --tolerance 1e-3 --resolution 0.2 --slice-directions 0 -q --jobs 2";
  ASSERT_EQ(test::run_ofc("region " + s + common + " --csv " + path("a.csv") + " --json " + path("a.json")).status, 0);
  ASSERT_EQ(test::run_ofc("region " + s + common + " --seed 7 --csv " + path("b.csv") + " --json " + path("b.json")).status, 0);
  ASSERT_EQ(test::run_ofc("region " + s + common + " --seed 8 --csv " + path("c.csv") + " --json " + path("c.json")).status, 0);
  EXPECT_EQ(read_json("a.json")["seed"], 7);
  EXPECT_EQ(read_json("c.json")["seed"], 8);
  EXPECT_EQ(test::read_text(path("a.csv")), test::read_text(path("b.csv")));
  const auto a = read_radii(test::read_text(path("a.csv"))), c = read_radii(test::read_text(path("c.csv")));
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NE(a[0].d, c[0].d) << "another seed, the same directions";
  for (const auto& x : a) {
    double n = 0;
    for (double v : x.d) n += v * v;
    EXPECT_NEAR(n, 1.0, 1e-12);  // unit directions in R^12
    EXPECT_EQ(x.d.size(), 12u);
  }

  // --min-scale above every radius: nothing converges at it, radius 0 and the reason names it.
  const auto m = test::run_ofc("region " + s + common + " --min-scale 0.5 --csv " + path("m.csv") + " --json " + path("m.json"));
  EXPECT_EQ(m.status, 1) << m.output;
  for (const auto& x : read_radii(test::read_text(path("m.csv")))) {
    EXPECT_EQ(x.radius, 0.0);
    EXPECT_EQ(x.reason.rfind("at min_scale 0.5: ", 0), 0u) << x.reason;
  }
  EXPECT_EQ(read_json("m.json")["min_scale"], 0.5);

  // --t-final 0.8 is the scenario with t_final 0.8: the same radii; and a longer run converges
  // from farther (the error decays with time), so every radius grows.
  ASSERT_EQ(test::run_ofc("region " + s + common + " --t-final 0.8 --csv " + path("t.csv") + " --json " + path("t.json")).status,
            0);
  json longer = sc;
  longer["simulation"]["t_final"] = 0.8;
  ASSERT_EQ(test::run_ofc("region " + write_scenario(longer, "l.json") + common + " --csv " + path("l.csv") + " --json " +
                          path("l.json"))
                .status,
            0);
  EXPECT_EQ(test::read_text(path("t.csv")), test::read_text(path("l.csv")));
  EXPECT_EQ(read_json("t.json")["t_final"], 0.8);
  const auto t = read_radii(test::read_text(path("t.csv")));
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_GT(t[k].radius, a[k].radius) << "direction " << k + 1;
}

TEST_F(RegionRadiiCli, ArmRadiiStopAtAJointLimitOrASingularityOfTheRobotFile) {
  // Runs of 3 ms under a tolerance of 100 m / rad: every run that starts "converges", so only the
  // configuration space bounds the radii: a joint outside the robot file's limits (read here), a
  // pose the inverse kinematics cannot reach (singular), or |eps~| = 1 (the cap).
  json sc = json::parse(test::read_text(std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json"));
  sc["system"]["model"] = std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json";
  const json robot = json::parse(test::read_text(sc["system"]["model"].get<std::string>()));
  const auto lower = robot["joint_limits"]["lower"], upper = robot["joint_limits"]["upper"];
  const auto r = test::run_ofc("region " + write_scenario(sc) + " --directions 8 --seed 1 --tolerance 100 --t-final 0.003 " +
                               "--resolution 0.05 --max-scale 100 --slice-directions 0 -q --jobs 2 --csv " + path("r.csv") +
                               " --json " + path("r.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::regex joint(R"(joint limit at t=0: q_(\d) = ([-0-9.e+]+) rad outside \[([-0-9.e+]+); ([-0-9.e+]+)\])");
  int limits = 0;
  for (const auto& x : read_radii(test::read_text(path("r.csv")))) {
    SCOPED_TRACE(x.reason);
    if (x.capped) {
      EXPECT_EQ(x.reason, "configuration space: |eps~| = 1 (rotation of pi)");
      continue;
    }
    std::smatch m;
    if (std::regex_search(x.reason, m, joint)) {
      ++limits;
      const int j = std::stoi(m[1]) - 1;
      const double q = std::stod(m[2]), lo = lower[j].get<double>(), hi = upper[j].get<double>();
      EXPECT_TRUE(q < lo || q > hi) << "q_" << j + 1 << " = " << q << " is inside the file's [" << lo << ", " << hi << "]";
      EXPECT_NEAR(std::stod(m[3]), lo, 1e-3);  // the interval printed to 4 digits is the file's
      EXPECT_NEAR(std::stod(m[4]), hi, 1e-3);
    } else {
      EXPECT_TRUE(x.reason.find("singularity at t=0") != std::string::npos ||
                  x.reason.find("(unreachable or singular pose)") != std::string::npos);
    }
  }
  EXPECT_GT(limits, 0);
}

}  // namespace
}  // namespace ofc::cli
