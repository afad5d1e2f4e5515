// The arm in joint space (docs/model.md §1.2): the class R^n with l = 0 whose model IS the
// joint-space model, for any number of joints; and the URDF arm in operational space runs like
// the DH arm it describes.
#include "systems/joint_space_arm.hpp"

#include <gtest/gtest.h>

#include <random>

#include <kdl/chaindynparam.hpp>

#include "io/robot_file.hpp"
#include "scenario/assembly.hpp"
#include "support/chain_eval.hpp"
#include "support/dh_kdl.hpp"
#include "support/max_abs.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"
#include "systems/manipulator.hpp"

namespace ofc::systems {
namespace {

using nlohmann::json;

// The DH arm in joint space against KDL built straight from its DH rows (tests/support/dh_kdl.hpp):
// M = M_q (KDL's H plus the rotor inertias), g = g_q, C(X, a) a = KDL's Coriolis torque at
// qdot = a, to 1e-10 relative (both exact to round-off ~1e-14; any modelling slip >= 1e-3). The
// plant's qddot satisfies the inverse dynamics of rnea.hpp with the friction torque,
// tau - tau_f = RNEA(q, qdot, qddot), to 1e-10 of the largest torque (qddot carries cond(M_q)
// ~1e3 times round-off), and the operational-space Manipulator's plant gives the same qddot.
TEST(JointSpaceArm, ModelIsTheJointSpaceModelAndThePlantInvertsTheInverseDynamics) {
  const RobotModel& model = test::dh_proxy();
  const JointSpaceArm arm(*model.chain, chain_friction(model.friction));
  const Manipulator op(model, model.friction);
  ASSERT_EQ(arm.layout().n, 6);
  ASSERT_EQ(arm.layout().l, 0);
  const KDL::Chain kdl = test::kdl_chain_from_dh(model);
  KDL::ChainDynParam param(kdl, KDL::Vector(model.gravity.x(), model.gravity.y(), model.gravity.z()));
  auto pt = arm.make_point();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Vector6d q, qd, a, tau;
    for (int j = 0; j < 6; ++j) {
      q[j] = 2.0 * u(rng);
      qd[j] = u(rng);
      a[j] = u(rng);
      tau[j] = 100.0 * u(rng);
    }
    arm.evaluate(q.data(), *pt);
    KDL::JntSpaceInertiaMatrix H(6);
    KDL::JntArray cor(6), grav(6);
    ASSERT_GE(param.JntToMass(test::kdl_joints(q), H), 0);
    ASSERT_GE(param.JntToCoriolis(test::kdl_joints(q), test::kdl_joints(a), cor), 0);
    ASSERT_GE(param.JntToGravity(test::kdl_joints(q), grav), 0);
    const Matrix6d M_kdl = H.data + Matrix6d(model.rotor_inertia.asDiagonal());
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(pt->M) - M_kdl), 1e-10 * test::max_abs(M_kdl));
    EXPECT_LE(test::max_abs(Eigen::VectorXd(pt->g) - grav.data), 1e-10 * test::max_abs(grav.data));
    Mat C;
    arm.C(*pt, Vec(a), C);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(C * Vec(a)) - cor.data), 1e-10 * test::max_abs(cor.data));
    // Plant: friction included on both sides.
    double s[12], sd_joint[12], sd_op[12];
    for (int j = 0; j < 6; ++j) {
      s[j] = q[j];
      s[6 + j] = qd[j];
    }
    arm.rhs(0.0, s, tau.data(), sd_joint);
    op.rhs(0.0, s, tau.data(), sd_op);
    const Eigen::Map<const Vector6d> a1(sd_joint + 6), a2(sd_op + 6);
    const ChainTerms d = test::chain_terms(*model.chain, JointVec(q));
    const Vector6d tau_net = tau - Vector6d(chain_friction_torque(JointVec(qd), chain_friction(model.friction)));
    const Vector6d back = rnea(*model.chain, d, JointVec(qd), JointVec(Vector6d(a1)));
    EXPECT_LE((back - tau_net).cwiseAbs().maxCoeff(), 1e-10 * tau_net.cwiseAbs().maxCoeff());
    EXPECT_LE((a1 - a2).cwiseAbs().maxCoeff(), 1e-12 * a2.cwiseAbs().maxCoeff());
    // tau = u and v = qdot in joint space.
    double c[6];
    arm.actuator_command(q.data(), Vec(tau), c);
    for (int j = 0; j < 6; ++j) EXPECT_EQ(c[j], tau[j]);
  }
}

