#pragma once
/// Tests' one-line evaluation of a RobotChain: every term at q (crba at level derivatives, then
/// g_q), and the Manipulator-free conveniences the oracle tests compare.
#include "systems/crba.hpp"
#include "systems/kinematics.hpp"
#include "systems/rnea.hpp"

namespace ofc::test {

inline systems::ChainTerms chain_terms(const systems::RobotChain& chain, const systems::JointVec& q,
                                       systems::DynamicsLevel level = systems::DynamicsLevel::derivatives) {
  systems::ChainTerms t;
  systems::crba(chain, q, t, level);
  t.g_q = systems::gravity_torque(chain, t);
  return t;
}

inline systems::JointMat chain_M(const systems::RobotChain& chain, const systems::JointVec& q) {
  return chain_terms(chain, q, systems::DynamicsLevel::mass_gravity).M_q;
}

}  // namespace ofc::test
