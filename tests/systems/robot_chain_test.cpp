// systems/robot_chain: the friction law of the joint list, written out here from the robot
// file's own numbers.
#include "systems/robot_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/dh_kdl.hpp"

namespace ofc::systems {
namespace {

// docs/model.md §1.1's law, from the robot file read as raw JSON (not through the loader):
// tau_f = Fv qd + (Fc + (Fs - Fc) exp(-(qd/vs)^2)) tanh(qd/eps), joint by joint, at rates across
// the Stribeck band (vs = 0.02), both signs and zero. The same formula in double precision: 1e-13
// relative to the value plus 1e-15 N m absolute allows for a different order of the few
// operations. The Stribeck peak shows (Fs > Fc on joints 4-6), so a law that dropped it would
// fail by ~1-10 N m.
TEST(RobotChainFriction, FollowsTheSpecifiedLaw) {
  const nlohmann::json file =
      nlohmann::json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  const nlohmann::json& fj = file.at("friction");
  const double vs = fj.at("vs").get<double>(), eps = fj.at("eps").get<double>();
  const ChainFriction& friction = test::dh_proxy().chain->friction;
  for (double qd : {0.0, 1e-3, 0.005, 0.015, 0.02, 0.04, 0.3, 2.0}) {
    for (double sign : {1.0, -1.0}) {
      const JointVec tau = chain_friction_torque(JointVec::Constant(6, sign * qd), friction);
      for (int j = 0; j < 6; ++j) {
        const double Fv = fj.at("Fv")[j].get<double>(), Fc = fj.at("Fc")[j].get<double>(), Fs = fj.at("Fs")[j].get<double>();
        const double v = sign * qd;
        const double expected = Fv * v + (Fc + (Fs - Fc) * std::exp(-(v / vs) * (v / vs))) * std::tanh(v / eps);
        EXPECT_NEAR(tau[j], expected, 1e-13 * std::abs(expected) + 1e-15) << "joint " << j + 1 << " qdot " << v;
      }
    }
  }
  // Joints move independently: the torque of joint j depends on qdot_j only.
  JointVec mixed(6);
  mixed << 0.01, -0.5, 0.0, 0.02, -0.03, 1.0;
  const JointVec tau = chain_friction_torque(mixed, friction);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(tau[j], chain_friction_torque(JointVec::Constant(6, mixed[j]), friction)[j]);
}

}  // namespace
}  // namespace ofc::systems
