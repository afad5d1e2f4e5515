// The arm's closed loop in continuous time (docs/model.md §3: the mode that checks Theorem 1): exact model,
// no friction, exact measurements, the paper's gains, starting 1 cm off the commanded line.
#include <gtest/gtest.h>

#include <cmath>

#include "io/scenario.hpp"
#include "scenario/assembly.hpp"

namespace ofc::simulation {
namespace {

using namespace scenario;

nlohmann::json continuous_arm_scenario() {
  auto j = nlohmann::json::parse(R"({
    "name": "arm_continuous",
    "system": { "type": "manipulator", "friction": "none" },
    "trajectory": { "duration": 2.0,
      "position": { "start": [0.5907, 0.01, 1.2366], "displacement": [0.2, 0.2, -0.8] },
      "attitude": [ { "axis": [1, 0, 0], "angle": -1.5707963267948966 } ] },
    "controller": { "type": "output_feedback",
      "Kp": { "position": 30000, "attitude": 20000 }, "Kv": { "position": 300, "attitude": 50 },
      "Lambda_d": 20, "Lp": { "position": 8000, "attitude": 4000 },
      "Lv": { "position": 600, "attitude": 300 }, "Lambda_e": 20 },
    "sampling": { "period": 0 },
    "simulation": { "t_final": 3.0, "integrator": "cvode", "method": "bdf", "rtol": 1e-9, "atol": 1e-11,
                    "log_period": 0.002 }
  })");
  j["system"]["model"] = std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json";
  return j;
}

TEST(ManipulatorLoop, ContinuousTimeExactModelConvergesWithVDecreasing) {
  // The initial position error is 1 cm along each axis (the file's p0 has 4 digits). V (B1) must not increase at any
  // logged instant (beyond round-off, 1e-9 relative), and the errors must fall by three orders
  // of magnitude in 3 s (they fall by ~6e3: fast transient, then the slow mode of the attitude).
  const RunResult r = simulate(io::parse_scenario(continuous_arm_scenario(), "/tmp/ofc_test/arm.json"));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::size_t w = r.columns.size(), rows = r.row_count();
  const auto col = [&](const char* c) {
    return std::size_t(std::find(r.columns.begin(), r.columns.end(), c) - r.columns.begin());
  };
  const std::size_t iV = col("V"), ied = col("ed_1"), iee = col("ee_1");
  ASSERT_EQ(r.columns.back(), "V");
  ASSERT_NE(std::find(r.columns.begin(), r.columns.end(), "tau_6"), r.columns.end());
  for (std::size_t k = 1; k < rows; ++k)
    ASSERT_LE(r.data[k * w + iV], r.data[(k - 1) * w + iV] * (1 + 1e-9) + 1e-18) << "t=" << r.data[k * w];
  auto error = [&](std::size_t k) {
    double e2 = 0;
    for (int m = 0; m < 6; ++m) e2 += std::pow(r.data[k * w + ied + m], 2) + std::pow(r.data[k * w + iee + m], 2);
    return std::sqrt(e2);
  };
  EXPECT_NEAR(error(0), std::sqrt(3.0) * 0.01, 1e-4);
  EXPECT_LT(error(rows - 1), 1e-3 * error(0));
}

TEST(ManipulatorLoop, SingularityEndsTheRunWithItsStatus) {
  // A commanded motion that stretches the wrist through q5 = 0 (the start pose has q5 = 90 deg):
  // the run must stop with `singularity at t=...`, never produce NaNs.
  auto j = continuous_arm_scenario();
  j["initial"] = {{"q", {0.0, -0.349066, 0.0, 0.0, 0.3, 0.0}}};
  j["trajectory"]["position"].erase("start");
  j["trajectory"]["position"]["displacement"] = {0, 0, 0};
  j["trajectory"]["attitude"][0] = {{"axis", {0, 1, 0}}, {"angle", -0.6}};
  j["sampling"]["period"] = 0.001;
  j["simulation"] = {{"t_final", 3.0}, {"integrator", "arkode_erk"}, {"min_singular_value", 0.01}};
  const RunResult r = simulate(io::parse_scenario(j, "/tmp/ofc_test/arm.json"));
  EXPECT_EQ(r.status.rfind("singularity at t=", 0), 0u) << r.status;
  EXPECT_LT(r.row_count(), 3001u);  // ended before t_final
  for (double x : r.data) ASSERT_TRUE(std::isfinite(x));
}

}  // namespace
}  // namespace ofc::simulation
