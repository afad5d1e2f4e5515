// systems/aba, the articulated-body algorithm, for n = 6 (the DH arm, its joint list converted
// from the DH table at load time) and n = 7 (the Panda URDF) and the twisted test arm: against
// KDL's ChainFdSolver_RNE (built from the DH rows: its H by composite inertias and an LDL solve),
// against the CRBA + Cholesky route the plant uses (systems/forward_dynamics), and the identity
// ABA(q, v, RNEA(q, v, a)) = a.
#include "systems/aba.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>

#include "io/urdf_file.hpp"
#include "support/chain_eval.hpp"
#include "support/dh_kdl.hpp"
#include "support/max_abs.hpp"
#include "support/source_tree.hpp"
#include "systems/forward_dynamics.hpp"

namespace ofc::systems {
namespace {

using test::dh_cases;
using test::dh_proxy;
using test::kdl_joints;

/// Random (q, qdot, qddot, tau) for an n-joint chain within its limits (clamped to a turn).
struct AbaCase {
  JointVec q, qdot, qddot, tau;
};

std::vector<AbaCase> aba_cases(const RobotChain& chain, std::uint64_t seed) {
  test::DhSampler s(seed);
  std::vector<AbaCase> out(30);
  const int n = chain.n();
  for (AbaCase& c : out) {
    c.q.resize(n), c.qdot.resize(n), c.qddot.resize(n), c.tau.resize(n);
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(chain.joints[j].lower, -3.14), hi = std::min(chain.joints[j].upper, 3.14);
      c.q[j] = s.uniform(lo, hi);
      c.qdot[j] = s.uniform(-2.0, 2.0);
      c.qddot[j] = s.uniform(-5.0, 5.0);
      c.tau[j] = s.uniform(-100.0, 100.0);
    }
  }
  return out;
}

const char* const kAbaUrdfs[] = {"configs/robots/panda.urdf", "tests/data/urdf/twisted_arm.urdf"};

// KDL's forward dynamics (no rotor inertias in KDL 1.5's solver: compared with them set to zero).
// Both exact; they differ by round-off amplified by cond(M_q) (~1e4 without rotors) times ~1e-16:
// 1e-10 relative to the largest qddot is well above that and far below any wrong term (a missing
// velocity product or inertia rotation changes qddot by > 1%).
TEST(Aba, ForwardDynamicsOfTheDhArmMatchesKdl) {
  RobotChain chain = *dh_proxy().chain;
  chain.rotor_inertia.setZero();
  const KDL::Chain kdl = test::kdl_chain_from_dh(dh_proxy());
  const Vector3d g = chain.gravity;
  KDL::ChainFdSolver_RNE fd(kdl, KDL::Vector(g.x(), g.y(), g.z()));
  const KDL::Wrenches no_wrench(kdl.getNrOfSegments(), KDL::Wrench::Zero());
  ChainTerms t;
  for (const AbaCase& c : aba_cases(chain, 30)) {
    KDL::JntArray qdd(6);
    ASSERT_GE(fd.CartToJnt(kdl_joints(c.q), kdl_joints(c.qdot), kdl_joints(c.tau), no_wrench, qdd), 0);
    const Eigen::VectorXd ref = qdd.data;
    const JointVec ours = aba(chain, c.q, c.qdot, c.tau, t);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(ours) - ref), 1e-10 * ref.cwiseAbs().maxCoeff());
  }
}

// ABA(q, v, RNEA(q, v, a)) = a (Pinocchio's check), rotors included, on every chain: both exact,
// so round-off times cond(M_q) (~1e3-1e4): 1e-10 relative to the largest |a| (5 rad/s^2). And
// ABA against the plant's CRBA + Cholesky route at random torques, the same bound.
void expect_aba_inverts_rnea(const RobotChain& chain, const char* what) {
  ChainTerms t;
  for (const AbaCase& c : aba_cases(chain, 31)) {
    const ChainTerms d = test::chain_terms(chain, c.q, DynamicsLevel::mass_gravity);
    const JointVec tau = rnea(chain, d, c.qdot, c.qddot);
    const JointVec a = aba(chain, c.q, c.qdot, tau, t);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(a - c.qddot)), 1e-10 * c.qddot.cwiseAbs().maxCoeff()) << what;
    const JointVec ref = forward_dynamics(chain, c.q, c.qdot, c.tau);
    const JointVec ours = aba(chain, c.q, c.qdot, c.tau, t);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(ours - ref)), 1e-10 * ref.cwiseAbs().maxCoeff()) << what;
  }
}

TEST(Aba, InvertsRneaAndEqualsTheCholeskyRouteOnEveryChain) {
  expect_aba_inverts_rnea(*dh_proxy().chain, "DH arm");
  for (const char* file : kAbaUrdfs) {
    const io::UrdfRobot r = io::load_urdf(test::source_file(file));
    expect_aba_inverts_rnea(r.chain, file);
  }
}

// At rest with the gravity torque applied the arm does not accelerate; a unit torque on joint j
// alone then gives the j-th column of M_q^-1 (the definition of the inverse inertia; M_q^-1 by
// LU here, independent of both ABA and the Cholesky route), to 1e-12 of its largest entry.
TEST(Aba, HoldsAgainstGravityAndInvertsM) {
  const RobotChain& chain = *dh_proxy().chain;
  ChainTerms t;
  for (const auto& c : dh_cases(22, 20)) {
    const ChainTerms d = test::chain_terms(chain, JointVec(c.q), DynamicsLevel::mass_gravity);
    const JointVec zero = JointVec::Zero(6);
    EXPECT_LE(aba(chain, JointVec(c.q), zero, d.g_q, t).cwiseAbs().maxCoeff(), 1e-12);
    const Matrix6d Minv = Matrix6d(d.M_q).inverse();
    for (int j = 0; j < 6; ++j) {
      const JointVec col = aba(chain, JointVec(c.q), zero, JointVec(d.g_q + JointVec::Unit(6, j)), t);
      EXPECT_LE((Vector6d(col) - Minv.col(j)).cwiseAbs().maxCoeff(), 1e-12 * Minv.cwiseAbs().maxCoeff());
    }
  }
}

}  // namespace
}  // namespace ofc::systems
