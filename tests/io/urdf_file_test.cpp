// The URDF reader (io/urdf_file): the Comau proxy's URDF is the DH file's arm (one robot model
// from two inputs), the joint list built from DH rows is the same arm again, and bad URDFs are
// refused with the file, the line and the element.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <string>

#include "io/input_error.hpp"
#include "io/robot_file.hpp"
#include "io/urdf_file.hpp"
#include "support/chain_eval.hpp"
#include "support/max_abs.hpp"
#include "support/source_tree.hpp"

namespace ofc {
namespace {

using systems::ChainTerms;
using systems::JointVec;

/// Two joint lists of the same arm at 50 random poses: FK, J, M_q with rotors, g_q, C_q(q, a) as a
/// matrix, C_q qdot and Jdot. Tolerance 1e-12 relative: the two chains are the same arm written
/// differently (the DH table converted at load time by chain_from_dh, whose algorithms are checked
/// against KDL built from the DH rows in tests/systems; urdfdom's rpy quaternions and origins), so
/// the terms differ by round-off, ~1e-15; any difference in the model (a frame, an inertia
/// rotation) is >= 1e-4.
void expect_same_arm(const systems::RobotChain& dh, const systems::RobotChain& chain, const char* what) {
  ASSERT_EQ(chain.n(), 6);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    JointVec q(6), qd(6), a(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = 2.5 * u(rng);
      qd[j] = u(rng);
      a[j] = u(rng);
    }
    const ChainTerms d = test::chain_terms(dh, q), t = test::chain_terms(chain, q);
    EXPECT_LE((t.p_ee - d.p_ee).norm(), 1e-12) << what << " pose " << k;
    EXPECT_LE(test::max_abs(t.R_ee - d.R_ee), 1e-12) << what << " pose " << k;
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(t.J) - Eigen::MatrixXd(d.J)), 1e-12 * test::max_abs(Eigen::MatrixXd(d.J)))
        << what << " pose " << k;
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(t.M_q) - Eigen::MatrixXd(d.M_q)), 1e-12 * test::max_abs(Eigen::MatrixXd(d.M_q)))
        << what << " pose " << k;
    EXPECT_LE(test::max_abs(Eigen::VectorXd(t.g_q) - Eigen::VectorXd(d.g_q)), 1e-12 * test::max_abs(Eigen::VectorXd(d.g_q)))
        << what << " pose " << k;
    const Eigen::MatrixXd C = systems::christoffel(d, a);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::christoffel(t, a)) - C), 1e-12 * test::max_abs(C)) << what << " pose " << k;
    const Eigen::VectorXd cqd = systems::coriolis_torque(d, qd);
    EXPECT_LE(test::max_abs(Eigen::VectorXd(systems::coriolis_torque(t, qd)) - cqd), 1e-12 * test::max_abs(cqd))
        << what << " pose " << k;
    const Eigen::MatrixXd Jd = systems::jacobian_dot(d, qd);
    EXPECT_LE(test::max_abs(Eigen::MatrixXd(systems::jacobian_dot(t, qd)) - Jd), 1e-12 * test::max_abs(Jd))
        << what << " pose " << k;
  }
}

TEST(UrdfFile, ComauUrdfIsTheDhFilesArm) {
  const systems::RobotModel model = io::load_robot_model(test::source_file("configs/robots/comau_smart3s_proxy.json"));
  const io::UrdfRobot urdf = io::load_urdf(test::source_file("configs/robots/comau_smart3s_proxy.urdf"));
  expect_same_arm(*model.chain, urdf.chain, "URDF");
  // The rest of the model: limits, friction (URDF <dynamics> + the side file), rotors, rest pose,
  // gravity are the same numbers, written as decimal text twice: equal exactly.
  const auto& c = urdf.chain;
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(c.joints[j].lower, model.limits.lower[j]);
    EXPECT_EQ(c.joints[j].upper, model.limits.upper[j]);
    EXPECT_EQ(c.friction.Fv[j], model.friction.Fv[j]);
    EXPECT_EQ(c.friction.Fc[j], model.friction.Fc[j]);
    EXPECT_EQ(c.friction.Fs[j], model.friction.Fs[j]);
    EXPECT_EQ(c.friction.vs[j], model.friction.vs[j]);
    EXPECT_EQ(c.friction.eps[j], model.friction.eps[j]);
    EXPECT_EQ(c.rotor_inertia[j], model.rotor_inertia[j]);
    EXPECT_EQ(c.q_rest[j], model.q_rest[j]);
  }
  EXPECT_EQ(c.gravity, model.gravity);
}

