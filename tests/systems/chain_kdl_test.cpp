// The chain algorithms (systems/kinematics, crba, rnea, aba) on arms read from URDF (io/urdf_file) against Orocos
// KDL reading the SAME file through kdl_parser: an independent parser (kdl_parser's own
// URDF-to-KDL conversion of origins, axes and inertial frames) and independent algorithms (KDL's
// recursive FK, its Jacobian solver, its composite-inertia mass matrix and RNE Coriolis and
// gravity in segment frames, its JacDot, RNE inverse and forward dynamics solvers). 50 random poses
// per robot: FK, J, Jdot, M_q, C_q qdot (both our RNEA and our Christoffel matrix times qdot), g_q,
// the full RNEA and the ABA to 1e-10 relative. KDL is linked into the tests only.
//
// Tolerance: both sides are exact to round-off; the quantities are sums of products of O(10)
// terms of magnitude up to the largest entry, so their round-off is ~1e-15 relative; 1e-10 leaves
// five orders of margin while any modelling slip (an inertia not rotated, an axis sign, a fixed
// joint dropped) is a relative error of 1e-3 or more. The forward dynamics are the exception that
// proves it: qddot carries cond(M_q) (~1e4 for the Panda's light wrist without rotors) times the
// round-off, ~1e-12, still two orders inside 1e-10.
#include <gtest/gtest.h>
#include <cctype>
#include <filesystem>

#include <random>
#include <string>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "io/urdf_file.hpp"
#include "support/chain_eval.hpp"
#include "support/max_abs.hpp"
#include "support/source_tree.hpp"
#include "systems/aba.hpp"
#include "systems/forward_dynamics.hpp"

namespace ofc {
namespace {

using systems::ChainTerms;
using systems::JointMat;
using systems::JointVec;

struct Case {
  const char* file;  // relative to the source tree
  const char* tip;   // KDL chain's end segment = our end effector
};

class ChainKdl : public ::testing::TestWithParam<Case> {};

TEST_P(ChainKdl, MatchesKdlAtFiftyRandomPoses) {
  const Case c = GetParam();
  const std::string path = test::source_file(c.file);
  io::UrdfRobot robot = io::load_urdf(path);
  // KDL's ChainDynParam has no rotor inertias (armature): compare without them.
  robot.chain.rotor_inertia.setZero();
  const systems::RobotChain& model = robot.chain;
  const int n = model.n();

  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(path, tree)) << path;
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(tree.getRootSegment()->first, c.tip, chain)) << c.tip;
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const Vector3d g = robot.chain.gravity;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainDynParam param(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::ChainJntToJacDotSolver jacdot(chain);
  jacdot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);  // base frame, about the tip
  KDL::ChainIdSolver_RNE id(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::ChainFdSolver_RNE fd(chain, KDL::Vector(g.x(), g.y(), g.z()));
  const KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
  ChainTerms work;

  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    JointVec q(n), qd(n);
    KDL::JntArray kq(n), kqd(n);
    for (int j = 0; j < n; ++j) {
      const auto& jt = robot.chain.joints[j];
      const double lo = std::max(jt.lower, -M_PI), hi = std::min(jt.upper, M_PI);
      q[j] = lo + 0.5 * (u(rng) + 1.0) * (hi - lo);
      qd[j] = 1.5 * u(rng);
      kq(j) = q[j];
      kqd(j) = qd[j];
    }
    const ChainTerms t = test::chain_terms(model, q);

    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(kq, F), 0);
    Eigen::Vector3d p_kdl(F.p.x(), F.p.y(), F.p.z());
    Eigen::Matrix3d R_kdl;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) R_kdl(r, s) = F.M(r, s);
    EXPECT_LE((t.p_ee - p_kdl).norm(), 1e-10 * std::max(1.0, p_kdl.norm())) << c.file << " pose " << k;
    EXPECT_LE(test::max_abs(t.R_ee - R_kdl), 1e-10) << c.file << " pose " << k;

    KDL::Jacobian J(n);
    ASSERT_GE(jac.JntToJac(kq, J), 0);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(t.J_geometric) - J.data), 1e-10 * test::max_abs(J.data)) << c.file << " pose " << k;

    KDL::JntSpaceInertiaMatrix H(n);
    ASSERT_GE(param.JntToMass(kq, H), 0);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(t.M_q) - H.data), 1e-10 * test::max_abs(H.data)) << c.file << " pose " << k;

    KDL::JntArray cor(n), grav(n);
    ASSERT_GE(param.JntToCoriolis(kq, kqd, cor), 0);
    ASSERT_GE(param.JntToGravity(kq, grav), 0);
    const Eigen::VectorXd cor_kdl = cor.data, grav_kdl = grav.data;
    const double cs = std::max(cor_kdl.cwiseAbs().maxCoeff(), 1e-300);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(systems::coriolis_torque(t, qd)) - cor_kdl), 1e-10 * cs) << c.file << " pose " << k;
    const JointVec Cqd = systems::christoffel(t, qd) * qd;
    EXPECT_LE(test::max_abs(Eigen::VectorXd(Cqd) - cor_kdl), 1e-10 * cs) << c.file << " pose " << k;
    EXPECT_LE(test::max_abs(Eigen::VectorXd(t.g_q) - grav_kdl), 1e-10 * grav_kdl.cwiseAbs().maxCoeff())
        << c.file << " pose " << k;

    // Jdot (hybrid: d/dt of the base-frame Jacobian about the moving tip).
    KDL::Jacobian Jd(n);
    ASSERT_GE(jacdot.JntToJacDot(KDL::JntArrayVel(kq, kqd), Jd), 0);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::jacobian_dot_geometric(t, qd)) - Jd.data),
              1e-10 * std::max(1.0, test::max_abs(Jd.data)))
        << c.file << " pose " << k;

    // Inverse dynamics at qddot up to 3 rad/s^2 (no rotors on either side), and forward dynamics
    // at that tau: ABA against KDL's forward solver.
    JointVec qdd(n);
    KDL::JntArray kqdd(n), ktau(n), kqdd_back(n);
    for (int j = 0; j < n; ++j) kqdd(j) = qdd[j] = 3.0 * u(rng);
    ASSERT_GE(id.CartToJnt(kq, kqd, kqdd, no_wrench, ktau), 0);
    const Eigen::VectorXd tau_kdl = ktau.data;
    const JointVec tau = systems::rnea(model, t, qd, qdd);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(tau) - tau_kdl), 1e-10 * tau_kdl.cwiseAbs().maxCoeff()) << c.file << " pose " << k;
    ASSERT_GE(fd.CartToJnt(kq, kqd, ktau, no_wrench, kqdd_back), 0);
    const Eigen::VectorXd qdd_kdl = kqdd_back.data;
    const JointVec qdd_aba = systems::aba(model, q, qd, JointVec(tau_kdl), work);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(qdd_aba) - qdd_kdl), 1e-10 * qdd_kdl.cwiseAbs().maxCoeff())
        << c.file << " pose " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ChainKdl,
                         ::testing::Values(Case{"configs/robots/comau_smart3s_proxy.urdf", "flange"},
                                           Case{"configs/robots/ur5e.urdf", "flange"},
                                           Case{"configs/robots/panda.urdf", "panda_link8"},
                                           Case{"tests/data/urdf/twisted_arm.urdf", "tool0"}),
                         // The test's name from the file's stem (gtest would print the struct's bytes).
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string stem = std::filesystem::path(info.param.file).stem().string();
                           for (char& ch : stem)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return stem;
                         });

