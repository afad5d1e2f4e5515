// Knobs index what the assembled plant has, on every system type: the sizes are the models'
// own (counted here from the models' definitions, not asked of the code): the spacecraft has 4
// coordinates (one quaternion) and 3 torques; two translating spacecraft 14 coordinates
// (2 x (3 + 4)) and 12 commands (2 x (3 + 3)); the DH arm and the UR5e URDF in operational space
// 6 joint angles and 6 torques; the Panda (configs/robots/panda.urdf) 7 and 7. An index one
// below each count is a knob and reads back what it set; the count itself (and count + 5) is
// refused when the knob is compiled, naming the index (not the value) and the count.
//
// Broken on purpose to see these fail: knob_signals.cpp's actuator_limits with the old
// `count = 6` for every arm (PandaLimitSevenIsAKnob... and the joint_space_arm cases failed,
// `actuator.limit[6]` refused), and index_beyond printing the count instead of the index (the
// "got count + 5" checks failed).
#include <gtest/gtest.h>

#include <fstream>

#include "io/scenario.hpp"
#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "support/scenarios.hpp"

namespace ofc::scenario {
namespace {

using nlohmann::json;

const std::string kConfigs = std::string(OFC_SOURCE_DIR) + "/configs/";

json config(const std::string& name) {
  std::ifstream f(kConfigs + name);
  return json::parse(f);
}

/// A base of each system type, with an actuator block of one limit for every channel (so that
/// `actuator.limit[i]` widens it) and a sensor noise_std of one value.
struct SystemCase {
  const char* label;
  json doc;
  int coordinates, commands, bodies, joints;
};

std::vector<SystemCase> system_cases() {
  json ur5e = config("manipulator_output_feedback.json");
  ur5e["system"]["model"] = "robots/ur5e.urdf";  // a URDF arm in operational space
  std::vector<SystemCase> c{
      {"rigid_body", test::spacecraft_scenario(0.1), 4, 3, 1, 0},
      {"rigid_bodies", config("formation_two_spacecraft.json"), 14, 12, 2, 0},
      {"dh_arm", config("manipulator_output_feedback.json"), 6, 6, 0, 6},
      {"urdf_arm", ur5e, 6, 6, 0, 6},
      {"joint_space_arm", config("panda_joint_output_feedback.json"), 7, 7, 0, 7},
  };
  for (auto& s : c) {
    s.doc["actuator"] = {{"limit", 1000.0}, {"rate_limit", 1e6}};
    s.doc["sampling"] = {{"period", 0.001}};
    // One range per channel: positions have no default full scale.
    s.doc["sensor"] = {
        {"noise_std", 1e-6}, {"bits", 16}, {"range", std::vector<std::vector<double>>(s.coordinates, {-4.0, 4.0})}, {"seed", 1}};
  }
  return c;
}

Scenario parse(const SystemCase& c) { return io::parse_scenario(c.doc, kConfigs + "x.json"); }

/// The InputError of compiling `path` on `base`; fails the test when it compiles.
std::string refusal(const std::string& path, const Scenario& base) {
  try {
    Knob::compile(path, base);
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), path);
    return e.what();
  }
  ADD_FAILURE() << path << " compiled";
  return {};
}

TEST(KnobSizes, AnIndexBelowEachCountIsAKnobAndTheCountIsRefusedNamingTheIndex) {
  for (const SystemCase& c : system_cases()) {
    SCOPED_TRACE(c.label);
    const Scenario base = parse(c);
    struct Indexed {
      std::string list;
      int count;
    };
    std::vector<Indexed> lists{{"actuator.limit", c.commands},
                               {"actuator.rate_limit", c.commands},
                               {"sensor.noise_std", c.coordinates},
                               {"sensor.bits", c.coordinates}};
    if (c.joints > 0) lists.push_back({"initial.q", c.joints});
    if (c.joints > 0) lists.push_back({"initial.qdot", c.joints});
    if (c.bodies > 0) lists.push_back({"initial.velocity", c.bodies});
    for (const Indexed& l : lists) {
      const std::string last = l.list + "[" + std::to_string(l.count - 1) + "]";
      EXPECT_NO_THROW(Knob::compile(last, base)) << last;
      for (int past : {l.count, l.count + 5}) {  // the count itself, and an index unlike any count or value
        const std::string beyond = l.list + "[" + std::to_string(past) + "]";
        const std::string what = refusal(beyond, base);
        EXPECT_NE(what.find("expected an index below " + std::to_string(l.count) + " "), std::string::npos) << what;
        EXPECT_NE(what.find("got " + std::to_string(past)), std::string::npos) << what;
      }
    }
  }
}

