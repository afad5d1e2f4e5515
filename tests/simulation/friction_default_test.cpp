// The arm's controller model and the plant's friction (docs/model.md §1.1, docs/reference/scenario.md `controller_model`): the
// controller knows no friction unless `controller_model.friction` says so, whether or not a
// `controller_model` block is present. An earlier build handed the plant object itself to the
// controller, which then cancelled the plant's own friction; every test here would have failed.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <cmath>
#include <fstream>

#include "io/robot_file.hpp"
#include "io/scenario.hpp"
#include "scenario/assembly.hpp"
#include "systems/manipulator.hpp"

namespace ofc::simulation {
namespace {

using namespace scenario;

const std::string kRobot = std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json";

/// The same robot built by KDL from the file's DH rows (an independent kinematics).
KDL::Chain kdl_chain(const systems::RobotModel& m) {
  KDL::Chain chain;
  for (int i = 0; i < 6; ++i) {
    const auto& r = m.dh[i];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta0)));
  }
  return chain;
}

// Quintic time law s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (docs/reference/scenario.md): at the middle of the motion
// s = 1/2, s_dot = 15/8 / duration and s_ddot = 0.
constexpr double kDuration = 10.0;
constexpr double kFc = 40.0;   // [N m] Coulomb level on joints 1-3
constexpr double kEps = 0.01;  // [rad/s] tanh smoothing
const double kDisp[3] = {0.2, 0.2, -0.6};
constexpr double kAngle = -0.5;  // [rad] about the base x axis

nlohmann::json coulomb_scenario() {
  // Full-state passivity law (37) with the true velocity, continuous time, exact measurements:
  // the only difference between the controller's model and the plant is the plant's friction.
  nlohmann::json j = {
      {"name", "arm_coulomb"},
      {"system",
       {{"type", "manipulator"},
        {"model", kRobot},
        {"friction",
         {{"Fv", 0.0}, {"Fc", {kFc, kFc, kFc, 0, 0, 0}}, {"Fs", {kFc, kFc, kFc, 0, 0, 0}}, {"vs", 0.1}, {"eps", kEps}}}}},
      {"trajectory",
       {{"duration", kDuration},
        {"position", {{"displacement", {kDisp[0], kDisp[1], kDisp[2]}}}},
        {"attitude", {{{"axis", {1, 0, 0}}, {"angle", kAngle}}}}}},
      {"controller",
       {{"type", "passivity"},
        {"velocity", "true"},
        {"Kp", {{"position", 30000}, {"attitude", 20000}}},
        {"Kv", {{"position", 300}, {"attitude", 50}}},
        {"Lambda_d", 20}}},
      {"sampling", {{"period", 0}}},
      {"simulation",
       {{"t_final", kDuration / 2},
        {"integrator", "arkode_erk"},
        {"order", 5},
        {"rtol", 1e-8},
        {"atol", 1e-10},
        {"log_period", 0.01}}}};
  return j;
}

scenario::Scenario scenario(const nlohmann::json& j) { return io::parse_scenario(j, OFC_SOURCE_DIR "/tests/arm_coulomb.json"); }

std::vector<double> last_row_errors(const RunResult& r) {
  const std::size_t w = r.columns.size(), k = r.row_count() - 1;
  const std::size_t i = std::size_t(std::find(r.columns.begin(), r.columns.end(), "ed_1") - r.columns.begin());
  return std::vector<double>(r.data.begin() + k * w + i, r.data.begin() + k * w + i + 6);
}

