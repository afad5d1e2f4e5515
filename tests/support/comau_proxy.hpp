#pragma once
/// The project's arm (configs/robots/comau_smart3s_proxy.json) as tests need it without the
/// loaders under test: its DH chain and rest configuration, read straight from the file.
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "systems/robot_kinematics.hpp"

namespace ofc::test {

struct ComauProxy {
  systems::RobotKinematics kinematics;
  Vector6d q_rest;
};

inline ComauProxy comau_proxy() {
  const nlohmann::json robot = nlohmann::json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  std::array<systems::DHRow, 6> dh;
  Vector6d q_rest;
  for (int i = 0; i < 6; ++i) {
    const nlohmann::json& r = robot["dh"][i];
    dh[i] = {r["a"], r["alpha"], r["d"], r["theta0"]};
    q_rest[i] = robot["rest_configuration"]["q_dh_rad"][i];
  }
  return {systems::RobotKinematics(dh), q_rest};
}

}  // namespace ofc::test
