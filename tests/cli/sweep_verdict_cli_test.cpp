// Theorem 1's verdict in the sweep CSV (columns rho_max and binding), exactly: for each gain set of
// a list sweep the largest rho with (B11)-(B14) is computed here in closed form from the gains and
// the model bounds M_M, C_M, v_dM (which `ofc check --json` reports; the bounds are another
// function's, tested in tests/stability/bounds_test.cpp), and compared within 1e-9 (the code
// bisects to 1e-12). `sweep --check`'s spectral_radius column equals `ofc check`'s for the same
// gains, and `--predict`'s columns `ofc check`'s predicted.end for the same gains.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "io/sweep_csv.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "support/theorem_one.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;
using test::by_hand;
using test::Gains;
using test::Verdict;

class SweepVerdictCli : public test::CliTest {
 protected:
  /// `ofc check --json` of the base with controller.`gain` = value (the scenario of one sweep
  /// row, written by hand), into `out`.
  void check_row(const json& base, const char* gain, double value, json& out) {
    json sc = base;
    sc["controller"][gain] = value;
    const std::string name = std::string(gain) + std::to_string(static_cast<int>(value));
    const auto chk = test::run_ofc("check " + write_scenario(sc, name + ".json") + " --json " + path(name + ".out.json"));
    ASSERT_NE(chk.status, 2) << chk.output;
    out = read_json(name + ".out.json");
  }
};

TEST_F(SweepVerdictCli, RhoMaxAndBindingAreTheoremOnesVerdictComputedByHand) {
  json base = test::spacecraft_scenario();
  base["simulation"]["t_final"] = 0.3;  // the verdict does not depend on the run; short runs
  const std::string base_file = write_scenario(base, "base.json");
  const auto chk = test::run_ofc("check " + base_file + " --json " + path("c.json"));
  ASSERT_NE(chk.status, 2) << chk.output;
  const json b = read_json("c.json")["bounds"];
  const double M_M = b["M_M"], C_M = b["C_M"], v_dM = b["v_dM"];
  ASSERT_GT(C_M, 0.0);
  ASSERT_GT(v_dM, 0.0);

  // The paper's gains and variations chosen so that each of the four inequalities binds once,
  // and two where none holds at any rho.
  const std::vector<Gains> sets = {
      {1600, 35, 2400, 120, 0.01},  // the paper's
      {1600, 35, 4800, 120, 0.01},  // Lp doubled: (B13) relaxes
      {1600, 2, 4800, 400, 0.01},   // Kv small: (B12)
      {0.75, 35, 2400, 120, 1.0},   // Lambda_d = 1, Kp < 1: (B11)
      {1600, 35, 4800, 60, 0.01},   // Lv / 2 < Kv: (B14) fails at rho -> 0+
      {1600, 35, 1000, 120, 0.01},  // k_p > l_p: (B13) fails at rho -> 0+
  };
  json list = json::array();
  for (const auto& g : sets)
    list.push_back({{"controller.Kp", g.Kp},
                    {"controller.Kv", g.Kv},
                    {"controller.Lp", g.Lp},
                    {"controller.Lv", g.Lv},
                    {"controller.Lambda_d", g.Lambda_d}});
  test::write_text(path("sweep.json"), json({{"base", "base.json"}, {"list", list}}).dump(2));
  const auto r = test::run_ofc("sweep " + path("sweep.json") + " -q --jobs 2 --csv " + path("v.csv"));
  ASSERT_EQ(r.status, 0) << r.output;

  std::istringstream in(test::read_text(path("v.csv")));
  std::string line;
  std::getline(in, line);  // provenance
  std::getline(in, line);
  const auto cols = io::split_csv_line(line);
  const auto at = [&](const char* name) { return std::find(cols.begin(), cols.end(), name) - cols.begin(); };
  const auto rho_col = at("rho_max"), binding_col = at("binding");
  ASSERT_LT(binding_col, static_cast<long>(cols.size()));
  std::array<int, 4> seen{};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    ASSERT_TRUE(std::getline(in, line));
    const auto f = io::split_csv_line(line);
    const Verdict want = by_hand(sets[k], M_M, C_M, v_dM);
    SCOPED_TRACE("gain set " + std::to_string(k) + ": " + line);
    EXPECT_EQ(f[binding_col], "(B1" + std::to_string(want.binding + 1) + ")");
    if (want.exists) {
      ASSERT_FALSE(f[rho_col].empty());
      EXPECT_NEAR(std::stod(f[rho_col]), want.rho, 1e-9);
      ++seen[want.binding];
    } else {
      EXPECT_EQ(f[rho_col], "");
    }
  }
  // The list exercises every inequality as the binding one (else the gain sets need revising).
  for (int i = 0; i < 4; ++i) EXPECT_EQ(seen[i] > 0, true) << "(B1" << i + 1 << ") never binds";
  // The paper's gains: (B13) binds, k_p / l_p = 16 / 24, rho_max = sqrt(1 - 4/9) = sqrt(5)/3.
  EXPECT_NEAR(by_hand(sets[0], M_M, C_M, v_dM).rho, std::sqrt(5.0) / 3, 1e-12);
}

