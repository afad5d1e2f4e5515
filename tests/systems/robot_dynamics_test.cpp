// Kinematics and joint-space dynamics of the 6R arm: each test is a mathematical fact, checked at
// 50 random configurations of the proxy robot. KDL (built from the same DH rows and inertias) is
// the independent reference; derivatives are checked against central differences.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "io/robot_file.hpp"
#include "systems/robot_dynamics.hpp"
#include "support/max_abs.hpp"

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR is set by CMake (paths come from the build, never from a literal)"
#endif

namespace ofc::systems {
namespace {

constexpr int kSamples = 50;
constexpr double kPi = 3.14159265358979323846;

const RobotModel& proxy() {
  static const RobotModel model =
      io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json");
  return model;
}

/// Uniform doubles from std::mt19937_64 by a written-out transform (53 random mantissa bits), so
/// the samples are the same with every standard library.
class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53); }
  Vector6d vector(double lo, double hi) {
    Vector6d v;
    for (int i = 0; i < 6; ++i) v[i] = uniform(lo, hi);
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

/// One random case: configuration over a full turn, rates and two spare vectors up to 2 rad/s.
struct Case {
  Vector6d q, qdot, a, b;
};

std::vector<Case> cases(std::uint64_t seed) {
  Sampler s(seed);
  std::vector<Case> out(kSamples);
  for (Case& c : out) {
    c.q = s.vector(-kPi, kPi);
    c.qdot = s.vector(-2.0, 2.0);
    c.a = s.vector(-2.0, 2.0);
    c.b = s.vector(-2.0, 2.0);
  }
  return out;
}

/// The same arm as a KDL chain: segment i = joint about z_{i-1}, then the DH transform with
/// theta0 (so KDL's joint angle is q_i itself), and the link inertia expressed in the segment's
/// tip frame = DH frame i. KDL's RigidBodyInertia takes the COM and the inertia ABOUT THE COM.
/// Rotor inertias are left out (KDL 1.5 would add Joint inertia to H's diagonal only; we add them
/// ourselves so the check does not depend on the KDL version).
KDL::Chain kdl_chain(const RobotModel& m) {
  KDL::Chain chain;
  for (int i = 0; i < 6; ++i) {
    const DHRow& r = m.dh[i];
    const LinkInertial& l = m.links[i];
    const KDL::RotationalInertia I(l.I(0, 0), l.I(1, 1), l.I(2, 2), l.I(0, 1), l.I(0, 2), l.I(1, 2));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(r.a, r.alpha, r.d, r.theta0),
                                  KDL::RigidBodyInertia(l.m, KDL::Vector(l.com.x(), l.com.y(), l.com.z()), I)));
  }
  return chain;
}

KDL::JntArray jnt(const Vector6d& v) {
  KDL::JntArray a(6);
  a.data = v;
  return a;
}


class RobotDynamicsTest : public ::testing::Test {
 protected:
  RobotDynamicsTest()
      : dynamics_(proxy()),
        chain_(kdl_chain(proxy())),
        fk_(chain_),
        jac_(chain_),
        dyn_param_(chain_, KDL::Vector(proxy().gravity.x(), proxy().gravity.y(), proxy().gravity.z())) {}

  DynamicTerms at(const Vector6d& q) const {
    DynamicTerms d;
    dynamics_.evaluate(q, d);
    return d;
  }

  RobotDynamics dynamics_;
  KDL::Chain chain_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jac_;
  KDL::ChainDynParam dyn_param_;
};

// Both sides multiply the same six 4x4 transforms (|o| < 2 m): round-off is ~1e-15 m, far below
// 1e-12 m; a wrong DH reading would be off by centimetres.
TEST_F(RobotDynamicsTest, ForwardKinematicsMatchesKdl) {
  for (const Case& c : cases(1)) {
    Vector3d p;
    Matrix3d R;
    dynamics_.kinematics().forward_kinematics(c.q, p, R);
    KDL::Frame f;
    ASSERT_GE(fk_.JntToCart(jnt(c.q), f), 0);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(p[r], f.p(r), 1e-12);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(R(r, k), f.M(r, k), 1e-12);
    }
  }
}

