// The arm in operational space (docs/model.md §1.1): the model the controller sees must have the
// structure of (5) — M SPD, Property 2 (Mdot - 2C skew) and Property 3 — and be consistent with
// the joint-space plant: tau = J^T u maps the same power, and the plant driven by
// tau = J^T (M vdot + C(X, v) v + g) moves with acceleration vdot.
#include "systems/manipulator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "io/robot_file.hpp"
#include "simulation/ode_integrator.hpp"
#include "support/chain_eval.hpp"
#include "support/random.hpp"

namespace ofc::systems {
namespace {

Manipulator proxy_arm(bool with_friction) {
  RobotModel m = io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json");
  Friction f = with_friction ? m.friction : Friction{};
  return Manipulator(std::move(m), f);
}

Matrix6d manip_M_q(const Manipulator& arm, const Vector6d& q) { return Matrix6d(test::chain_M(arm.chain(), JointVec(q))); }

Matrix6d manip_Jdot(const Manipulator& arm, const Vector6d& q, const Vector6d& qdot) {
  ChainTerms t;
  kinematics(arm.chain(), JointVec(q), t);
  return Matrix6d(jacobian_dot(t, JointVec(qdot)));
}

Vector6d manip_friction(const Manipulator& arm, const Vector6d& qdot) {
  return Vector6d(chain_friction_torque(JointVec(qdot), chain_friction(arm.friction())));
}

/// Random joint angles around the rest pose, away from the wrist singularity (|sin q5| large).
Vector6d random_q(test::Random& rnd) {
  Vector6d q;
  q << rnd.uniform(-1, 1), rnd.uniform(-0.8, 0.8), rnd.uniform(-0.8, 0.8), rnd.uniform(-1.5, 1.5), rnd.uniform(0.8, 2.3),
      rnd.uniform(-2, 2);
  return q;
}

TEST(Manipulator, OperationalSpacePropertiesOneToThree) {
  // Mdot along v from central differences of M(q + h qdot), h = 1e-6: truncation ~h^2 |M'''|,
  // round-off ~1e-16 |M| / h; both far below the 1e-7 |M| bound.
  const Manipulator arm = proxy_arm(false);
  const auto pt = arm.make_point(), pp = arm.make_point(), pm = arm.make_point();
  test::Random rnd(31);
  int tested = 0;
  for (int k = 0; k < 40; ++k) {
    const Vector6d q = random_q(rnd);
    // Near a singularity M = J^-T M_q J^-1 grows like 1/sigma^2 and the differences lose their
    // accuracy; the properties are claimed away from singularities (Sec. II).
    if (arm.min_singular_value(q.data()) < 0.2) continue;
    ++tested;
    const Vector6d qdot = Vector6d(rnd.uniform(), rnd.uniform(), rnd.uniform(), rnd.uniform(), rnd.uniform(), rnd.uniform());
    arm.evaluate(q.data(), *pt);
    const Mat& M = pt->M;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(Matrix6d(M)).eigenvalues().minCoeff(), 0.0);
    const double h = 1e-6;
    const Vector6d qp = q + h * qdot, qm = q - h * qdot;
    arm.evaluate(qp.data(), *pp);
    arm.evaluate(qm.data(), *pm);
    const Matrix6d M_dot = (pp->M - pm->M) / (2 * h);
    Vec v = arm.J(q) * qdot;
    Mat C;
    arm.C(*pt, v, C);
    const Matrix6d N = M_dot - 2.0 * Matrix6d(C);
    EXPECT_LT((N + N.transpose()).norm(), 1e-7 * M.norm()) << "Property 2 at sample " << k;
    // Property 3: linear in a.
    Vec a = Vector6d::Random(), b = Vector6d::Random();
    Mat Ca, Cb, Cab;
    arm.C(*pt, a, Ca);
    arm.C(*pt, b, Cb);
    arm.C(*pt, Vec(0.5 * a + 2.0 * b), Cab);
    EXPECT_LT((Cab - (0.5 * Ca + 2.0 * Cb)).norm(), 1e-12 * (Ca.norm() + Cb.norm()));
  }
  EXPECT_GE(tested, 20);
}

TEST(Manipulator, OperationalModelDrivesTheJointSpacePlant) {
  // Pick vdot; command u = M vdot + C(X, v) v + g and tau = J^T u (41). The joint-space plant
  // (no friction) must then accelerate with J qddot + Jdot qdot = vdot: the operational model and
  // the plant are the same mechanics. Round-off only (a few 1e-12 of |vdot|).
  const Manipulator arm = proxy_arm(false);
  const auto pt = arm.make_point();
  test::Random rnd(32);
  for (int k = 0; k < 30; ++k) {
    const Vector6d q = random_q(rnd);
    Vector6d qdot, vdot;
    for (int j = 0; j < 6; ++j) qdot(j) = rnd.uniform(), vdot(j) = rnd.uniform(-2, 2);
    arm.evaluate(q.data(), *pt);
    const Matrix6d J = arm.J(q);
    const Vec v = J * qdot;
    Mat C;
    arm.C(*pt, v, C);
    const Vec u = pt->M * Vec(vdot) + C * v + pt->g;
    double tau[6], s[12], s_dot[12];
    arm.actuator_command(q.data(), u, tau);
    EXPECT_LT((Eigen::Map<Vector6d>(tau) - J.transpose() * Vector6d(u)).norm(), 1e-12 * u.norm());
    for (int j = 0; j < 6; ++j) s[j] = q(j), s[6 + j] = qdot(j);
    arm.rhs(0.0, s, tau, s_dot);
    const Vector6d qddot = Eigen::Map<Vector6d>(s_dot + 6);
    const Vector6d v_dot = J * qddot + manip_Jdot(arm, q, qdot) * qdot;
    EXPECT_LT((v_dot - vdot).norm(), 1e-9 * (1 + vdot.norm())) << "sample " << k;
    Vec v2;
    arm.velocity(s, v2);
    EXPECT_LT((v2 - v).norm(), 1e-14 * (1 + v.norm()));
  }
}

TEST(Manipulator, PlantFrictionOpposesMotionAndControllerCompensatesIt) {
  const Manipulator plant = proxy_arm(true), bare = proxy_arm(false);
  const Vector6d q = plant.model().q_rest;
  Vector6d qdot;
  qdot << 0.3, -0.2, 0.1, 0.5, -0.4, 0.2;
  double s[12], with[12], without[12], tau[6] = {0, 0, 0, 0, 0, 0};
  for (int j = 0; j < 6; ++j) s[j] = q(j), s[6 + j] = qdot(j);
  plant.rhs(0.0, s, tau, with);
  bare.rhs(0.0, s, tau, without);
  // The friction torque does negative work: qdot' M_q (qddot_f - qddot_0) = -qdot' tau_f < 0.
  const Matrix6d Mq = manip_M_q(plant, q);
  const double power = qdot.dot(Mq * (Eigen::Map<Vector6d>(with + 6) - Eigen::Map<Vector6d>(without + 6)));
  EXPECT_NEAR(power, -qdot.dot(manip_friction(plant, qdot)), 1e-9 * std::abs(power));
  EXPECT_LT(power, 0.0);
  // A controller model with friction adds J^-T tau_f(J^-1 v) at its velocity estimate.
  const auto pt = plant.make_point();
  plant.evaluate(q.data(), *pt);
  const Matrix6d J = plant.J(q);
  Vec f;
  plant.compensation(*pt, Vec(J * qdot), f);
  EXPECT_LT((J.transpose() * Vector6d(f) - manip_friction(plant, qdot)).norm(), 1e-9);
  bare.compensation(*pt, Vec(J * qdot), f);
  EXPECT_EQ(f.norm(), 0.0);
}

struct FreeArm {
  const Manipulator* arm;
  static void rhs(double t, const double* s, double* s_dot, void* self) {
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    static_cast<FreeArm*>(self)->arm->rhs(t, s, zero, s_dot);
  }
};

TEST(Manipulator, FreeMotionWithoutFrictionAndGravityConservesEnergy) {
  // tau = 0, g = 0, no friction: T = 1/2 qdot' M_q(q) qdot is a first integral (Property 2 in
  // joint space: Mdot_q - 2 C_q skew). CVODE at rtol 1e-11 over 2 s (~2e4 steps of local error
  // below rtol |s|) keeps the drift below 1e-7 of T.
  RobotModel m = io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json");
  RobotChain chain = *m.chain;  // the arm is its joint list (converted from the DH table at load)
  chain.gravity.setZero();
  m.chain = std::make_shared<const RobotChain>(std::move(chain));
  const Manipulator arm(std::move(m), Friction{});
  FreeArm fa{&arm};
  simulation::IntegratorOptions opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  simulation::OdeIntegrator integ(12, &FreeArm::rhs, &fa, opt);
  double s[12] = {0.1, -0.3, 0.2, 0.4, 1.4, -0.5, 0.8, -0.5, 0.6, 1.5, -1.2, 2.0};
  auto energy = [&](const double* x) {
    const Vector6d q = Eigen::Map<const Vector6d>(x), qd = Eigen::Map<const Vector6d>(x + 6);
    return 0.5 * qd.dot(manip_M_q(arm, q) * qd);
  };
  const double T0 = energy(s);
  integ.reset(0.0, s);
  integ.advance_to(2.0, s);
  EXPECT_NEAR(energy(s), T0, 1e-7 * T0);
  EXPECT_GT(std::abs(s[0] - 0.1), 0.1);  // the arm did move
}

TEST(Manipulator, SingularityMeasureAtTheStretchedWrist) {
  // q5 = 0 aligns joints 4 and 6: J loses rank, its smallest singular value is ~0.
  const Manipulator arm = proxy_arm(false);
  Vector6d q = arm.model().q_rest;
  EXPECT_GT(arm.min_singular_value(q.data()), 0.1);
  q(4) = 0.0;
  EXPECT_LT(arm.min_singular_value(q.data()), 1e-12);
  // Elsewhere the measure lies in [sigma_min / sqrt(6), sigma_min] (a cheap lower bound far from
  // singularities) and is exact where sigma_min < 0.05 (the band where a threshold of ~1e-3 could
  // be decided wrongly by the bound). Half the samples put q5 within 0.06 rad of the singularity,
  // where sigma_min ~ 0.3 |sin q5| falls inside that band; the count below shows they do.
  test::Random rnd(33);
  int in_band = 0, outside = 0;
  for (int k = 0; k < 60; ++k) {
    q = random_q(rnd);
    q(4) = k % 2 ? rnd.uniform(-0.06, 0.06) : rnd.uniform(-0.3, 0.3);
    const double exact = Eigen::JacobiSVD<Matrix6d>(arm.J(q)).singularValues()(5);
    const double m = arm.min_singular_value(q.data());
    EXPECT_LE(m, exact * (1 + 1e-12));
    EXPECT_GE(m, exact / std::sqrt(6.0) * (1 - 1e-12));
    if (exact < 0.05) {
      ++in_band;
      EXPECT_NEAR(m, exact, 1e-12) << "q5 = " << q(4);  // two SVDs of the same matrix
    } else {
      ++outside;
    }
  }
  EXPECT_GE(in_band, 15) << "samples inside the exact band";
  EXPECT_GE(outside, 15) << "samples where the bound may be used";
}

}  // namespace
}  // namespace ofc::systems
