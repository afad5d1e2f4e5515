#pragma once
/// The project's arm (configs/robots/comau_smart3s_proxy.json) as tests need it without the
/// loaders under test: its DH rows and rest configuration read straight from the file, turned
/// into the joint list (chain_from_dh) whose kinematics the simulation uses.
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "systems/kinematics.hpp"
#include "systems/robot_chain.hpp"

namespace ofc::test {

/// Flange pose and operational-space J of a 6-joint chain (systems/kinematics.hpp).
class DhKinematics {
 public:
  explicit DhKinematics(systems::RobotChain chain) : chain_(std::move(chain)) {}
  Matrix6d J(const Vector6d& q) const {
    systems::ChainTerms t;
    systems::kinematics(chain_, systems::JointVec(q), t);
    return Matrix6d(t.J);
  }
  void forward_kinematics(const Vector6d& q, Vector3d& p, Matrix3d& R) const {
    systems::ChainTerms t;
    systems::kinematics(chain_, systems::JointVec(q), t);
    p = t.p_ee;
    R = t.R_ee;
  }

 private:
  systems::RobotChain chain_;
};

struct ComauProxy {
  DhKinematics kinematics;
  Vector6d q_rest;
};

inline ComauProxy comau_proxy() {
  const nlohmann::json robot =
      nlohmann::json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  systems::RobotModel m;  // kinematics only: the links' inertias stay zero
  Vector6d q_rest;
  for (int i = 0; i < 6; ++i) {
    const nlohmann::json& r = robot["dh"][i];
    m.dh[i] = {r["a"], r["alpha"], r["d"], r["theta0"]};
    q_rest[i] = robot["rest_configuration"]["q_dh_rad"][i];
  }
  return {DhKinematics(systems::chain_from_dh(m)), q_rest};
}

}  // namespace ofc::test