json panda_scenario(const char* controller) {
  json j;
  j["name"] = "panda_test";
  j["system"] = {{"type", "manipulator"}, {"model", test::source_file("configs/robots/panda.urdf")}, {"space", "joint"}};
  const std::vector<double> rest = {
      0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483};
  std::vector<double> goal = rest, q0 = rest;
  for (std::size_t i = 0; i < 7; ++i) {
    goal[i] += 0.3;
    q0[i] += 0.02;  // an initial error of 0.02 rad on every joint
  }
  j["trajectory"] = {{"duration", 1.0}, {"joints", {{"start", rest}, {"goal", goal}}}};
  j["initial"] = {{"q", q0}};
  const std::vector<double> m = {0.5, 1.0, 0.5, 0.5, 0.05, 0.05, 0.01};  // of the order of diag M_q
  auto scaled = [&](double f) {
    std::vector<double> v;
    for (double x : m) v.push_back(f * x);
    return json{{"position", v}};
  };
  j["controller"] = {{"type", controller}, {"Kp", scaled(100)}, {"Kv", scaled(20)}, {"Lambda_d", 10}};
  if (std::string(controller) == "output_feedback") {
    j["controller"]["Lp"] = scaled(400);
    j["controller"]["Lv"] = scaled(40);
    j["controller"]["Lambda_e"] = 10;
  } else {
    j["controller"]["velocity"] = "true";
  }
  j["simulation"] = {{"t_final", 4.0}, {"log_period", 0.01}};
  return j;
}

// Tracking in joint space, 7 joints, continuous time with exact measurements and an exact model:
// Theorem 1's setting, so the tracking error decays exponentially; with the error dynamics'
// slowest rate ~ Lambda_d = 10 1/s, 3 s after the motion it is below e^-30 of the initial error
// in exact arithmetic, and at the integrator's tolerance in practice. A bound of 1e-4 times the
// initial error (0.02 sqrt(7) rad) leaves room for the tolerance and fails for a loop that does
// not converge to the motion (a wrong C, g or sign leaves a steady error or diverges).
TEST(JointSpaceArm, SevenJointTrackingConvergesWithBothControllers) {
  for (const char* controller : {"output_feedback", "passivity"}) {
    SCOPED_TRACE(controller);
    const scenario::Scenario sc = test::scenario_from(panda_scenario(controller));
    const scenario::Problem p = scenario::build_problem(sc);
    ASSERT_EQ(p.plant->layout().n, 7);
    ASSERT_EQ(p.plant->layout().l, 0);
    const simulation::RunResult r = scenario::run(p, scenario::build_instance(sc, p));
    ASSERT_EQ(r.status, "ok");
    const double e0 = 0.02 * std::sqrt(7.0);
    EXPECT_NEAR(r.metrics.max_pos, e0, 0.5 * e0);  // the error starts at e0 (max over the run)
    EXPECT_LT(r.metrics.final_pos, 1e-4 * e0);
  }
}

// The Comau URDF in operational space runs like the DH file: the same scenario (the paper's arm
// configuration, 0.3 s) with either model file gives the same metrics. The two models agree to
// 1e-12 (tests/io/urdf_file_test.cpp) and differ by round-off; the loop amplifies it over 300
// samples, the most where the metric is smallest: rms_att (1e-5, an error made only of noise and
// quantisation, the run starts on the motion) moves by 1.3e-6 relative, rms_pos and chatter by
// less than 1e-7. Bounds: 1e-7 relative for rms_pos and chatter, 1e-5 for rms_att, far below any
// modelling difference (an inertia not rotated changes M_q by O(1) and these metrics by > 1e-2).
TEST(JointSpaceArm, UrdfArmInOperationalSpaceRunsLikeTheDhArm) {
  json j = json::parse(test::read_text(test::source_file("configs/manipulator_output_feedback.json")));
  j["simulation"]["t_final"] = 0.3;
  j["system"]["model"] = test::source_file("configs/robots/comau_smart3s_proxy.json");
  const scenario::Scenario sc_dh = test::scenario_from(j);
  j["system"]["model"] = test::source_file("configs/robots/comau_smart3s_proxy.urdf");
  const scenario::Scenario sc_urdf = test::scenario_from(j);
  const scenario::Problem p_dh = scenario::build_problem(sc_dh), p_urdf = scenario::build_problem(sc_urdf);
  const auto a = scenario::run(p_dh, scenario::build_instance(sc_dh, p_dh));
  const auto b = scenario::run(p_urdf, scenario::build_instance(sc_urdf, p_urdf));
  ASSERT_EQ(a.status, "ok");
  ASSERT_EQ(b.status, "ok");
  EXPECT_NEAR(b.metrics.rms_pos, a.metrics.rms_pos, 1e-7 * a.metrics.rms_pos);
  EXPECT_NEAR(b.metrics.rms_att, a.metrics.rms_att, 1e-5 * a.metrics.rms_att);
  EXPECT_NEAR(b.metrics.chatter, a.metrics.chatter, 1e-7 * a.metrics.chatter);
}

}  // namespace
}  // namespace ofc::systems