TEST_F(SweepVerdictCli, CheckColumnIsTheSpectralRadiusOfOfcCheck) {
  json base = test::spacecraft_scenario();
  base["simulation"]["t_final"] = 0.3;
  write_scenario(base, "base.json");
  test::write_text(path("sweep.json"), R"({"base": "base.json", "grid": {"controller.Kv": [35, 70]}})");
  const auto r = test::run_ofc("sweep " + path("sweep.json") + " -q --check --jobs 2 --csv " + path("c.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream in(test::read_text(path("c.csv")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  ASSERT_EQ(io::split_csv_line(line).back(), "spectral_radius") << line;
  for (const double kv : {35.0, 70.0}) {
    ASSERT_TRUE(std::getline(in, line));
    json checked;
    ASSERT_NO_FATAL_FAILURE(check_row(base, "Kv", kv, checked));
    const double want = checked["linearisation"]["sampled"]["spectral_radius"];
    // The same linearisation of the same scenario: the same double, printed to round trip.
    EXPECT_EQ(std::stod(io::split_csv_line(line).back()), want) << line;
    EXPECT_GT(want, 0.0);
    EXPECT_LT(want, 1.0);  // both gain sets are locally stable at T = 5 ms (README, sampled spectral radius)
  }
}

TEST_F(SweepVerdictCli, PredictColumnsAreTheNoisePredictionOfOfcCheck) {
  // The prediction itself is validated against simulation in tests/stability/noise_prediction_test.cpp;
  // here the sweep's knob-set scenario must give the file-read scenario's numbers, and a
  // spacecraft (n = 0) leaves rms_pos empty.
  json base = test::spacecraft_scenario();
  base["simulation"]["t_final"] = 0.3;
  write_scenario(base, "base.json");
  test::write_text(path("sweep.json"), R"({"base": "base.json", "grid": {"controller.Lv": [120, 240]}})");
  const auto r = test::run_ofc("sweep " + path("sweep.json") + " -q --predict --jobs 2 --csv " + path("p.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream in(test::read_text(path("p.csv")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto cols = io::split_csv_line(line);
  ASSERT_GE(cols.size(), 4u);
  const std::vector<std::string> want_cols{"predicted_chatter", "predicted_rms_pos", "predicted_rms_att", "predicted_rms_est"};
  EXPECT_EQ(std::vector<std::string>(cols.end() - 4, cols.end()), want_cols) << line;
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "spectral_radius"), cols.end());  // --check not given
  for (const double lv : {120.0, 240.0}) {
    ASSERT_TRUE(std::getline(in, line));
    const auto f = io::split_csv_line(line);
    json checked;
    ASSERT_NO_FATAL_FAILURE(check_row(base, "Lv", lv, checked));
    const json end = checked["predicted"]["end"];
    const std::size_t k = f.size() - 4;
    EXPECT_EQ(std::stod(f[k]), end["chatter"].get<double>()) << line;
    EXPECT_EQ(f[k + 1], "") << "no position part";
    EXPECT_EQ(std::stod(f[k + 2]), end["rms_att"].get<double>()) << line;
    EXPECT_EQ(std::stod(f[k + 3]), end["rms_est"].get<double>()) << line;
    EXPECT_GT(end["chatter"].get<double>(), 0.0);
  }
}

}  // namespace
}  // namespace ofc::cli