// The DH file is a format: the loader converts its table to the joint list every algorithm reads
// (what the table means is checked against KDL built from the same rows in tests/systems).
TEST(UrdfFile, DhRobotFileLoadsAsItsJointList) {
  const systems::RobotModel model = io::load_robot_model(test::source_file("configs/robots/comau_smart3s_proxy.json"));
  ASSERT_TRUE(model.chain);
  ASSERT_EQ(model.chain->n(), 6);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(model.chain->joints[j].inertial.m, model.links[j].m);
    EXPECT_EQ(model.chain->joints[j].lower, model.limits.lower[j]);
    EXPECT_EQ(model.chain->rotor_inertia[j], model.rotor_inertia[j]);
    EXPECT_EQ(model.chain->q_rest[j], model.q_rest[j]);
  }
}

// A link's inertial given in a rotated inertial frame is rotated into the link frame: a one-joint
// arm whose link has Ixx = Izz = 0.5, Iyy = 0.01 in its inertial frame, turned by rpy = (pi/2, 0, 0):
// Rx(pi/2) takes the frame's y axis to the link's z, the joint axis, so with the COM on the axis
// M_q = I_frame,yy = 0.01 (hand-computed; unrotated it would be 0.5).
TEST(UrdfFile, InertialFrameIsRotatedIntoTheLinkFrame) {
  const std::string xml = R"(<robot name="r"><link name="b"/>
    <joint name="j" type="revolute"><parent link="b"/><child link="l"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="l"><inertial><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><mass value="2"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.5"/></inertial></link></robot>)";
  const io::UrdfRobot r = io::parse_urdf(xml, "rod.urdf");
  const ChainTerms t = test::chain_terms(r.chain, JointVec::Zero(1));
  EXPECT_NEAR(t.M_q(0, 0), 0.01, 1e-15);
  EXPECT_NEAR(t.g_q[0], 0.0, 1e-15);  // COM on the axis
}

// Fixed joints merge: a link fixed to a moving link adds its mass at its place (a point mass m at
// distance r from a vertical axis adds m r^2 to M_q), off the chain as well as on it.
TEST(UrdfFile, FixedLinksMergeIntoTheMovingLink) {
  const std::string xml = R"(<robot name="r"><link name="b"/>
    <joint name="j" type="continuous"><parent link="b"/><child link="l"/><axis xyz="0 0 1"/></joint>
    <link name="l"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <joint name="f1" type="fixed"><parent link="l"/><child link="weight"/><origin xyz="0.5 0 0"/></joint>
    <link name="weight"><inertial><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
    <joint name="f2" type="fixed"><parent link="l"/><child link="tip"/><origin xyz="0 0.3 0"/></joint>
    <link name="tip"><inertial><mass value="3"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
    </robot>)";
  // Two leaves (weight, tip): the chain goes to `tip`, `weight` hangs off it by a fixed joint.
  const io::UrdfRobot r = io::parse_urdf(xml, "m.urdf", R"({"tip_link": "tip"})", "m.robot.json");
  ASSERT_EQ(r.chain.n(), 1);
  const ChainTerms t = test::chain_terms(r.chain, JointVec::Zero(1));
  EXPECT_NEAR(t.M_q(0, 0), 0.1 + 2 * 0.25 + 3 * 0.09, 1e-14);
  EXPECT_GE(r.chain.joints[0].upper, 1e9);  // continuous: no limits
  EXPECT_NEAR((t.p_ee - Vector3d(0, 0.3, 0)).norm(), 0.0, 1e-15);
}