// Closed form. With v^ = v and an exact model but for the friction, the law (37) turns the plant
// M vdot + C v + g + J^-T tau_f = u into the error equation (s = v_r - v = e_d_dot + Lambda_d e_d)
//     M s_dot + (C(X, v) + K_v) s + K_p e_d = J^-T tau_f(qdot).
// Pure Coulomb friction is independent of the speed once |qdot| >> eps (tanh = +-1), so along a
// slow motion the right side changes only with the pose, and e_d follows it quasi-statically:
// s_dot ~ 0 and s ~ Lambda_d e_d, hence
//     e_d = (K_p + K_v Lambda_d)^-1 J^-T tau_f(qdot)   (stiffness 36 000 N/m and 21 000 N m).
// With 40 N m on joints 1-3 that is millimetres. Neglected: C(X, v) Lambda_d ~ |M| |v| Lambda_d
// of a few tens against 2e4-4e4 (< 0.5%), and the lag of the error behind the slowly turning
// J^-T tau_f: time constants 1/Lambda_d = 0.05 s and M/K_v ~ 0.05 s against a pose that changes
// on the scale of the 10 s motion (at the middle, ||d/dt (J^-T tau_f)|| / ||J^-T tau_f|| is
// ~0.3 1/s), about 3%. So 6% of ||e_d|| bounds the departure. Everything on the right side comes
// from KDL (IK and the geometric Jacobian) and the quintic in closed form, not from ofc.
TEST(ArmFriction, CoulombSteadyErrorFollowsTheGainsInClosedForm) {
  const scenario::Scenario sc = scenario(coulomb_scenario());
  const RunResult r = simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status;
  const std::vector<double> e_sim = last_row_errors(r);
  ASSERT_NEAR(r.data[(r.row_count() - 1) * r.columns.size()], kDuration / 2, 1e-12);

  // The desired pose and velocity at the middle of the motion, from the rest pose's FK.
  const systems::RobotModel robot = io::load_robot_model(kRobot);
  const KDL::Chain chain = kdl_chain(robot);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray q_rest(6);
  for (int i = 0; i < 6; ++i) q_rest(i) = robot.q_rest(i);
  KDL::Frame F0;
  fk.JntToCart(q_rest, F0);
  const double s = 0.5, s_dot = 15.0 / 8.0 / kDuration;
  const KDL::Rotation Rx = KDL::Rotation::RotX(kAngle * s);
  const KDL::Frame Fd(Rx * F0.M, F0.p + KDL::Vector(kDisp[0], kDisp[1], kDisp[2]) * s);
  KDL::ChainIkSolverVel_pinv ik_vel(chain);
  KDL::ChainIkSolverPos_NR ik(chain, fk, ik_vel, 200, 1e-12);
  KDL::JntArray q_d(6);
  ASSERT_GE(ik.CartToJnt(q_rest, Fd, q_d), 0);

  KDL::ChainJntToJacSolver jac(chain);
  KDL::Jacobian Jk(6);
  jac.JntToJac(q_d, Jk);
  Eigen::Matrix<double, 6, 6> J = Jk.data;  // base-frame [pdot; w^0]
  Eigen::Matrix3d R;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) R(a, b) = Fd.M(a, b);
  J.bottomRows<3>() = R.transpose() * J.bottomRows<3>();  // w in the flange frame (docs/model.md §1.1)

  Eigen::Matrix<double, 6, 1> v_d;
  v_d << kDisp[0] * s_dot, kDisp[1] * s_dot, kDisp[2] * s_dot, 0, 0, 0;
  v_d.tail<3>() = R.transpose() * Eigen::Vector3d(kAngle * s_dot, 0, 0);
  const Eigen::Matrix<double, 6, 1> qdot = J.lu().solve(v_d);
  Eigen::Matrix<double, 6, 1> tau_f = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 3; ++i) {
    ASSERT_GT(std::abs(qdot(i)), 5 * kEps) << "joint " << i + 1 << " too slow for tanh = +-1";
    tau_f(i) = kFc * std::tanh(qdot(i) / kEps);
  }
  const Eigen::Matrix<double, 6, 1> f = J.transpose().lu().solve(tau_f);  // J^-T tau_f
  Eigen::Matrix<double, 6, 1> e_pred;
  for (int i = 0; i < 3; ++i) e_pred(i) = f(i) / (30000 + 300 * 20);
  for (int i = 3; i < 6; ++i) e_pred(i) = f(i) / (20000 + 50 * 20);

  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> e(e_sim.data());
  ASSERT_GT(e_pred.head<3>().norm(), 5e-4);  // millimetres, as the stiffness says
  EXPECT_LE((e.head<3>() - e_pred.head<3>()).norm(), 0.06 * e_pred.head<3>().norm())
      << "simulated " << e.transpose() << "\npredicted " << e_pred.transpose();
  EXPECT_LE((e.tail<3>() - e_pred.tail<3>()).norm(), 0.06 * e_pred.norm());
}

