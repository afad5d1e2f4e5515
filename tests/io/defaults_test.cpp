// Every row of the README's defaults table ("Writing a scenario"), by its observable consequence:
// a scenario that omits a key runs exactly like one that writes the stated default (bit for bit:
// the same arithmetic), and differently from one that writes another value (so the comparison can
// fail). Not here: `controller_model` for the arm (tests/simulation/friction_default_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <fstream>

#include "io/input_error.hpp"
#include "scenario/assembly.hpp"
#include "support/comau_proxy.hpp"
#include "support/scenarios.hpp"

namespace ofc::io {
namespace {

using nlohmann::json;
using scenario::Scenario;
constexpr double kPi = 3.14159265358979323846;

simulation::RunResult run(const json& j, const std::string& file = "/tmp/ofc_test/scenario.json") {
  simulation::RunResult r = scenario::simulate(test::scenario_from(j, file));
  EXPECT_TRUE(r.ok()) << r.status;
  return r;
}

/// The paper's spacecraft, 1 s (enough for every comparison; each run takes a few ms).
json spacecraft() {
  json j = test::spacecraft_scenario();
  j["simulation"]["t_final"] = 1.0;
  return j;
}

const std::string kArmFile = std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json";

/// The paper's arm without the plant's stick-slip friction, 20 ms, exact sensor unless set.
json arm() {
  json j = json::parse(std::ifstream(kArmFile));
  j["system"]["friction"] = "none";
  j.erase("sensor");
  j["simulation"]["t_final"] = 0.02;
  return j;
}

/// Omitting `key` of `block` gives the same run as writing `value`; writing `other` does not.
void expect_default(json j, const std::string& block, const std::string& key, const json& value, const json& other,
                    const std::string& file = "/tmp/ofc_test/scenario.json") {
  SCOPED_TRACE(block + "." + key);
  j[block].erase(key);
  const auto omitted = run(j, file);
  j[block][key] = value;
  const auto written = run(j, file);
  j[block][key] = other;
  const auto changed = run(j, file);
  EXPECT_EQ(omitted.columns, written.columns);
  EXPECT_EQ(omitted.data, written.data);
  EXPECT_NE(omitted.data, changed.data);
}

TEST(Defaults, ControllerModelIsThePlantItself) {
  // No controller_model: the controller knows the plant exactly, the same run as a model block
  // that repeats the plant's inertia, and another run than the paper's 40% error.
  json j = spacecraft();
  const json paper_model = j["controller_model"];
  j.erase("controller_model");
  const auto absent = run(j);
  j["controller_model"] = {{"inertia", {1.0, 0.63, 0.85}}};
  EXPECT_EQ(absent.data, run(j).data);
  j["controller_model"] = paper_model;
  EXPECT_NE(absent.data, run(j).data);
}

TEST(Defaults, RigidBodiesControllerModelInheritsTranslationAndMasses) {
  // A rigid_bodies model block without `translation` and masses runs as one that repeats them.
  json j = json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/formation_two_spacecraft.json"));
  j.erase("sensor");
  j["simulation"]["t_final"] = 0.5;
  json& bodies = j["controller_model"]["bodies"];
  j["controller_model"].erase("translation");
  for (json& b : bodies) b.erase("mass");
  const auto inherited = run(j);
  j["controller_model"]["translation"] = true;
  bodies[0]["mass"] = 50.0;
  bodies[1]["mass"] = 80.0;
  EXPECT_EQ(inherited.data, run(j).data);
  bodies[0]["mass"] = 55.0;
  EXPECT_NE(inherited.data, run(j).data);
}

TEST(Defaults, NoSamplingMeansContinuousTimeAndTheSensorIsIgnoredWithAWarning) {
  // Without `sampling` the run is continuous: rows every log_period = 1 ms, and the same run as
  // sampling.period = 0. A sensor block is then ignored (exact measurements) with a warning.
  json j = spacecraft();
  j.erase("sampling");
  const Scenario sc = test::scenario_from(j);
  EXPECT_EQ(sc.period, 0.0);
  ASSERT_EQ(sc.warnings.size(), 1u);
  EXPECT_NE(sc.warnings[0].find("sensor: ignored in continuous time"), std::string::npos) << sc.warnings[0];
  const auto r = run(j);
  ASSERT_EQ(r.row_count(), 1001u);  // t = 0, 0.001, ..., 1
  EXPECT_NEAR(r.data[r.columns.size()], 0.001, 1e-15);
  json zero = j;
  zero["sampling"] = {{"period", 0.0}};
  EXPECT_EQ(r.data, run(zero).data);
  json exact = j;
  exact.erase("sensor");
  EXPECT_EQ(r.data, run(exact).data);
  EXPECT_TRUE(test::scenario_from(exact).warnings.empty());
  json sampled = j;
  sampled["sampling"] = {{"period", 0.005}};
  EXPECT_NE(run(sampled).row_count(), r.row_count());
}

TEST(Defaults, NoSensorMeansExactMeasurements) {
  // An exact sensor (no noise, no quantiser) measures y = x: the same run as no sensor block;
  // the paper's sensor gives another.
  json j = spacecraft();
  const json paper_sensor = j["sensor"];
  j.erase("sensor");
  const auto absent = run(j);
  j["sensor"] = {{"seed", 5}};
  EXPECT_EQ(absent.data, run(j).data);
  j["sensor"] = paper_sensor;
  EXPECT_NE(absent.data, run(j).data);
}

TEST(Defaults, SensorSeedIsZero) {
  json j = spacecraft();
  j["sensor"] = {{"noise_power", 1e-12}, {"bits", 12}, {"seed", 0}};
  expect_default(j, "sensor", "seed", 0, 1);
}

TEST(Defaults, SensorRangeIsPlusMinusOneForQuaternionChannels) {
  json j = spacecraft();
  j["sensor"] = {{"bits", 10}, {"seed", 1}};
  expect_default(j, "sensor", "range", json{-1, 1}, json{-2, 2});
}

TEST(Defaults, SensorRangeIsPlusMinusPiForJoints) {
  // 16-bit encoders over [-pi, pi] per joint: the channels say so, and a run without `range`
  // equals one with it (a range of [-4, 4] quantises with another step).
  json j = arm();
  j["sensor"] = {{"bits", 16}, {"seed", 1}};
  const auto st = scenario::build_setup(test::scenario_from(j, kArmFile));
  ASSERT_EQ(st.sensor->channel_count(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(st.sensor->channel(i).lo, -kPi) << i;
    EXPECT_EQ(st.sensor->channel(i).hi, kPi) << i;
  }
  expect_default(j, "sensor", "range", json{-kPi, kPi}, json{-4, 4}, kArmFile);
}

TEST(Defaults, IntegratorIsCvodeAdamsAndErkIsOrderFour) {
  json j = spacecraft();
  j["simulation"].erase("integrator");
  expect_default(j, "simulation", "integrator", "cvode", "arkode_erk");
  expect_default(j, "simulation", "method", "adams", "bdf");
  j["simulation"]["integrator"] = "arkode_erk";
  expect_default(j, "simulation", "order", 4, 3);
}

TEST(Defaults, FinalTimeIsDurationPlusOne) {
  // duration 2 s: rows t = 0, 0.005, ..., 3 s; the same as t_final = 3, unlike t_final = 2.5.
  json j = test::spacecraft_scenario();
  expect_default(j, "simulation", "t_final", 3.0, 2.5);
  j["simulation"].erase("t_final");
  const auto r = run(j);
  ASSERT_EQ(r.row_count(), 601u);
  EXPECT_NEAR(r.data[600 * r.columns.size()], 3.0, 1e-12);
}

TEST(Defaults, TolerancesAreOneEMinusEightAndTen) {
  json j = spacecraft();
  j.erase("sensor");  // exact measurements, so the tolerance change shows in every digit
  expect_default(j, "simulation", "rtol", 1e-8, 1e-6);
  expect_default(j, "simulation", "atol", 1e-10, 1e-6);
}

TEST(Defaults, LoggingIsEverySampleAndEveryMillisecond) {
  // Sampled: every sample (201 rows over 1 s at 5 ms); continuous: every 1 ms.
  json j = spacecraft();
  expect_default(j, "simulation", "log_every", 1, 2);
  EXPECT_EQ(run(j).row_count(), 201u);
  j["sampling"]["period"] = 0.0;
  j.erase("sensor");
  expect_default(j, "simulation", "log_period", 0.001, 0.002);
}

TEST(Defaults, MaxStepIsUnlimited) {
  json j = spacecraft();
  j.erase("sensor");
  expect_default(j, "simulation", "max_step", 0.0, 1e-4);
}

/// The wrist angle q5 near the singularity q5 = 0 at which sigma_min(J) equals `sigma` (rest
/// pose otherwise), by bisection on the exact SVD (sigma_min grows monotonically with |q5| there).
Vector6d pose_with_sigma(const test::DhKinematics& kin, Vector6d q, double sigma) {
  double lo = 0.0, hi = 0.05;
  for (int k = 0; k < 60; ++k) {
    q(4) = 0.5 * (lo + hi);
    (Eigen::JacobiSVD<Matrix6d>(kin.J(q)).singularValues()(5) < sigma ? lo : hi) = q(4);
  }
  return q;
}

TEST(Defaults, MinSingularValueIsOneEMinusThree) {
  // The arm started where sigma_min(J) = 0.9e-3 ends at once with `singularity at t=0`, unless the
  // threshold is lowered; started at 1.1e-3 it runs (the motion starts at rest, so sigma_min stays
  // within a few percent of its start over 2 ms).
  json j = arm();
  j["simulation"]["t_final"] = 0.002;
  const Scenario sc = test::scenario_from(j, kArmFile);
  const auto st = scenario::build_setup(sc);
  EXPECT_EQ(st.options.min_singular_value, 1e-3);
  const test::ComauProxy comau = test::comau_proxy();
  const test::DhKinematics& kin = comau.kinematics;
  const Vector6d q_rest = comau.q_rest;
  for (const double sigma : {0.9e-3, 1.1e-3}) {
    const Vector6d q = pose_with_sigma(kin, q_rest, sigma);
    j["initial"] = {{"q", std::vector<double>(q.data(), q.data() + 6)}};
    const auto r = scenario::simulate(test::scenario_from(j, kArmFile));
    if (sigma < 1e-3) {
      EXPECT_EQ(r.status.rfind("singularity at t=0", 0), 0u) << r.status;
      json lowered = j;
      lowered["simulation"]["min_singular_value"] = 0.5e-3;
      EXPECT_TRUE(scenario::simulate(test::scenario_from(lowered, kArmFile)).ok());
    } else {
      EXPECT_TRUE(r.ok()) << r.status;
    }
  }
}

TEST(Defaults, FreeBodyStartsAtTheIdentityOnItsDesiredMotionAtRest) {
  // trajectory.attitude[0].start [1, 0, 0, 0], and without `initial` the body starts on the
  // desired motion (e_d(0) = 0) at rest.
  json j = spacecraft();
  expect_default(j, "initial", "attitude_error", json{{0, 0, 0}}, json{{0.01, 0, 0}});
  json& att = j["trajectory"]["attitude"][0];
  att.erase("start");
  const auto r1 = run(j);
  att["start"] = {1, 0, 0, 0};
  EXPECT_EQ(r1.data, run(j).data);
  att["start"] = {0, 1, 0, 0};
  EXPECT_NE(r1.data, run(j).data);
  j.erase("initial");
  j.erase("sensor");
  const auto st = scenario::build_setup(test::scenario_from(j));
  const auto r = run(j);
  for (int c = 1; c <= 3; ++c) EXPECT_EQ(r.data[c], 0.0) << "ed_" << c << "(0)";  // on the motion
  EXPECT_EQ(st.s0.tail(3), Vector3d::Zero());                                     // at rest
}

TEST(Defaults, TranslatingBodiesStartTheirLineAtTheInitialPosition) {
  // rigid_bodies with translation: without trajectory.position.start the line starts at the
  // initial positions, so x~_d(0) = 0; the same run as a start equal to those positions.
  json j = json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/formation_two_spacecraft.json"));
  j.erase("sensor");
  j["simulation"]["t_final"] = 0.5;
  json initial_positions = json::array();
  for (const json& p : j["initial"]["position"])
    for (const json& x : p) initial_positions.push_back(x);
  const json config_start = j["trajectory"]["position"]["start"];
  j["trajectory"]["position"].erase("start");
  const auto r = run(j);
  for (int c = 1; c <= 6; ++c) EXPECT_EQ(r.data[c], 0.0) << "ed_" << c << "(0)";
  j["trajectory"]["position"]["start"] = initial_positions;
  EXPECT_EQ(r.data, run(j).data);
  j["trajectory"]["position"]["start"] = config_start;
  EXPECT_NE(r.data, run(j).data);
}

TEST(Defaults, ArmStartsAtRestInItsRestPoseOnAMotionFromTheInitialFlangePose) {
  // No `initial`: the robot file's rest_configuration at rest. No position/attitude `start`: the
  // motion starts at FK(q(0)), so e_d(0) = 0 (round-off of one FK evaluation, 1e-15), and the
  // same run as writing q(0) = rest and the rest pose's flange position as the start.
  json j = arm();
  const json robot = json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  const auto st = scenario::build_setup(test::scenario_from(j, kArmFile));
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(st.s0(i), robot["rest_configuration"]["q_dh_rad"][i].get<double>()) << "q_" << i + 1;
    EXPECT_EQ(st.s0(6 + i), 0.0) << "qdot_" << i + 1;
  }
  const auto r = run(j, kArmFile);
  for (int c = 1; c <= 6; ++c) EXPECT_NEAR(r.data[c], 0.0, 1e-15) << "ed_" << c << "(0)";
  json explicit_initial = j;
  explicit_initial["initial"] = {{"q", robot["rest_configuration"]["q_dh_rad"]}, {"qdot", {0, 0, 0, 0, 0, 0}}};
  EXPECT_EQ(r.data, run(explicit_initial, kArmFile).data);
  json moved = j;
  moved["trajectory"]["position"]["start"] = {0.5, 0.0, 1.2};
  EXPECT_NE(r.data, run(moved, kArmFile).data);
}

}  // namespace
}  // namespace ofc::io