TEST(KnobSizes, EachIndexedKnobReadsBackWhatItSetAndNothingElse) {
  for (const SystemCase& c : system_cases()) {
    SCOPED_TRACE(c.label);
    const Scenario base = parse(c);
    const int last = c.commands - 1;
    Scenario s = base;
    Knob::compile("actuator.limit[" + std::to_string(last) + "]", base).apply(s, 7.5);
    Knob::compile("actuator.rate_limit[0]", base).apply(s, 2.5);
    Knob::compile("sensor.noise_std[" + std::to_string(c.coordinates - 1) + "]", base).apply(s, 3e-4);
    Knob::compile("sensor.bits[1]", base).apply(s, 10.0);
    ASSERT_EQ(s.actuator.limit.size(), static_cast<std::size_t>(c.commands));
    for (int i = 0; i < c.commands; ++i) EXPECT_EQ(s.actuator.limit[i], i == last ? 7.5 : 1000.0) << i;
    ASSERT_EQ(s.actuator.rate_limit.size(), static_cast<std::size_t>(c.commands));
    for (int i = 0; i < c.commands; ++i) EXPECT_EQ(s.actuator.rate_limit[i], i == 0 ? 2.5 : 1e6) << i;
    ASSERT_EQ(s.sensor.noise_std.size(), static_cast<std::size_t>(c.coordinates));
    for (int i = 0; i < c.coordinates; ++i) EXPECT_EQ(s.sensor.noise_std[i], i == c.coordinates - 1 ? 3e-4 : 1e-6) << i;
    ASSERT_EQ(s.sensor.bits.size(), static_cast<std::size_t>(c.coordinates));
    for (int i = 0; i < c.coordinates; ++i) EXPECT_EQ(s.sensor.bits[i], i == 1 ? 10 : 16) << i;
    // The assembly takes them as they were set: one limit per actuator channel of the plant.
    const Problem p = build_problem(s);
    const Instance in = build_instance(s, p);
    ASSERT_TRUE(in.options.actuator.has_value());
    ASSERT_EQ(in.options.actuator->limit.size(), static_cast<std::size_t>(c.commands));
    EXPECT_EQ(in.options.actuator->limit[last], 7.5);
    if (c.joints > 0) {
      Scenario q = base;
      Knob::compile("initial.q", base).apply(q, KnobValue::of_numbers(std::vector<double>(c.joints, 0.25)));
      Knob::compile("initial.q[" + std::to_string(c.joints - 1) + "]", base).apply(q, -0.5);
      ASSERT_TRUE(q.initial.q.has_value());
      for (int j = 0; j < c.joints; ++j) EXPECT_EQ((*q.initial.q)[j], j == c.joints - 1 ? -0.5 : 0.25) << j;
    }
    if (c.bodies > 0) {
      Scenario v = base;
      Knob::compile("initial.velocity", base)
          .apply(v, KnobValue::of_rows(std::vector<std::vector<double>>(c.bodies, {0.0, 0.0, 0.0})));
      Knob::compile("initial.velocity[" + std::to_string(c.bodies - 1) + "][2]", base).apply(v, 0.125);
      ASSERT_EQ(v.initial.velocity.size(), static_cast<std::size_t>(c.bodies));
      EXPECT_EQ(v.initial.velocity.back()(2), 0.125);
      EXPECT_EQ(v.initial.velocity.front()(2), c.bodies == 1 ? 0.125 : 0.0);
    }
  }
}

TEST(KnobSizes, PandaLimitSevenIsAKnobOfItsSeventhTorque) {
  // The issue's case: `actuator.limit[6]` of the 7-joint Panda (refused before: "expected an
  // index below 6, got 12", the value printed for the index).
  const SystemCase c = system_cases().back();
  const Scenario base = parse(c);
  Scenario s = base;
  Knob::compile("actuator.limit[6]", base).apply(s, 12.0);
  ASSERT_EQ(s.actuator.limit.size(), 7u);
  EXPECT_EQ(s.actuator.limit[6], 12.0);
  const std::string what = refusal("actuator.limit[12]", base);
  EXPECT_NE(what.find("expected an index below 7 (7 actuator channels), got 12"), std::string::npos) << what;
}

TEST(KnobSizes, FrictionOfOneJointIsOfASixJointArmOnly) {
  for (const SystemCase& c : system_cases()) {
    SCOPED_TRACE(c.label);
    const Scenario base = parse(c);
    if (c.joints == 6) {
      Scenario s = base;
      Knob::compile("system.friction.Fv[5]", base).apply(s, 0.75);
      EXPECT_EQ(s.system.friction.Fv[5], 0.75);
      const std::string what = refusal("system.friction.Fv[6]", base);
      EXPECT_NE(what.find("expected an index below 6 (6 joints), got 6"), std::string::npos) << what;
    } else {
      refusal("system.friction.Fv[0]", base);  // free bodies: none; the Panda: in its robot files only
    }
  }
}

TEST(KnobSizes, GainBlocksFollowTheLayout) {
  // Operational space: n = 3, l = 1; joint space: n = 7, l = 0; two translating bodies: n = 6, l = 2.
  const auto cases = system_cases();
  EXPECT_NO_THROW(Knob::compile("controller.Kp.position[2]", parse(cases[2])));
  EXPECT_NE(refusal("controller.Kp.position[3]", parse(cases[2])).find("got 3"), std::string::npos);
  EXPECT_NO_THROW(Knob::compile("controller.Kp.position[6]", parse(cases[4])));
  EXPECT_NE(refusal("controller.Kp.position[7]", parse(cases[4])).find("expected an index below 7"), std::string::npos);
  EXPECT_NO_THROW(Knob::compile("controller.Lv.attitude[1]", parse(cases[1])));
  EXPECT_NE(refusal("controller.Lv.attitude[2]", parse(cases[1])).find("got 2"), std::string::npos);
}

}  // namespace
}  // namespace ofc::scenario
