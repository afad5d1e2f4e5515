// Scenario contract (docs/reference/scenario.md): every bad input is an InputError whose message names the file, the
// key path and what was expected; good input parses to the stated defaults.
#include "io/scenario.hpp"

#include <gtest/gtest.h>

#include "scenario/assembly.hpp"
#include "support/scenarios.hpp"

namespace ofc::io {
namespace {

using nlohmann::json;
using scenario::Scenario;

/// Parse and build (some checks need the system's block structure); return the error message.
std::string error_of(const json& j) {
  try {
    const Scenario sc = test::scenario_from(j);
    scenario::build_setup(sc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* what;
  std::function<void(json&)> mutate;
  const char* key;       // key path the message must name
  const char* expected;  // words the message must contain
};

TEST(Scenario, BadInputNamesFileKeyAndExpectation) {
  const std::vector<BadCase> cases = {
      {"negative gain", [](json& j) { j["controller"]["Kp"] = -1600; }, "controller.Kp", "positive"},
      {"zero gain block",
       [](json& j) {
         j["controller"]["Lv"] = {{"attitude", 0}};
       },
       "controller.Lv.attitude", "positive"},
      {"position block without positions",
       [](json& j) {
         j["controller"]["Kv"] = {{"position", 1}, {"attitude", 2}};
       },
       "controller.Kv.position", "n = 0"},
      {"zero axis",
       [](json& j) {
         j["trajectory"]["attitude"][0]["axis"] = {0, 0, 0};
       },
       "trajectory.attitude[0].axis", "non-zero"},
      {"non-unit quaternion",
       [](json& j) {
         j["trajectory"]["attitude"][0]["start"] = {1, 0.1, 0, 0};
       },
       "trajectory.attitude[0].start", "unit quaternion"},
      {"negative period", [](json& j) { j["sampling"]["period"] = -0.005; }, "sampling.period", "non-negative"},
      {"negative rtol", [](json& j) { j["simulation"]["rtol"] = -1e-8; }, "simulation.rtol", "positive"},
      {"zero atol", [](json& j) { j["simulation"]["atol"] = 0; }, "simulation.atol", "positive"},
      {"unknown key", [](json& j) { j["controller"]["Kd"] = 3; }, "controller.Kd", "unknown key"},
      {"unknown top key", [](json& j) { j["solver"] = 1; }, "solver", "unknown key"},
      {"missing key", [](json& j) { j["controller"].erase("Lp"); }, "controller.Lp", "missing"},
      {"wrong type", [](json& j) { j["controller"]["Kv"] = "35"; }, "controller.Kv", "positive number"},
      {"non-PD inertia",
       [](json& j) {
         j["system"]["inertia"] = {1.0, -0.63, 0.85};
       },
       "system.inertia", "positive-definite"},
      {"non-symmetric inertia",
       [](json& j) {
         j["system"]["inertia"] = {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}};
       },
       "system.inertia", "symmetric"},
      {"unknown system", [](json& j) { j["system"]["type"] = "quadrotor"; }, "system.type", "rigid_body"},
      {"two attitudes for one body", [](json& j) { j["trajectory"]["attitude"].push_back(j["trajectory"]["attitude"][0]); },
       "trajectory.attitude", "one per body"},
      {"attitude error too large",
       [](json& j) {
         j["initial"]["attitude_error"] = {{0.9, 0.9, 0}};
       },
       "initial.attitude_error", "norm below 1"},
      {"bits out of range", [](json& j) { j["sensor"]["bits"] = 99; }, "sensor.bits", "bits"},
      {"bad range",
       [](json& j) {
         j["sensor"]["range"] = {1, -1};
       },
       "sensor.range", "hi > lo"},
      {"filter without tau",
       [](json& j) {
         j["controller"] = {{"type", "passivity"}, {"velocity", "quaternion_filter"}, {"Kp", 1}, {"Kv", 1}, {"Lambda_d", 1}};
       },
       "controller.filter_tau", "missing"},
      {"difference in continuous time",
       [](json& j) {
         j["sampling"]["period"] = 0;
         j["controller"] = {{"type", "passivity"}, {"velocity", "difference"}, {"Kp", 1}, {"Kv", 1}, {"Lambda_d", 1}};
       },
       "controller.velocity", "sampling.period > 0"},
      {"bad integrator", [](json& j) { j["simulation"]["integrator"] = "euler"; }, "simulation.integrator", "cvode"},
      {"bad ERK order", [](json& j) { j["simulation"]["order"] = 9; }, "simulation.order", "between 2 and 8"},
      {"controller model of other bodies",
       [](json& j) {
         j["controller_model"] = {{"type", "rigid_bodies"}, {"bodies", json::array()}};
       },
       "controller_model", ""},
  };
  for (const auto& c : cases) {
    json j = test::spacecraft_scenario();
    c.mutate(j);
    const std::string msg = error_of(j);
    EXPECT_NE(msg.find("/tmp/ofc_test/scenario.json: "), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(Scenario, PaperCaseParsesWithDefaults) {
  json j = test::spacecraft_scenario();
  j.erase("simulation");
  const Scenario sc = test::scenario_from(j);
  EXPECT_EQ(sc.system.type, scenario::SystemType::rigid_body);
  EXPECT_EQ(sc.simulation.integrator, simulation::Method::cvode_adams);  // CVODE, Adams by default
  EXPECT_EQ(sc.simulation.rtol, 1e-8);
  EXPECT_EQ(sc.simulation.atol, 1e-10);
  EXPECT_EQ(sc.simulation.log_every, 1);
  EXPECT_FALSE(sc.simulation.t_final.has_value());
  const auto st = scenario::build_setup(sc);
  EXPECT_DOUBLE_EQ(st.options.t_final, 3.0);  // duration + 1
  // A quaternion within 1e-3 of unit norm is normalised, not rejected.
  j["trajectory"]["attitude"][0]["start"] = {1.0005, 0, 0, 0};
  EXPECT_NEAR(test::scenario_from(j).trajectory.attitude[0].start->eta, 1.0, 1e-15);
}

TEST(Scenario, InitialAttitudeErrorIsReproduced) {
  // initial.attitude_error sets eps of Q^-1 * Q_d(0), with eta > 0.
  const Scenario sc = test::scenario_from(test::spacecraft_scenario());
  const auto st = scenario::build_setup(sc);
  const Quaternion Q = Quaternion::from_vector(st.s0.head<4>());
  trajectory::DesiredState d;
  st.motion->evaluate(0.0, d);
  const Quaternion err = Q.inverse() * d.X_d.Q[0];
  EXPECT_GT(err.eta, 0.0);
  EXPECT_LT((err.eps - Vector3d(-0.0044, -0.0022, -0.0009)).norm(), 1e-15);
}

}  // namespace
}  // namespace ofc::io

namespace ofc::io {
namespace {

TEST(Scenario, ControllerModelInheritsTranslationAndMassesOfThePlant) {
  nlohmann::json j = test::spacecraft_scenario();
  j["system"] = nlohmann::json::parse(R"({"type": "rigid_bodies", "translation": true,
      "bodies": [{"inertia": [1, 2, 3], "mass": 50}, {"inertia": [2, 2, 2], "mass": 80}]})");
  j["controller_model"] = nlohmann::json::parse(R"({"type": "rigid_bodies",
      "bodies": [{"inertia": [1.4, 2.8, 4.2]}, {"inertia": [2, 2, 2], "mass": 70}]})");
  j["trajectory"]["attitude"].push_back(j["trajectory"]["attitude"][0]);
  j.erase("initial");
  j.erase("sensor");
  const auto st = scenario::build_setup(test::scenario_from(j));
  const auto point = st.model->make_point();
  st.model->evaluate(st.s0.data(), *point);
  EXPECT_EQ(st.model->layout().n, 6);      // translation inherited
  EXPECT_DOUBLE_EQ(point->M(0, 0), 50.0);  // mass inherited
  EXPECT_DOUBLE_EQ(point->M(3, 3), 70.0);  // mass given
  EXPECT_DOUBLE_EQ(point->M(6, 6), 1.4);   // the model's own inertia
  // Saying the opposite of the plant is still an error.
  j["controller_model"]["translation"] = false;
  EXPECT_THROW(scenario::build_setup(test::scenario_from(j)), InputError);
}

}  // namespace
}  // namespace ofc::io