// The same motion with the plant's friction given to the controller (`controller_model.friction`)
// and the true velocity: (37) then cancels tau_f exactly, and e_d keeps only the integration
// error, orders of magnitude below the millimetres above.
TEST(ArmFriction, KnownFrictionIsCancelled) {
  nlohmann::json j = coulomb_scenario();
  j["controller_model"] = {{"type", "manipulator"}, {"friction", j["system"]["friction"]}};
  const RunResult r = simulate(scenario(j));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::vector<double> e = last_row_errors(r);
  double n = 0;
  for (int i = 0; i < 3; ++i) n += e[i] * e[i];
  EXPECT_LT(std::sqrt(n), 1e-6);
}

nlohmann::json shipped(const char* name) {
  std::ifstream in(std::string(OFC_SOURCE_DIR) + "/configs/" + name);
  return nlohmann::json::parse(in);
}

// The default controller model of an arm is the plant's robot file without friction: a model that
// compensates nothing, distinct from the plant, which keeps the file's friction.
TEST(ArmFriction, DefaultControllerModelCompensatesNothing) {
  const scenario::Scenario sc =
      io::parse_scenario(shipped("manipulator_output_feedback.json"), OFC_SOURCE_DIR "/configs/manipulator_output_feedback.json");
  ASSERT_FALSE(sc.controller_model.has_value());
  const scenario::Setup st = build_setup(sc);
  ASSERT_NE(st.model.get(), st.plant.get());
  const auto& plant = dynamic_cast<const systems::Manipulator&>(*st.plant);
  const auto& model = dynamic_cast<const systems::Manipulator&>(*st.model);
  ASSERT_GT(plant.friction().Fc.maxCoeff(), 0.0);  // the shipped plant has friction to hide
  EXPECT_EQ(model.friction().Fv.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(model.friction().Fc.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(model.friction().Fs.cwiseAbs().maxCoeff(), 0.0);

  auto point = st.model->make_point();
  std::vector<double> y(st.s0.data(), st.s0.data() + 6);
  st.model->evaluate(y.data(), *point);
  Vec v(6), f;
  v << 0.3, -0.2, 0.1, 0.5, -0.4, 0.6;
  st.model->compensation(*point, v, f);
  EXPECT_EQ(f.cwiseAbs().maxCoeff(), 0.0);
  // The plant object, used as a model, would have compensated: the test can tell the two apart.
  auto plant_point = st.plant->make_point();
  st.plant->evaluate(y.data(), *plant_point);
  st.plant->compensation(*plant_point, v, f);
  EXPECT_GT(f.cwiseAbs().maxCoeff(), 1.0);
}

// README defaults table, row `controller_model` (arm): no block and `{"type": "manipulator"}`
// are the same controller, so the same run bit for bit.
TEST(ArmFriction, NoControllerModelBlockEqualsTheExplicitDefault) {
  nlohmann::json j = shipped("manipulator_output_feedback.json");
  j["system"]["model"] = kRobot;
  j["simulation"]["t_final"] = 0.3;
  const RunResult a = simulate(scenario(j));
  j["controller_model"] = {{"type", "manipulator"}};
  const RunResult b = simulate(scenario(j));
  ASSERT_TRUE(a.ok() && b.ok()) << a.status << " / " << b.status;
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.metrics.chatter, b.metrics.chatter);
}

}  // namespace
}  // namespace ofc::simulation
