// systems/crba on the DH arm (its joint list, converted from the DH table at load time), at 50
// random configurations each: M_q against KDL built straight from the DH rows and against an
// energy assembly; dM_q/dq and the Christoffel matrix against central differences; the identities
// Mdot - 2C skew and C(a) b = C(b) a. The URDF arms are checked against kdl_parser in
// chain_kdl_test.cpp.
#include "systems/crba.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "support/chain_eval.hpp"
#include "support/dh_kdl.hpp"
#include "support/max_abs.hpp"

namespace ofc::systems {
namespace {

using test::dh_cases;
using test::dh_proxy;
using test::kdl_joints;

const RobotChain& dh_chain() { return *dh_proxy().chain; }
ChainTerms crba_at(const Vector6d& q) { return test::chain_terms(dh_chain(), JointVec(q)); }
Matrix6d M_at(const Vector6d& q) { return Matrix6d(test::chain_M(dh_chain(), JointVec(q))); }

// KDL computes H by its own composite-rigid-body recursion in segment frames; ours works in the
// base frame. Entries are sums of terms up to ~200 kg m^2 (inertia about the base origin): the
// round-off of either is ~1e-13, against a tolerance of 1e-10 * max|M|.
TEST(Crba, MassMatrixOfTheDhArmMatchesKdl) {
  const KDL::Chain chain = test::kdl_chain_from_dh(dh_proxy());
  const Vector3d g = dh_proxy().gravity;
  KDL::ChainDynParam param(chain, KDL::Vector(g.x(), g.y(), g.z()));
  for (const auto& c : dh_cases(4)) {
    KDL::JntSpaceInertiaMatrix H(6);
    ASSERT_GE(param.JntToMass(kdl_joints(c.q), H), 0);
    const Matrix6d M_kdl = H.data + Matrix6d(dh_proxy().rotor_inertia.asDiagonal());
    EXPECT_LE(test::max_abs(Matrix6d(crba_at(c.q).M_q) - M_kdl), 1e-10 * test::max_abs(M_kdl));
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
TEST(Crba, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel& model = dh_proxy();
  const KDL::Chain chain = test::kdl_chain_from_dh(model);
  KDL::ChainFkSolverPos_recursive fk(chain);
  for (const auto& c : dh_cases(7)) {
    Matrix6d M_ref = Matrix6d(model.rotor_inertia.asDiagonal());
    std::array<KDL::Frame, 7> F;  // F[j] = frame j (DH frame j; F[0] the base)
    for (int j = 1; j <= 6; ++j) ASSERT_GE(fk.JntToCart(kdl_joints(c.q), F[j], j), 0);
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
    const Matrix6d M = M_at(c.q);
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
TEST(Crba, MassMatrixDerivativesMatchCentralDifferences) {
  const double h = 1e-5;
  for (const auto& c : dh_cases(8)) {
    const ChainTerms d = crba_at(c.q);
    const double tol = 1e-9 * test::max_abs(d.M_q);
    for (int i = 0; i < 6; ++i) {
      const Vector6d e = Vector6d::Unit(i) * h;
      const Matrix6d fd = (M_at(c.q + e) - M_at(c.q - e)) / (2 * h);
      EXPECT_LE(test::max_abs(Matrix6d(d.dM_q[i]) - fd), tol) << "dM/dq_" << i + 1;
    }
  }
}

// The Christoffel symbols built from the central-difference dM (same error budget, times
// sum|a_i| <= 12 rad/s) give the same C_q(q, a).
TEST(Crba, ChristoffelMatrixMatchesFiniteDifferenceSymbols) {
  const double h = 1e-5;
  for (const auto& c : dh_cases(9)) {
    const ChainTerms d = crba_at(c.q);
    std::array<Matrix6d, 6> dM;
    for (int i = 0; i < 6; ++i) {
      const Vector6d e = Vector6d::Unit(i) * h;
      dM[i] = (M_at(c.q + e) - M_at(c.q - e)) / (2 * h);
    }
    Matrix6d C_fd = Matrix6d::Zero();
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) C_fd(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * c.a[i];
    EXPECT_LE(test::max_abs(Matrix6d(christoffel(d, JointVec(c.a))) - C_fd), 12 * 1e-9 * test::max_abs(d.M_q));
  }
}

// G_kij = G_kji, so C(q, a) b = C(q, b) a exactly up to round-off: both sides sum the same ~200
// products of size max|dM| |a| |b| <~ 1e3 N m, in different order: 1e-12 relative to that.
TEST(Crba, ChristoffelMatrixIsSymmetricInItsTwoVelocities) {
  for (const auto& c : dh_cases(10)) {
    const ChainTerms d = crba_at(c.q);
    double scale = 0.0;
    for (int i = 0; i < 6; ++i) scale = std::max(scale, test::max_abs(d.dM_q[i]));
    scale *= c.a.cwiseAbs().sum() * c.b.cwiseAbs().sum();
    const JointVec ab = christoffel(d, JointVec(c.a)) * JointVec(c.b);
    const JointVec ba = christoffel(d, JointVec(c.b)) * JointVec(c.a);
    EXPECT_LE((ab - ba).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

// Mdot - 2 C(q, qdot) is skew (Property 2): exactly (round-off) with the analytic Mdot = sum qd_i
// dM/dq_i, and within the central-difference error (h = 1e-5 along qdot, |qdot| <= 2: 8x the
// budget above) with Mdot from M(q +- h qdot).
TEST(Crba, MdotMinusTwoCIsSkew) {
  const double h = 1e-5;
  for (const auto& c : dh_cases(11)) {
    const ChainTerms d = crba_at(c.q);
    const Matrix6d C = christoffel(d, JointVec(c.qdot));
    const Matrix6d N = Matrix6d(mass_matrix_dot(d, JointVec(c.qdot))) - 2 * C;
    EXPECT_LE(test::max_abs(N + N.transpose()), 1e-12 * test::max_abs(d.M_q) * c.qdot.cwiseAbs().sum());
    const Matrix6d Mdot_fd = (M_at(c.q + h * c.qdot) - M_at(c.q - h * c.qdot)) / (2 * h);
    const Matrix6d N_fd = Mdot_fd - 2 * C;
    EXPECT_LE(test::max_abs(N_fd + N_fd.transpose()), 2 * 8 * 1e-9 * test::max_abs(d.M_q));
  }
}

// The plant level skips only dM/dq: the terms it does compute are bit-identical to the full
// evaluation (the simulation's plant and controller then see the same M_q).
TEST(Crba, LevelsAgreeOnWhatBothCompute) {
  for (const auto& c : dh_cases(13)) {
    const ChainTerms plant = test::chain_terms(dh_chain(), JointVec(c.q), DynamicsLevel::mass_gravity);
    const ChainTerms full = crba_at(c.q);
    EXPECT_EQ(plant.M_q, full.M_q);
    EXPECT_EQ(plant.g_q, full.g_q);
    EXPECT_EQ(plant.J, full.J);
  }
}

}  // namespace
}  // namespace ofc::systems