// Jdot and the forward dynamics of the general chain have no KDL counterpart: Jdot against a
// central difference of J along qdot (h = 1e-6: truncation O(h^2 |J'''|) ~ 1e-12, round-off
// ~1e-16 / h = 1e-10, so 1e-7 relative is a safe bound that a wrong term (O(1)) fails), and
// M_q qddot + C_q qdot + g_q = tau for qddot from forward_dynamics (round-off only: 1e-10).
// The Christoffel C_q: C_q(a) b = C_q(b) a and Mdot_q - 2 C_q skew (docs/model.md §1.1), to 1e-12
// relative (exact identities of the formula, round-off only).
TEST(ChainAlgorithms, JdotForwardDynamicsAndChristoffelIdentitiesOnTheTwistedArm) {
  const io::UrdfRobot robot = io::load_urdf(test::source_file("tests/data/urdf/twisted_arm.urdf"));
  const systems::RobotChain& model = robot.chain;
  const int n = model.n();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    JointVec q(n), qd(n), a(n), b(n), tau(n);
    for (int j = 0; j < n; ++j) {
      q[j] = 1.5 * u(rng);
      qd[j] = u(rng);
      a[j] = u(rng);
      b[j] = u(rng);
      tau[j] = 5.0 * u(rng);
    }
    ChainTerms tp, tm;
    const ChainTerms t = test::chain_terms(model, q);
    const double h = 1e-6;
    systems::kinematics(model, q + h * qd, tp);
    systems::kinematics(model, q - h * qd, tm);
    const Eigen::MatrixXd fd = (Eigen::MatrixXd(tp.J) - Eigen::MatrixXd(tm.J)) / (2 * h);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::jacobian_dot(t, qd)) - fd), 1e-7 * std::max(1.0, test::max_abs(fd)));
    const Eigen::MatrixXd fdg = (Eigen::MatrixXd(tp.J_geometric) - Eigen::MatrixXd(tm.J_geometric)) / (2 * h);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::jacobian_dot_geometric(t, qd)) - fdg),
              1e-7 * std::max(1.0, test::max_abs(fdg)));

    const JointVec qdd = systems::forward_dynamics(model, q, qd, tau);
    const JointVec resid = t.M_q * qdd + systems::coriolis_torque(t, qd) + t.g_q - tau;
    EXPECT_LE(resid.cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, tau.cwiseAbs().maxCoeff()));

    const JointVec ab = systems::christoffel(t, a) * b, ba = systems::christoffel(t, b) * a;
    EXPECT_LE((ab - ba).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, ab.cwiseAbs().maxCoeff()));
    const JointMat N = systems::mass_matrix_dot(t, qd) - 2.0 * systems::christoffel(t, qd);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(N + N.transpose())), 1e-12 * std::max(1.0, test::max_abs(Eigen::MatrixXd(N))));
    // dM_q/dq_i against a central difference of M_q (same truncation argument as for Jdot).
    tp = test::chain_terms(model, q + h * qd, systems::DynamicsLevel::mass_gravity);
    tm = test::chain_terms(model, q - h * qd, systems::DynamicsLevel::mass_gravity);
    const Eigen::MatrixXd fdM = (Eigen::MatrixXd(tp.M_q) - Eigen::MatrixXd(tm.M_q)) / (2 * h);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::mass_matrix_dot(t, qd)) - fdM), 1e-7 * std::max(1.0, test::max_abs(fdM)));
  }
}

}  // namespace
}  // namespace ofc
