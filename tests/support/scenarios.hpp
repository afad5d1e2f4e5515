#pragma once
/// Scenario documents for tests, built from the paper's spacecraft case so that each test states
/// only what it changes.
#include <nlohmann/json.hpp>
#include <string>

#include "io/scenario.hpp"

namespace ofc::test {

/// The paper's spacecraft case with short runs: 3 s unless `t_final` says otherwise.
inline nlohmann::json spacecraft_scenario(double t_final = 3.0) {
  auto j = nlohmann::json::parse(R"({
    "name": "test_spacecraft",
    "system": { "type": "rigid_body", "inertia": [1.0, 0.63, 0.85] },
    "controller_model": { "inertia": [1.4, 0.882, 1.19] },
    "trajectory": { "duration": 2.0,
      "attitude": [ { "start": [1, 0, 0, 0], "axis": [1, 1, 1], "angle": 0.5235987755982988 } ] },
    "initial": { "attitude_error": [ [-0.0044, -0.0022, -0.0009] ] },
    "controller": { "type": "output_feedback", "Kp": 1600, "Kv": 35, "Lambda_d": 0.01,
                    "Lp": 2400, "Lv": 120, "Lambda_e": 0.01 },
    "sampling": { "period": 0.005 },
    "sensor": { "noise_power": 1e-12, "bits": 12, "range": [-1, 1], "seed": 1 },
    "simulation": { "t_final": 3.0, "rtol": 1e-8, "atol": 1e-10 }
  })");
  j["simulation"]["t_final"] = t_final;
  return j;
}

inline scenario::Scenario scenario_from(const nlohmann::json& j, const std::string& file = "/tmp/ofc_test/scenario.json") {
  return io::parse_scenario(j, file);
}

}  // namespace ofc::test