// KDL's Jacobian: base-frame [v; w] with the flange origin as reference point, the same object.
TEST_F(RobotDynamicsTest, GeometricJacobianMatchesKdl) {
  for (const Case& c : cases(2)) {
    KDL::Jacobian J(6);
    ASSERT_GE(jac_.JntToJac(jnt(c.q), J), 0);
    const Matrix6d Jg = dynamics_.kinematics().J_geometric(c.q);
    EXPECT_LE((Jg - J.data).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// The published poses: at q = 0 the flange is at [a1 + d4 + d6, 0, d1 + a2 + a3] (exact sums), and
// the rest pose reproduces the file's p0 and R0, which are printed to 4 and 5 decimals.
TEST_F(RobotDynamicsTest, PosesMatchTheRobotFile) {
  Vector3d p;
  Matrix3d R;
  dynamics_.kinematics().forward_kinematics(Vector6d::Zero(), p, R);
  EXPECT_LE((p - Vector3d(0.934, 0.0, 1.15)).norm(), 1e-12);
  dynamics_.kinematics().forward_kinematics(proxy().q_rest, p, R);
  EXPECT_LE((p - Vector3d(0.5807, 0.0, 1.2466)).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-6);
  Matrix3d R0;
  R0 << 0.93969, 0.0, 0.34202, 0.0, -1.0, 0.0, 0.34202, 0.0, -0.93969;
  EXPECT_LE((R - R0).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-6);
}

// v = J qdot = [pdot; w_ee] with w_ee the flange-frame angular velocity: S(w_ee) = R^T Rdot.
// Rdot and pdot by central differences with h = 1e-6 along qdot (|qdot| <= 2): truncation
// h^2 |qdot|^3 |R'''| / 6 < 1e-11, round-off 1e-16 / h = 1e-10; 1e-8 leaves a wide margin.
TEST_F(RobotDynamicsTest, OperationalJacobianGivesFlangeFrameAngularVelocity) {
  const double h = 1e-6;
  for (const Case& c : cases(3)) {
    KinematicTerms k, kp, km;
    const RobotKinematics& kinematics = dynamics_.kinematics();
    kinematics.evaluate(c.q, k);
    kinematics.evaluate(c.q + h * c.qdot, kp);
    kinematics.evaluate(c.q - h * c.qdot, km);
    const Vector6d v = k.J * c.qdot;
    const Vector3d pdot = (kp.p() - km.p()) / (2 * h);
    const Matrix3d W = k.R_ee().transpose() * (kp.R_ee() - km.R_ee()) / (2 * h);
    EXPECT_LE((v.head<3>() - pdot).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE((W + W.transpose()).cwiseAbs().maxCoeff(), 2e-8);  // skew up to the FD error
    EXPECT_LE((v.tail<3>() - Vector3d(W(2, 1), W(0, 2), W(1, 0))).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// KDL computes H by its own composite-rigid-body recursion in segment frames; ours works in the
// base frame. Entries are sums of terms up to ~200 kg m^2 (inertia about the base origin): the
// round-off of either is ~1e-13, against a tolerance of 1e-10 * max|M|.
TEST_F(RobotDynamicsTest, MassMatrixMatchesKdl) {
  for (const Case& c : cases(4)) {
    KDL::JntSpaceInertiaMatrix H(6);
    ASSERT_GE(dyn_param_.JntToMass(jnt(c.q), H), 0);
    const Matrix6d M_kdl = H.data + Matrix6d(proxy().rotor_inertia.asDiagonal());
    const DynamicTerms d = at(c.q);
    EXPECT_LE(test::max_abs(d.M_q - M_kdl), 1e-10 * test::max_abs(M_kdl));
  }
}

// KDL's JntToCoriolis is C qdot from its RNEA with qddot = 0 and no gravity: compared with our
// RNEA and with the Christoffel matrix times qdot (which must agree as C(q, qd) qd is unique).
TEST_F(RobotDynamicsTest, CoriolisTermMatchesKdl) {
  for (const Case& c : cases(5)) {
    KDL::JntArray tau(6);
    ASSERT_GE(dyn_param_.JntToCoriolis(jnt(c.q), jnt(c.qdot), tau), 0);
    const Vector6d ref = tau.data;
    const DynamicTerms d = at(c.q);
    const double scale = ref.cwiseAbs().maxCoeff();
    EXPECT_LE((dynamics_.C_q_qdot(d, c.qdot) - ref).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LE((RobotDynamics::C_q(d, c.qdot) * c.qdot - ref).cwiseAbs().maxCoeff(), 1e-10 * scale);
  }
}

// JntToGravity returns the torque that holds the arm, the g_q of M qdd + C qd + g = tau.
TEST_F(RobotDynamicsTest, GravityTorqueMatchesKdl) {
  for (const Case& c : cases(6)) {
    KDL::JntArray tau(6);
    ASSERT_GE(dyn_param_.JntToGravity(jnt(c.q), tau), 0);
    const Vector6d ref = tau.data;
    EXPECT_LE((at(c.q).g_q - ref).cwiseAbs().maxCoeff(), 1e-10 * ref.cwiseAbs().maxCoeff());
  }
}

// The code fills M_q's lower triangle by copying the upper one, so symmetry of its output
// proves nothing. Instead M is assembled here independently, entry by entry and in full, from
// the definition of kinetic energy, T = 1/2 qd^T M qd = 1/2 sum_l (m_l |Jv_l qd|^2 +
// (Jw_l qd)^T I_l^0 (Jw_l qd)), with the link COM Jacobians built from KDL's segment frames:
// M = sum_l (m_l Jv_l^T Jv_l + Jw_l^T R_l I_l R_l^T Jw_l) + diag(rotor). That assembly is
// symmetric only if the inertia data and the Jacobians are right, and every entry of the code's M
// (both triangles) must equal it. Round-off: sums of ~20 products of size <= max|M|, 1e-12
// relative for symmetry and 1e-10 for the comparison (as with KDL above). Positive definiteness:
// the links' part is a sum of Gram matrices (PSD), so the lowest eigenvalue is at least the
// smallest rotor inertia.
TEST_F(RobotDynamicsTest, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel& model = proxy();
  for (const Case& c : cases(7)) {
    Matrix6d M_ref = Matrix6d(model.rotor_inertia.asDiagonal());
    std::array<KDL::Frame, 7> F;  // F[j] = frame j (DH frame j; F[0] the base)
    for (int j = 1; j <= 6; ++j) ASSERT_GE(fk_.JntToCart(jnt(c.q), F[j], j), 0);
    for (int l = 0; l < 6; ++l) {
      const LinkInertial& li = model.links[l];
      const KDL::Vector com = F[l + 1] * KDL::Vector(li.com.x(), li.com.y(), li.com.z());
      Eigen::Matrix<double, 3, 6> Jv = Eigen::Matrix<double, 3, 6>::Zero(), Jw = Jv;
      for (int j = 0; j <= l; ++j) {  // joint j+1 turns about z of frame j, through its origin
        const KDL::Vector z = F[j].M.UnitZ(), r = com - F[j].p, v = z * r;
        Jw.col(j) << z.x(), z.y(), z.z();
        Jv.col(j) << v.x(), v.y(), v.z();
      }
      Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = F[l + 1].M(a, b);
      const Matrix3d I0 = R * li.I * R.transpose();
      M_ref += li.m * Jv.transpose() * Jv + Jw.transpose() * I0 * Jw;
    }
    const double scale = test::max_abs(M_ref);
    EXPECT_LE(test::max_abs(M_ref - M_ref.transpose()), 1e-12 * scale);
    const Matrix6d M = at(c.q).M_q;
    EXPECT_LE(test::max_abs(M - M_ref), 1e-10 * scale);  // upper and lower triangle alike
    const double lowest = Eigen::SelfAdjointEigenSolver<Matrix6d>(M).eigenvalues()[0];
    EXPECT_GE(lowest, model.rotor_inertia.minCoeff() * (1 - 1e-12));
    EXPECT_EQ(Eigen::LLT<Matrix6d>(M).info(), Eigen::Success);
  }
}

// dM/dq_i against (M(q + h e_i) - M(q - h e_i)) / 2h with h = 1e-5. M is a trigonometric
// polynomial of q with frequencies <= 2 per joint, so |M'''| <~ 8 max|M| and the truncation is
// h^2/6 * 8 max|M| ~ 1.3e-10 max|M|; round-off is eps max|M| / h ~ 2e-11 max|M|. Tolerance
// 1e-9 max|M|, several times the bound and far below any wrong term (O(max|M|)).
TEST_F(RobotDynamicsTest, MassMatrixDerivativesMatchCentralDifferences) {
  const double h = 1e-5;
  for (const Case& c : cases(8)) {
    const DynamicTerms d = at(c.q);
    const double tol = 1e-9 * test::max_abs(d.M_q);
    for (int i = 0; i < 6; ++i) {
      const Vector6d e = Vector6d::Unit(i) * h;
      const Matrix6d fd = (dynamics_.M_q(c.q + e) - dynamics_.M_q(c.q - e)) / (2 * h);
      EXPECT_LE(test::max_abs(d.dM_q[i] - fd), tol) << "dM/dq_" << i + 1;
    }
  }
}

// The Christoffel symbols built from the central-difference dM (same error budget, times
// sum|a_i| <= 12 rad/s) give the same C_q(q, a).
TEST_F(RobotDynamicsTest, ChristoffelMatrixMatchesFiniteDifferenceSymbols) {
  const double h = 1e-5;
  for (const Case& c : cases(9)) {
    const DynamicTerms d = at(c.q);
    std::array<Matrix6d, 6> dM;
    for (int i = 0; i < 6; ++i) {
      const Vector6d e = Vector6d::Unit(i) * h;
      dM[i] = (dynamics_.M_q(c.q + e) - dynamics_.M_q(c.q - e)) / (2 * h);
    }
    Matrix6d C_fd = Matrix6d::Zero();
    for (int k = 0; k < 6; ++k) {
      for (int j = 0; j < 6; ++j) {
        for (int i = 0; i < 6; ++i) C_fd(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * c.a[i];
      }
    }
    EXPECT_LE(test::max_abs(RobotDynamics::C_q(d, c.a) - C_fd), 12 * 1e-9 * test::max_abs(d.M_q));
  }
}

// G_kij = G_kji, so C(q, a) b = C(q, b) a exactly up to round-off: both sides sum the same ~200
// products of size max|dM| |a| |b| <~ 1e3 N m, in different order: 1e-12 relative to that.
TEST_F(RobotDynamicsTest, ChristoffelMatrixIsSymmetricInItsTwoVelocities) {
  for (const Case& c : cases(10)) {
    const DynamicTerms d = at(c.q);
    double scale = 0.0;
    for (int i = 0; i < 6; ++i) scale = std::max(scale, test::max_abs(d.dM_q[i]));
    scale *= c.a.cwiseAbs().sum() * c.b.cwiseAbs().sum();
    const Vector6d ab = RobotDynamics::C_q(d, c.a) * c.b;
    const Vector6d ba = RobotDynamics::C_q(d, c.b) * c.a;
    EXPECT_LE((ab - ba).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

// Mdot - 2 C(q, qdot) is skew: exactly (round-off) with the analytic Mdot = sum qd_i dM/dq_i, and
// within the central-difference error (h = 1e-5 along qdot, |qdot| <= 2: 8x the budget above)
// with Mdot from M(q +- h qdot).
TEST_F(RobotDynamicsTest, MdotMinusTwoCIsSkew) {
  const double h = 1e-5;
  for (const Case& c : cases(11)) {
    const DynamicTerms d = at(c.q);
    const Matrix6d C = RobotDynamics::C_q(d, c.qdot);
    const Matrix6d N = RobotDynamics::Mdot_q(d, c.qdot) - 2 * C;
    EXPECT_LE(test::max_abs(N + N.transpose()), 1e-12 * test::max_abs(d.M_q) * c.qdot.cwiseAbs().sum());
    const Matrix6d Mdot_fd = (dynamics_.M_q(c.q + h * c.qdot) - dynamics_.M_q(c.q - h * c.qdot)) / (2 * h);
    const Matrix6d N_fd = Mdot_fd - 2 * C;
    EXPECT_LE(test::max_abs(N_fd + N_fd.transpose()), 2 * 8 * 1e-9 * test::max_abs(d.M_q));
  }
}

// Jdot along qdot against (J(q + h qdot) - J(q - h qdot)) / 2h, h = 1e-6, for both Jacobians.
// Entries of J are <= 2 m, trigonometric in q: truncation h^2 |qdot|^3 |J'''| / 6 ~ 1e-10,
// round-off eps |J| / h ~ 5e-10; tolerance 1e-8 per entry against entries of size ~1-10.
TEST_F(RobotDynamicsTest, JdotMatchesCentralDifferences) {
  const double h = 1e-6;
  const RobotKinematics& kin = dynamics_.kinematics();
  for (const Case& c : cases(12)) {
    const Vector6d qp = c.q + h * c.qdot;
    const Vector6d qm = c.q - h * c.qdot;
    const Matrix6d fd = (kin.J(qp) - kin.J(qm)) / (2 * h);
    const Matrix6d fd_geometric = (kin.J_geometric(qp) - kin.J_geometric(qm)) / (2 * h);
    const DynamicTerms d = at(c.q);
    EXPECT_LE(test::max_abs(RobotDynamics::Jdot(d, c.qdot) - fd), 1e-8);
    EXPECT_LE(test::max_abs(RobotKinematics::Jdot_geometric(d.kin, c.qdot) - fd_geometric), 1e-8);
    // The one-shot convenience against the differences too (not against the other wrapper).
    EXPECT_LE(test::max_abs(kin.Jdot(c.q, c.qdot) - fd), 1e-8);
  }
}

// The plant level skips only dM/dq: the terms it does compute are bit-identical to the full
// evaluation, and the one-shot conveniences agree with the evaluated terms.
TEST_F(RobotDynamicsTest, EvaluationLevelsAndConveniencesAgree) {
  for (const Case& c : cases(13)) {
    DynamicTerms plant;
    dynamics_.evaluate(c.q, plant, DynamicsLevel::mass_gravity);
    const DynamicTerms full = at(c.q);
    EXPECT_EQ(plant.M_q, full.M_q);
    EXPECT_EQ(plant.g_q, full.g_q);
    EXPECT_EQ(plant.kin.J, full.kin.J);
    EXPECT_EQ(dynamics_.C_q_qdot(plant, c.qdot), dynamics_.C_q_qdot(c.q, c.qdot));
    EXPECT_EQ(dynamics_.g_q(c.q), full.g_q);
    EXPECT_EQ(dynamics_.C_q(c.q, c.a), RobotDynamics::C_q(full, c.a));
  }
}

// docs/model.md §1.1's law, written out here from the robot file's own numbers (read as raw JSON, not
// through the loader): tau_f = Fv qd + (Fc + (Fs - Fc) exp(-(qd/vs)^2)) tanh(qd/eps), joint by
// joint, at rates across the Stribeck band (vs = 0.02), both signs and zero. The same formula in
// double precision: 1e-13 relative to the value plus 1e-15 N m absolute allows for a different
// order of the few operations. The Stribeck peak shows (Fs > Fc on joints 4-6), so a law that
// dropped it would fail by ~1-10 N m.
// The articulated-body algorithm against the composite-rigid-body route it replaces in the plant
// RHS: qddot = M_q^-1 (tau - C_q qdot - g_q) with M_q by Cholesky. Both are exact; they differ by
// round-off only, amplified by cond(M_q) (~1e3 here, rotor inertias 0.4-57 kg m^2) times the
// ~1e-16 relative error of each side: 1e-12 relative to the largest qddot is well above that and
// orders below any wrong term (a missing rotor inertia or velocity product changes qddot by > 1%).
// Torques up to 200 N m and rates up to 2 rad/s make all three terms comparable.
TEST_F(RobotDynamicsTest, ArticulatedBodyForwardDynamicsEqualsMassMatrixSolve) {
  Sampler s(21);
  for (const Case& c : cases(20)) {
    const Vector6d tau = s.vector(-200.0, 200.0);
    const DynamicTerms d = at(c.q);
    const Vector6d ref = d.M_q.llt().solve(tau - dynamics_.C_q_qdot(d, c.qdot) - d.g_q);
    const Vector6d aba = dynamics_.forward_dynamics(c.q, c.qdot, tau);
    EXPECT_LE((aba - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
  }
}

// At rest with the gravity torque applied, the arm does not accelerate; a unit torque on joint j
// alone gives the j-th column of M_q^-1 (the definition of the inverse inertia).
TEST_F(RobotDynamicsTest, ArticulatedBodyForwardDynamicsHoldsAndInvertsM) {
  for (const Case& c : cases(22)) {
    const DynamicTerms d = at(c.q);
    const Vector6d zero = Vector6d::Zero();
    EXPECT_LE(dynamics_.forward_dynamics(c.q, zero, d.g_q).cwiseAbs().maxCoeff(), 1e-12);
    const Matrix6d Minv = d.M_q.inverse();
    for (int j = 0; j < 6; ++j) {
      const Vector6d col = dynamics_.forward_dynamics(c.q, zero, d.g_q + Vector6d::Unit(j));
      EXPECT_LE((col - Minv.col(j)).cwiseAbs().maxCoeff(), 1e-12 * Minv.cwiseAbs().maxCoeff());
    }
  }
}

TEST(RobotFrictionTorque, FollowsTheSpecifiedLaw) {
  const nlohmann::json file = nlohmann::json::parse(
      std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  const nlohmann::json& fj = file.at("friction");
  const double vs = fj.at("vs").get<double>(), eps = fj.at("eps").get<double>();
  const RobotDynamics dynamics(proxy());
  for (double qd : {0.0, 1e-3, 0.005, 0.015, 0.02, 0.04, 0.3, 2.0}) {
    for (double sign : {1.0, -1.0}) {
      const Vector6d tau = dynamics.tau_f(Vector6d::Constant(sign * qd));
      const Vector6d tau_free = friction_torque(Vector6d::Constant(sign * qd), proxy().friction);
      for (int j = 0; j < 6; ++j) {
        const double Fv = fj.at("Fv")[j].get<double>(), Fc = fj.at("Fc")[j].get<double>(), Fs = fj.at("Fs")[j].get<double>();
        const double v = sign * qd;
        const double expected = Fv * v + (Fc + (Fs - Fc) * std::exp(-(v / vs) * (v / vs))) * std::tanh(v / eps);
        const double tol = 1e-13 * std::abs(expected) + 1e-15;
        EXPECT_NEAR(tau[j], expected, tol) << "joint " << j + 1 << " qdot " << v;
        EXPECT_NEAR(tau_free[j], expected, tol) << "joint " << j + 1 << " qdot " << v;
      }
    }
  }
  // Joints move independently: the torque of joint j depends on qdot_j only.
  Vector6d mixed;
  mixed << 0.01, -0.5, 0.0, 0.02, -0.03, 1.0;
  const Vector6d tau = dynamics.tau_f(mixed);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(tau[j], dynamics.tau_f(Vector6d::Constant(mixed[j]))[j]);
}

}  // namespace
}  // namespace ofc::systems