/// The message of the InputError parse_urdf throws ("" if none).
std::string error_of(const std::string& xml, const std::string& side = "") {
  try {
    io::parse_urdf(xml, "bad.urdf", side, "bad.robot.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kHead = R"(<robot name="r"><link name="b"/>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)";
const char* kLink1 =
    R"(<link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
)";

TEST(UrdfFile, BadInputsNameTheFileTheLineAndTheElement) {
  const std::string not_xml = error_of("<robot name=\"r\"><link name=\"b\">\n</robot>");
  EXPECT_NE(not_xml.find("bad.urdf:"), std::string::npos) << not_xml;
  EXPECT_NE(not_xml.find("well-formed XML"), std::string::npos) << not_xml;

  const std::string no_inertial = error_of(std::string(kHead) + "<link name=\"l1\"/>\n</robot>");
  EXPECT_NE(no_inertial.find("bad.urdf:3"), std::string::npos) << no_inertial;  // line of <link name="l1">
  EXPECT_NE(no_inertial.find("link 'l1'"), std::string::npos) << no_inertial;
  EXPECT_NE(no_inertial.find("<inertial>"), std::string::npos) << no_inertial;

  const std::string prismatic = error_of(
      std::string(kHead) + kLink1 +
      R"(<joint name="slide" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
<link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link></robot>)");
  EXPECT_NE(prismatic.find("bad.urdf:4"), std::string::npos) << prismatic;
  EXPECT_NE(prismatic.find("joint 'slide'"), std::string::npos) << prismatic;
  EXPECT_NE(prismatic.find("prismatic"), std::string::npos) << prismatic;

  const std::string branch =
      error_of(std::string(kHead) + kLink1 +
               R"(<joint name="j2" type="fixed"><parent link="b"/><child link="other"/></joint><link name="other"/></robot>)");
  EXPECT_NE(branch.find("tip_link"), std::string::npos) << branch;
  EXPECT_NE(branch.find("l1"), std::string::npos) << branch;
  EXPECT_NE(branch.find("other"), std::string::npos) << branch;

  // A link with two parents (a closed loop) is refused by urdfdom; its words are in the message.
  const std::string cycle = error_of(
      std::string(kHead) + kLink1 +
      R"(<joint name="j2" type="revolute"><parent link="l1"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  EXPECT_NE(cycle.find("urdfdom"), std::string::npos) << cycle;

  const std::string bad_tip = error_of(std::string(kHead) + kLink1 + "</robot>", R"({"tip_link": "nope"})");
  EXPECT_NE(bad_tip.find("'nope'"), std::string::npos) << bad_tip;
  const std::string bad_side = error_of(std::string(kHead) + kLink1 + "</robot>", R"({"tip": "l1"})");
  EXPECT_NE(bad_side.find("bad.robot.json"), std::string::npos) << bad_side;
  EXPECT_NE(bad_side.find("tip"), std::string::npos) << bad_side;
  const std::string bad_friction = error_of(std::string(kHead) + kLink1 + "</robot>", R"({"friction": {"Fv": [1, 2]}})");
  EXPECT_NE(bad_friction.find("friction.Fv"), std::string::npos) << bad_friction;
}

TEST(UrdfFile, InvalidUtf8IsRefusedBeforeEitherXmlParser) {
  // fuzz/urdf_fuzz.cpp found a heap-buffer-overflow in urdfdom's tinyxml (TiXmlBase::ReadName) on
  // bytes FF in an element name of a file cut off after a 4-byte lead F4. The reader now refuses
  // any byte that does not start a valid UTF-8 sequence, with its line and column. Seen failing
  // with the check taken out of parse_urdf.
  const std::string e = error_of(std::string(kHead) + kLink1 + "<pare\xFF\xFFnt/>\n<x a=\"0.5}Y\xF4");
  EXPECT_NE(e.find("bad.urdf: (URDF)"), std::string::npos) << e;
  EXPECT_NE(e.find("UTF-8"), std::string::npos) << e;
  EXPECT_NE(e.find("\\xFF at line 4, column 6"), std::string::npos) << e;
  // Valid multi-byte text (a name in Greek) is still read.
  const std::string greek = std::string(kHead) + kLink1 + "<!-- \xCE\xB8 -->\n</robot>";
  EXPECT_EQ(error_of(greek), "");
}

TEST(UrdfFile, MissingMeshIsFineAndIgnoredTagsAreReported) {
  const std::string xml = std::string(kHead) +
                          R"(<link name="l1"><visual><geometry><mesh filename="package://absent/l1.stl"/></geometry></visual>
<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<transmission name="t1"><type>x</type></transmission></robot>)";
  const io::UrdfRobot r = io::parse_urdf(xml, "w.urdf");
  EXPECT_EQ(r.chain.n(), 1);
  bool transmission = false, limit = false;
  for (const auto& w : r.warnings) {
    transmission |= w.find("<transmission>") != std::string::npos && w.find("w.urdf:5") != std::string::npos;
    limit |= w.find("effort") != std::string::npos;
  }
  EXPECT_TRUE(transmission);
  EXPECT_TRUE(limit);
}

// <limit effort> per chain joint, for a design's torque_limit "model": the Panda's file read here
// by a regular expression over its text (each revolute joint's effort, in file order: the chain's
// order in this file), and a hand-written chain where a joint without `effort` reads 0 and a fixed
// joint adds no entry. Broken on purpose (0 pushed for every joint instead of the effort): both
// checks failed.
TEST(UrdfFile, EffortLimitsArePerChainJoint) {
  const std::string path = test::source_file("configs/robots/panda.urdf");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex joint(R"re(<joint[^>]*type="revolute"[\s\S]*?effort="([0-9.eE+-]+)")re");
  std::vector<double> expected;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), joint); it != std::sregex_iterator(); ++it)
    expected.push_back(std::stod((*it)[1].str()));
  ASSERT_EQ(expected.size(), 7u);
  EXPECT_EQ(io::load_urdf(path).effort, expected);
  const std::string xml = std::string(kHead) + kLink1 +
                          R"(<joint name="f" type="fixed"><parent link="l1"/><child link="l2"/></joint>
<link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<joint name="j2" type="continuous"><parent link="l2"/><child link="l3"/><axis xyz="0 1 0"/></joint>
<link name="l3"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link></robot>)";
  EXPECT_EQ(io::parse_urdf(xml, "e.urdf").effort, (std::vector<double>{1.0, 0.0}));
}

}  // namespace
}  // namespace ofc
