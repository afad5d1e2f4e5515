// The `difference` velocity source (docs/model.md §2.2) against hand computations on known motions:
//   v^_k = J(q_k) (q_k - q_k-1) / T with q_-1 = q_0 for the arm, and for a free body the
//   difference quotient of the measured configuration mapped through (38),
//   w = 2 vec(Q^-1 * Qdot) (body frame), positions differenced as they are.
#include "controllers/velocity_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <vector>

#include "io/robot_file.hpp"
#include "systems/manipulator.hpp"
#include "systems/rigid_bodies.hpp"

namespace ofc::controllers {
namespace {

// A body turning at the constant body rate omega n from any Q0, Q(t) = Q0 * {cos(wt/2), sin(wt/2) n},
// while its centre moves as x(t) = x0 + b t^2. By hand, Q_k^-1 * (Q_k - Q_k-1) = 1 - d_k^-1 * d_k-1
// with d_k = {cos(w k T/2), sin(w k T/2) n}, whose vector part is sin(w T/2) n: so (38) applied to
// the difference quotient gives w^ = (2 / T) sin(omega T / 2) n at every k >= 1, exactly, and the
// positions give b (2k - 1) T. At k = 0, v^ = 0 (q_-1 = q_0). Round-off: the quotient divides
// differences of unit-size numbers (1e-16) by T = 0.01: ~1e-14; 1e-12 asserted. The estimate
// differs from omega itself by omega (omega T)^2 / 24 = 1.1e-4 rad/s, so the test sees a law that
// used the exact rate or a different quotient.
TEST(DifferenceVelocity, FreeBodyIsTheQuaternionDifferenceThroughEq38) {
  const systems::RigidBodies body({{Matrix3d(Vector3d(1.0, 0.63, 0.85).asDiagonal()), 50.0}}, true);
  const VelocityEstimator est(body, VelocitySource::difference, 0.0);
  ASSERT_EQ(est.state_size(), 7);
  const double T = 0.01, omega = 3.0;
  const Vector3d n = Vector3d(1.0, 2.0, -2.0) / 3.0;
  const Vector3d x0(0.3, -0.2, 1.0), b(0.5, -1.0, 2.0);
  const Quaternion Q0 = Quaternion::from_vector(Eigen::Vector4d(0.5, -0.5, 0.5, 0.5));
  const auto y_at = [&](int k, double* y) {
    const double t = k * T;
    const Vector3d x = x0 + b * t * t;
    const Quaternion Q = Q0 * Quaternion(std::cos(omega * t / 2), std::sin(omega * t / 2) * n);
    for (int j = 0; j < 3; ++j) y[j] = x[j];
    const Eigen::Vector4d q = Q.to_vector();
    for (int j = 0; j < 4; ++j) y[3 + j] = q[j];
  };
  double y[7], xs[7], xs_next[7];
  y_at(0, y);
  est.init(y, xs);
  const Vec none;
  Vec v_hat;
  for (int k = 0; k <= 20; ++k) {
    y_at(k, y);
    est.sample(T, y, none, xs, v_hat, xs_next);
    ASSERT_EQ(v_hat.size(), 6);
    const Vector3d w_expected = k == 0 ? Vector3d::Zero() : Vector3d((2.0 / T) * std::sin(omega * T / 2) * n);
    const Vector3d xdot_expected = k == 0 ? Vector3d::Zero() : Vector3d(b * (2 * k - 1) * T);
    EXPECT_LE((v_hat.head<3>() - xdot_expected).cwiseAbs().maxCoeff(), 1e-12) << "k = " << k;
    EXPECT_LE((v_hat.tail<3>() - w_expected).cwiseAbs().maxCoeff(), 1e-12) << "k = " << k;
    if (k > 0) {
      EXPECT_GT((v_hat.tail<3>() - omega * n).norm(), 1e-4);
    }  // the quotient, not the rate
    for (int j = 0; j < 7; ++j) xs[j] = xs_next[j];
  }
}

// The arm: q(t) = q_rest + a sin(Omega t) per joint, differenced at T = 1 ms, mapped by the
// operational-space Jacobian J = blockdiag(I, R^T) J_geometric built here from KDL's chain (an
// independent kinematics: KDL's base-frame Jacobian at the flange and KDL's flange rotation).
// Both sides use the same difference of the same doubles, so what is compared is J: KDL and the
// DH code agree to ~1e-15 per entry (|J| <= 2 m), times |dq / T| <= 1 rad/s: 1e-11 asserted.
TEST(DifferenceVelocity, ArmIsTheJacobianTimesTheJointDifference) {
  systems::RobotModel model = io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json");
  KDL::Chain chain;
  for (int i = 0; i < 6; ++i) {
    const systems::DHRow& r = model.dh[i];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta0)));
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  const Vector6d q_rest = model.q_rest;
  const systems::Manipulator arm(std::move(model), systems::Friction{});
  const VelocityEstimator est(arm, VelocitySource::difference, 0.0);
  ASSERT_EQ(est.state_size(), 6);
  const double T = 1e-3, Omega = 2.0;
  Vector6d a;
  a << 0.3, -0.2, 0.25, 0.4, -0.3, 0.5;
  const auto q_at = [&](int k) -> Vector6d { return q_rest + a * std::sin(Omega * k * T); };
  Vector6d q = q_at(0), xs, xs_next;
  est.init(q.data(), xs.data());
  const Vec none;
  Vec v_hat;
  Vector6d q_prev = q;
  for (int k = 0; k <= 30; ++k) {
    q = q_at(k);
    est.sample(T, q.data(), none, xs.data(), v_hat, xs_next.data());
    KDL::JntArray qk(6);
    qk.data = q;
    KDL::Jacobian Jg(6);
    KDL::Frame F;
    ASSERT_GE(jac.JntToJac(qk, Jg), 0);
    ASSERT_GE(fk.JntToCart(qk, F), 0);
    Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = F.M(r, c);
    Matrix6d J;
    J << Jg.data.topRows<3>(), R.transpose() * Jg.data.bottomRows<3>();
    const Vector6d expected = J * ((q - q_prev) / T);
    ASSERT_EQ(v_hat.size(), 6);
    EXPECT_LE((v_hat - expected).cwiseAbs().maxCoeff(), 1e-11) << "k = " << k;
    if (k == 0) {
      EXPECT_EQ(v_hat, Vec::Zero(6));
    } else {
      EXPECT_GT(v_hat.norm(), 0.1);
    }  // the arm does move
    q_prev = q;
    xs = xs_next;
  }
}

}  // namespace
}  // namespace ofc::controllers
