// systems/kinematics on the DH arm, whose joint list io converts from the DH table at load time:
// each test a mathematical fact at 50 random configurations. KDL built straight from the same DH
// rows (tests/support/dh_kdl.hpp) is the independent reference (so this checks the conversion
// too); derivatives are checked against central differences and against KDL's JacDot solver.
// The URDF arms have the same checks against kdl_parser in chain_kdl_test.cpp.
#include "systems/kinematics.hpp"

#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "support/dh_kdl.hpp"
#include "support/max_abs.hpp"

namespace ofc::systems {
namespace {

using test::dh_cases;
using test::dh_proxy;
using test::kdl_joints;

ChainTerms kinematics_at(const Vector6d& q) {
  ChainTerms t;
  kinematics(*dh_proxy().chain, JointVec(q), t);
  return t;
}

// Both sides multiply six transforms (|o| < 2 m) in different orders (DH products in KDL, origin
// then Rodrigues axis rotation here): round-off is ~1e-15 m, far below 1e-12 m; a wrong DH
// conversion (theta0 on the wrong side, alpha before a) is off by centimetres.
TEST(Kinematics, ForwardKinematicsOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainFkSolverPos_recursive fk(chain);
  for (const auto& c : dh_cases(1)) {
    const ChainTerms t = kinematics_at(c.q);
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(kdl_joints(c.q), f), 0);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(t.p_ee[r], f.p(r), 1e-12);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.R_ee(r, k), f.M(r, k), 1e-12);
    }
  }
}

// KDL's Jacobian: base-frame [v; w] with the flange origin as reference point, the same object.
TEST(Kinematics, GeometricJacobianOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainJntToJacSolver jac(chain);
  for (const auto& c : dh_cases(2)) {
    KDL::Jacobian J(6);
    ASSERT_GE(jac.JntToJac(kdl_joints(c.q), J), 0);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(kinematics_at(c.q).J_geometric) - J.data), 1e-12);
  }
}

// The published poses: at q = 0 the flange is at [a1 + d4 + d6, 0, d1 + a2 + a3] (exact sums), and
// the rest pose reproduces the file's p0 and R0, which are printed to 4 and 5 decimals.
TEST(Kinematics, PosesOfTheDhArmMatchTheRobotFile) {
  ChainTerms t = kinematics_at(Vector6d::Zero());
  EXPECT_LE((t.p_ee - Vector3d(0.934, 0.0, 1.15)).norm(), 1e-12);
  t = kinematics_at(dh_proxy().q_rest);
  EXPECT_LE((t.p_ee - Vector3d(0.5807, 0.0, 1.2466)).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-6);
  Matrix3d R0;
  R0 << 0.93969, 0.0, 0.34202, 0.0, -1.0, 0.0, 0.34202, 0.0, -0.93969;
  EXPECT_LE((t.R_ee - R0).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-6);
}

// v = J qdot = [pdot; w_ee] with w_ee the flange-frame angular velocity: S(w_ee) = R^T Rdot.
// Rdot and pdot by central differences with h = 1e-6 along qdot (|qdot| <= 2): truncation
// h^2 |qdot|^3 |R'''| / 6 < 1e-11, round-off 1e-16 / h = 1e-10; 1e-8 leaves a wide margin.
TEST(Kinematics, OperationalJacobianGivesFlangeFrameAngularVelocity) {
  const double h = 1e-6;
  for (const auto& c : dh_cases(3)) {
    const ChainTerms k = kinematics_at(c.q), kp = kinematics_at(c.q + h * c.qdot), km = kinematics_at(c.q - h * c.qdot);
    const Vector6d v = Matrix6d(k.J) * c.qdot;
    const Vector3d pdot = (kp.p_ee - km.p_ee) / (2 * h);
    const Matrix3d W = k.R_ee.transpose() * (kp.R_ee - km.R_ee) / (2 * h);
    EXPECT_LE((v.head<3>() - pdot).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE((W + W.transpose()).cwiseAbs().maxCoeff(), 2e-8);  // skew up to the FD error
    EXPECT_LE((v.tail<3>() - Vector3d(W(2, 1), W(0, 2), W(1, 0))).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// Jdot along qdot against (J(q + h qdot) - J(q - h qdot)) / 2h, h = 1e-6, for both Jacobians.
// Entries of J are <= 2 m, trigonometric in q: truncation h^2 |qdot|^3 |J'''| / 6 ~ 1e-10,
// round-off eps |J| / h ~ 5e-10; tolerance 1e-8 per entry against entries of size ~1-10.
TEST(Kinematics, JacobianDerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  for (const auto& c : dh_cases(12)) {
    const ChainTerms t = kinematics_at(c.q), tp = kinematics_at(c.q + h * c.qdot), tm = kinematics_at(c.q - h * c.qdot);
    const Eigen::MatrixXd fd = (Eigen::MatrixXd(tp.J) - Eigen::MatrixXd(tm.J)) / (2 * h);
    const Eigen::MatrixXd fd_geometric = (Eigen::MatrixXd(tp.J_geometric) - Eigen::MatrixXd(tm.J_geometric)) / (2 * h);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(jacobian_dot(t, JointVec(c.qdot))) - fd), 1e-8);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(jacobian_dot_geometric(t, JointVec(c.qdot))) - fd_geometric), 1e-8);
  }
}

// KDL's ChainJntToJacDotSolver (hybrid representation: base-frame [v; w] about the moving flange
// origin, the d/dt of the Jacobian above) by its own recursion over segment twists. Both exact:
// entries are sums of ~20 products of |J| <= 2 and |qdot| <= 2, round-off ~1e-14; tolerance
// 1e-10 against any wrong term of size O(1).
TEST(Kinematics, GeometricJacobianDerivativeOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  KDL::ChainJntToJacDotSolver jacdot(chain);
  jacdot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);
  for (const auto& c : dh_cases(14)) {
    KDL::Jacobian Jd(6);
    ASSERT_GE(jacdot.JntToJacDot(KDL::JntArrayVel(kdl_joints(c.q), kdl_joints(c.qdot)), Jd), 0);
    const ChainTerms t = kinematics_at(c.q);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(jacobian_dot_geometric(t, JointVec(c.qdot))) - Jd.data), 1e-10);
  }
}

}  // namespace
}  // namespace ofc::systems
