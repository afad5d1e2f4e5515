// Knobs against the scenario reader, an independent route to the same spec: a value set by a knob
// on the typed base must give the run that the reader gives for the base document with that
// value written at the same path (io::apply_override, then io::parse_scenario). Runs are
// deterministic, so the two must agree bit for bit; a knob that writes the wrong field, misses a
// derived quantity (the sensor channels of a new period) or a default (the arm's friction)
// changes the metrics. Plus the Problem/Instance classification and the errors.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/scenario.hpp"
#include "io/sweep_file.hpp"
#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "support/scenarios.hpp"

namespace ofc::scenario {
namespace {

using nlohmann::json;

json read(const std::string& name) {
  std::ifstream f(std::string(OFC_SOURCE_DIR) + "/configs/" + name);
  return json::parse(f);
}

const std::string kConfigFile = std::string(OFC_SOURCE_DIR) + "/configs/x.json";  // robot paths resolve against configs/

/// The metrics of a short run of `sc` (Problem and Instance assembled from it).
simulation::Metrics short_run(Scenario sc, double t_final) {
  sc.simulation.t_final = t_final;
  const Problem p = build_problem(sc);
  Instance in = build_instance(sc, p);
  in.options.keep_rows = false;
  const simulation::RunResult r = run(p, in);
  EXPECT_TRUE(r.ok()) << r.status;
  return r.metrics;
}

struct Case {
  const char* config;
  const char* path;
  json value;
  bool touches_problem;
};

class KnobAgreesWithTheReader : public ::testing::TestWithParam<Case> {};

TEST_P(KnobAgreesWithTheReader, SameRunBitForBit) {
  const Case& c = GetParam();
  json doc = read(c.config);
  const Scenario base = io::parse_scenario(doc, kConfigFile);
  const bool has_position = base.has_position();

  Scenario by_knob = base;
  const Knob knob = Knob::compile(c.path, base);
  EXPECT_EQ(knob.touches_problem(), c.touches_problem) << c.path;
  knob.apply(by_knob, io::sweep_value(c.value, "sweep.json", "k").value);

  io::apply_override(doc, c.path, c.value, has_position, "sweep.json", "k");
  const Scenario by_reader = io::parse_scenario(doc, kConfigFile);

  const double t = std::string(c.config).rfind("manipulator", 0) == 0 ? 0.05 : 0.3;
  const simulation::Metrics a = short_run(by_knob, t), b = short_run(by_reader, t);
  EXPECT_EQ(a.rms_att, b.rms_att) << c.path;
  EXPECT_EQ(a.chatter, b.chatter) << c.path;
  EXPECT_EQ(a.final_att, b.final_att) << c.path;
  EXPECT_EQ(a.rms_pos, b.rms_pos) << c.path;
  // And the knob did something: the base's own run differs (else the case tests nothing).
  const simulation::Metrics o = short_run(base, t);
  EXPECT_TRUE(o.rms_att != a.rms_att || o.chatter != a.chatter || o.rms_pos != a.rms_pos) << c.path << " changed nothing";
}

INSTANTIATE_TEST_SUITE_P(
    Paths, KnobAgreesWithTheReader,
    ::testing::Values(
        Case{"spacecraft_output_feedback.json", "controller.Kp", 800, false},
        Case{"spacecraft_output_feedback.json", "controller.Kp.attitude", 900, false},
        Case{"formation_two_spacecraft.json", "controller.Lv.attitude", json::array({100, 130}), false},
        Case{"spacecraft_output_feedback.json", "controller.Lambda_e", 0.02, false},
        Case{"spacecraft_output_feedback.json", "sampling.period", 0.004, false},
        Case{"spacecraft_output_feedback.json", "sensor.noise_power", 1e-9, false},
        Case{"spacecraft_output_feedback.json", "sensor.bits", 8, false},
        Case{"spacecraft_output_feedback.json", "sensor.seed", 5, false},
        Case{"spacecraft_output_feedback.json", "simulation.rtol", 1e-4, false},
        Case{"spacecraft_output_feedback.json", "simulation.integrator", "arkode_erk", false},
        Case{"spacecraft_output_feedback.json", "trajectory.duration", 1.0, true},
        Case{"spacecraft_output_feedback.json", "trajectory.attitude[0].angle", 0.9, true},
        Case{"spacecraft_output_feedback.json", "trajectory.attitude[0].axis", json::array({0, 0, 1}), true},
        Case{"spacecraft_output_feedback.json", "initial.attitude_error", json::array({json::array({0.05, 0.0, -0.02})}), false},
        Case{"spacecraft_output_feedback.json", "controller_model.inertia", json::array({1.2, 0.9, 1.0}), true},
        Case{"spacecraft_output_feedback.json", "controller_model.inertia[1]", 0.5, true},
        Case{"spacecraft_output_feedback.json", "system.inertia", json::parse("[[1, 0.1, 0], [0.1, 0.63, 0], [0, 0, 0.85]]"),
             true},
        Case{"spacecraft_passivity_filter.json", "controller.filter_tau", 0.02, false},
        Case{"spacecraft_passivity_filter.json", "controller.velocity", "true", false},
        Case{"manipulator_output_feedback.json", "controller.Kp.position", 40000, false},
        Case{"manipulator_output_feedback.json", "controller.Kv.attitude", 70, false},
        Case{"manipulator_output_feedback.json", "controller.Lambda_d.attitude", 10, false},  // written as one number
        Case{"manipulator_output_feedback.json", "sensor.bits", 10, false},
        // A friction key the scenario does not write: the others keep the robot file's values and
        // a missing Fs follows Fc (docs/reference/scenario.md).
        Case{"manipulator_output_feedback.json", "system.friction.Fc", 20.0, true},
        Case{"manipulator_output_feedback.json", "controller_model.friction.Fv", 5.0, true},
        Case{"manipulator_output_feedback.json", "initial.q", json::array({0.1, -0.3, 0.05, 0.0, 1.5, 0.1}), true},
        Case{"formation_two_spacecraft.json", "initial.velocity", json::parse("[[0.01, 0.0, 0.02], [0, -0.01, 0]]"), false},
        Case{"formation_two_spacecraft.json", "controller_model.bodies[1].mass", 150.0, true}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = std::to_string(info.index) + "_" + info.param.path;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(Knob, RefusesWhatTheReaderRefusesNamingTheBaseFileAndThePath) {
  const Scenario base = test::scenario_from(test::spacecraft_scenario(), "base.json");
  auto refused = [&](const char* path, const KnobValue& v, const char* phrase) {
    Scenario s = base;
    try {
      Knob::compile(path, base).apply(s, v);
      ADD_FAILURE() << path << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "base.json");
      EXPECT_EQ(e.key_path(), path);
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    }
  };
  refused("controller.Kp", -3.0, "positive");
  refused("controller.Lv.attitude", KnobValue::of_numbers({1, 0, 2}), "positive");
  refused("sensor.bits", 0.0, "between 1 and 52");
  refused("sensor.bits", 12.5, "between 1 and 52");
  refused("sampling.period", -1e-3, "non-negative");
  refused("controller_model.inertia", KnobValue::of_numbers({1, -1, 1}), "positive-definite");
  refused("controller.Kq", 1.0, "not a setting");
  refused("controller.Kp.position", 1.0, "no position coordinates");
  refused("system.type", 1.0, "not a setting");
  refused("controller..Kp", 1.0, "dotted path");
  refused("initial.attitude", KnobValue::of_numbers({1, 0, 0, 0}), "not both");
}

TEST(Knob, AGainWrittenAsOneNumberKeepsItsOtherBlock) {
  const Scenario base = io::parse_scenario(read("manipulator_output_feedback.json"), kConfigFile);
  ASSERT_TRUE(base.controller.Lambda_d.scalar);  // "Lambda_d": 20
  Scenario s = base;
  Knob::compile("controller.Lambda_d.attitude", base).apply(s, 7.0);
  const Problem p = build_problem(base);
  const Instance after = build_instance(s, p);
  // p = 6: the three position entries keep the file's 20, the three attitude entries are 7.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(after.gains.Lambda_d(i), 20.0);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(after.gains.Lambda_d(i), 7.0);
}

TEST(Knob, APeriodKnobRebuildsTheSensorChannelsForTheNewPeriod) {
  // noise_power P is a PSD: the per-sample standard deviation is sqrt(P / T) (docs/model.md §3).
  const Scenario base = test::scenario_from(test::spacecraft_scenario(), "base.json");
  Scenario s = base;
  Knob::compile("sampling.period", base).apply(s, 0.02);
  const Problem p = build_problem(s);
  const Instance in = build_instance(s, p);
  ASSERT_FALSE(in.channels.empty());
  EXPECT_DOUBLE_EQ(in.channels[0].noise_std, std::sqrt(1e-12 / 0.02));
  EXPECT_EQ(in.options.T, 0.02);
}

TEST(Knob, ModelScaleScalesTheControllersInertiaOnly) {
  const Scenario base = test::scenario_from(test::spacecraft_scenario(), "base.json");
  Scenario s = base;
  Knob::model_scale(base).apply(s, 2.0);
  ASSERT_TRUE(s.controller_model);
  EXPECT_EQ(s.controller_model->bodies[0].inertia(1, 1), 2.0 * 0.882);
  EXPECT_EQ(s.system.bodies[0].inertia(1, 1), 0.63);
}

}  // namespace
}  // namespace ofc::scenario
