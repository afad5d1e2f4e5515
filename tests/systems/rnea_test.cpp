// systems/rnea on the DH arm (its joint list, converted from the DH table at load time) against
// KDL built straight from the DH rows: C_q qdot (KDL's JntToCoriolis), g_q (JntToGravity) and the
// full inverse dynamics (ChainIdSolver_RNE), at 50 random configurations each. The URDF arms have
// the same checks against kdl_parser in chain_kdl_test.cpp.
#include "systems/rnea.hpp"

#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "support/chain_eval.hpp"
#include "support/dh_kdl.hpp"
#include "support/max_abs.hpp"

namespace ofc::systems {
namespace {

using test::dh_cases;
using test::dh_proxy;
using test::kdl_joints;

const RobotChain& rnea_chain() { return *dh_proxy().chain; }

KDL::Vector kdl_gravity() {
  const Vector3d g = dh_proxy().gravity;
  return KDL::Vector(g.x(), g.y(), g.z());
}

// KDL's JntToCoriolis is C qdot from its RNEA with qddot = 0 and no gravity: compared with our
// RNEA and with the Christoffel matrix times qdot (which must agree as C(q, qd) qd is unique).
// Both exact to round-off (~1e-14 of the largest torque); 1e-10 relative.
TEST(Rnea, CoriolisTorqueOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainDynParam param(chain, kdl_gravity());
  for (const auto& c : dh_cases(5)) {
    KDL::JntArray tau(6);
    ASSERT_GE(param.JntToCoriolis(kdl_joints(c.q), kdl_joints(c.qdot), tau), 0);
    const Vector6d ref = tau.data;
    const ChainTerms d = test::chain_terms(rnea_chain(), JointVec(c.q));
    const double scale = ref.cwiseAbs().maxCoeff();
    EXPECT_LE((Vector6d(coriolis_torque(d, JointVec(c.qdot))) - ref).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LE((Vector6d(christoffel(d, JointVec(c.qdot)) * JointVec(c.qdot)) - ref).cwiseAbs().maxCoeff(), 1e-10 * scale);
  }
}

// JntToGravity returns the torque that holds the arm, the g_q of M qdd + C qd + g = tau.
TEST(Rnea, GravityTorqueOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainDynParam param(chain, kdl_gravity());
  for (const auto& c : dh_cases(6)) {
    KDL::JntArray tau(6);
    ASSERT_GE(param.JntToGravity(kdl_joints(c.q), tau), 0);
    const Vector6d ref = tau.data;
    const ChainTerms d = test::chain_terms(rnea_chain(), JointVec(c.q));
    EXPECT_LE((Vector6d(gravity_torque(rnea_chain(), d)) - ref).cwiseAbs().maxCoeff(), 1e-10 * ref.cwiseAbs().maxCoeff());
  }
}

// Full inverse dynamics against KDL's ChainIdSolver_RNE (its recursion in segment frames, gravity
// as a base acceleration like ours). KDL has no rotor inertias: they enter ours as rotor_i qdd_i,
// added to KDL's torque here. Accelerations up to 5 rad/s^2 make all terms comparable; round-off
// of both ~1e-14 of the largest torque, tolerance 1e-10 relative.
TEST(Rnea, InverseDynamicsOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainIdSolver_RNE id(chain, kdl_gravity());
  const KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
  for (const auto& c : dh_cases(15)) {
    const Vector6d qddot = 2.5 * c.a;
    KDL::JntArray tau(6);
    ASSERT_GE(id.CartToJnt(kdl_joints(c.q), kdl_joints(c.qdot), kdl_joints(qddot), no_wrench, tau), 0);
    const Vector6d ref = tau.data + Vector6d(dh_proxy().rotor_inertia.cwiseProduct(qddot));
    const ChainTerms d = test::chain_terms(rnea_chain(), JointVec(c.q));
    const Vector6d ours = rnea(rnea_chain(), d, JointVec(c.qdot), JointVec(qddot));
    EXPECT_LE((ours - ref).cwiseAbs().maxCoeff(), 1e-10 * ref.cwiseAbs().maxCoeff());
    // And the model's own split: tau = M_q qdd + C_q qd + g_q (the same numbers by CRBA).
    const Vector6d split = Vector6d(d.M_q * JointVec(qddot) + coriolis_torque(d, JointVec(c.qdot)) + d.g_q);
    EXPECT_LE((ours - split).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
  }
}

}  // namespace
}  // namespace ofc::systems
