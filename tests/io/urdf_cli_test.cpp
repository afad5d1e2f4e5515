// URDF robots and joint space through the real binary: a bad URDF named by a scenario ends ofc
// with status 2 and a message naming the URDF, the line and the element; operational space with
// a 7-joint arm and joint-space keys of the wrong size are refused naming the key; a good URDF
// with ignored tags runs and says what it ignored.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_ofc.hpp"
#include "support/source_tree.hpp"

namespace {

using nlohmann::json;
using ofc::test::read_text;
using ofc::test::run_ofc;
using ofc::test::write_text;

class UrdfCli : public ofc::test::CliTest {
 protected:
  /// The joint-space scenario of the Panda preset with `model` as its robot, t_final short.
  json joint_scenario(const std::string& model) {
    json j = json::parse(read_text(ofc::test::source_file("configs/panda_joint_output_feedback.json")));
    j["system"]["model"] = model;
    j["simulation"]["t_final"] = 0.01;
    return j;
  }
  ofc::test::Process simulate(const json& j) {
    const std::string s = write_scenario(j);
    return run_ofc("simulate '" + s + "' --csv '" + path("out.csv") + "' --metrics '" + path("m.json") + "' -q");
  }
};

const char* kArm = R"(<robot name="r"><link name="b"/>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)";

TEST_F(UrdfCli, BadUrdfEndsWithStatusTwoNamingFileLineAndElement) {
  struct Case {
    std::string text, expect;
  };
  const std::string f = path("bad.urdf");
  const std::vector<Case> cases = {
      {"<robot name=\"r\"><link name=\"b\">\n</robot>", f + ":1: (XML)"},          // not XML: the unclosed <link> on line 1
      {std::string(kArm) + "<link name=\"l1\"/>\n</robot>", f + ":3: link 'l1'"},  // no inertial
      {std::string(kArm) +
           R"(<link name="l1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="s" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
<link name="l2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)",
       f + ":4: joint 's'"},  // prismatic
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expect);
    write_text(f, c.text);
    const auto p = simulate(joint_scenario(f));
    EXPECT_EQ(p.status, 2) << p.output;
    EXPECT_NE(p.output.find("ofc: error: " + c.expect), std::string::npos) << p.output;
    EXPECT_FALSE(std::filesystem::exists(path("out.csv")));
  }
}

TEST_F(UrdfCli, OperationalSpaceNeedsSixJointsAndJointKeysNeedTheRightSize) {
  json j = joint_scenario(ofc::test::source_file("configs/robots/panda.urdf"));
  j["system"].erase("space");
  auto p = simulate(j);
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("system.space"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("7 joints"), std::string::npos) << p.output;

  j = joint_scenario(ofc::test::source_file("configs/robots/panda.urdf"));
  j["trajectory"]["joints"]["goal"] = {0.0, 0.1};
  p = simulate(j);
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("trajectory.joints.goal: expected 7 numbers"), std::string::npos) << p.output;

  j = joint_scenario(ofc::test::source_file("configs/robots/panda.urdf"));
  j["trajectory"]["joints"]["goal"] = {0.0, 0.0, 0.0, 0.5, 0.0, 1.0, 0.0};  // q4 = 0.5 beyond its upper limit -0.0698
  p = simulate(j);
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("panda_joint4"), std::string::npos) << p.output;
}

TEST_F(UrdfCli, IgnoredTagsArePrintedAndTheRunGoesOn) {
  const std::string f = path("arm.urdf");
  std::string text = read_text(ofc::test::source_file("configs/robots/panda.urdf"));
  text.replace(text.rfind("</robot>"), 8, "<transmission name=\"t\"><type>x</type></transmission>\n</robot>");
  write_text(f, text);
  write_text(path("arm.robot.json"), read_text(ofc::test::source_file("configs/robots/panda.robot.json")));
  json j = joint_scenario(f);
  const std::string s = write_scenario(j);
  const auto p = run_ofc("simulate '" + s + "' --csv '" + path("out.csv") + "' --metrics '" + path("m.json") + "'");
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_NE(p.output.find("<transmission> ignored"), std::string::npos) << p.output;
}

}  // namespace
