// The robot-file reader: the proxy file gives the published numbers, and every malformed file is
// an InputError that names the file and the offending key path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/input_error.hpp"
#include "io/robot_file.hpp"

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR is set by CMake (paths come from the build, never from a literal)"
#endif

namespace ofc::io {
namespace {

using nlohmann::json;
using systems::Friction;
using systems::RobotModel;

const std::string kProxyPath = std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json";

json proxy_json() {
  std::ifstream in(kProxyPath);
  return json::parse(in);
}

/// Runs `f`, expecting an InputError at `key_path` whose message names the file and the path.
template <typename F>
void expect_input_error(F&& f, const std::string& file, const std::string& key_path) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << key_path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), key_path) << e.what();
    EXPECT_EQ(e.file(), file);
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    if (!key_path.empty()) {
      EXPECT_NE(what.find(key_path), std::string::npos) << what;
    }
  }
}

void expect_bad(const json& j, const std::string& key_path) {
  expect_input_error([&] { parse_robot_model(j, "bad_robot.json"); }, "bad_robot.json", key_path);
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("ofc_robot_file_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

TEST(RobotFile, ProxyLoadsWithThePublishedNumbers) {
  const RobotModel m = load_robot_model(kProxyPath);
  EXPECT_NE(m.name.find("Comau"), std::string::npos);
  EXPECT_EQ(m.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(m.dh[0].a, 0.15);
  EXPECT_EQ(m.dh[0].d, 0.43);
  EXPECT_EQ(m.dh[0].alpha, -1.5707963267948966);
  EXPECT_EQ(m.dh[1].theta0, -1.5707963267948966);
  EXPECT_EQ(m.dh[3].d, 0.684);
  EXPECT_EQ(m.dh[5].d, 0.1);
  EXPECT_EQ(m.links[0].m, 75.831);
  EXPECT_EQ(m.links[0].com, Eigen::Vector3d(-0.118, 0.069, 0.049));
  EXPECT_EQ(m.links[0].I(0, 1), 0.162);
  EXPECT_EQ(m.links[0].I(2, 0), 0.337);
  EXPECT_EQ(m.links[2].I(1, 2), -0.015);
  EXPECT_EQ(m.links[5].m, 0.267);
  EXPECT_EQ(m.links[5].I(2, 2), 0.000214);
  EXPECT_EQ(m.rotor_inertia[1], 57.33);
  EXPECT_EQ(m.rotor_inertia[5], 0.4214);
  EXPECT_EQ(m.friction.Fv[1], 33.923);
  EXPECT_EQ(m.friction.Fc[4], 30.1);
  EXPECT_EQ(m.friction.Fs[3], 26.7);
  EXPECT_EQ(m.friction.vs, Vector6d::Constant(0.02));
  EXPECT_EQ(m.friction.eps, Vector6d::Constant(0.01));
  Vector6d rest;
  rest << 0.0, -0.349066, 0.0, 0.0, 1.570796, 0.0;
  EXPECT_EQ(m.q_rest, rest);
  EXPECT_EQ(m.limits.lower[5], -48.6948);
  EXPECT_EQ(m.limits.upper[1], 2.705);
}

TEST(RobotFile, InformationalKeysAreIgnored) {
  json j = proxy_json();
  j["notes"] = "anything";
  j["links"][1]["provenance"] = 42;
  j["friction"]["model"] = json::array();
  const RobotModel a = parse_robot_model(j, "x.json");
  const RobotModel b = parse_robot_model(proxy_json(), "x.json");
  EXPECT_EQ(a.links[1].I, b.links[1].I);
  EXPECT_EQ(a.friction.Fs, b.friction.Fs);
}

TEST(RobotFile, MissingKeysAreNamed) {
  json j = proxy_json();
  j["links"][3].erase("m");
  expect_bad(j, "links[3].m");
  j = proxy_json();
  j.erase("gravity");
  expect_bad(j, "gravity");
  j = proxy_json();
  j["drives"].erase("reflected_rotor_inertia_joint_side");
  expect_bad(j, "drives.reflected_rotor_inertia_joint_side");
  j = proxy_json();
  j["friction"].erase("eps");
  expect_bad(j, "friction.eps");
  j = proxy_json();
  j["dh"][4].erase("theta0");
  expect_bad(j, "dh[4].theta0");
}

TEST(RobotFile, WrongShapesAreNamed) {
  json j = proxy_json();
  j["dh"].erase(5);
  expect_bad(j, "dh");
  j = proxy_json();
  j["links"][0]["com"] = {0.1, 0.2};
  expect_bad(j, "links[0].com");
  j = proxy_json();
  j["dh"][0]["a"] = "0.15";
  expect_bad(j, "dh[0].a");
  j = proxy_json();
  j["links"][4]["I"][1] = {0.0, 0.006};
  expect_bad(j, "links[4].I[1]");
  j = proxy_json();
  j["dh"][2]["i"] = 4;
  expect_bad(j, "dh[2].i");
  j = proxy_json();
  j["dh_convention"] = "modified (Craig) DH";
  expect_bad(j, "dh_convention");
}

TEST(RobotFile, UnphysicalValuesAreNamed) {
  json j = proxy_json();
  j["links"][1]["m"] = -22.495;
  expect_bad(j, "links[1].m");
  j = proxy_json();
  j["links"][2]["I"][0][1] = 0.5;  // I[1][0] stays 0.015
  expect_bad(j, "links[2].I");
  j = proxy_json();
  j["links"][2]["I"] = {{1.0, 2.0, 0.0}, {2.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};  // eigenvalue -1
  expect_bad(j, "links[2].I");
  j = proxy_json();
  j["friction"]["Fv"][2] = -1.0;
  expect_bad(j, "friction.Fv[2]");
  j = proxy_json();
  j["friction"]["vs"] = 0.0;
  expect_bad(j, "friction.vs");
  j = proxy_json();
  j["drives"]["reflected_rotor_inertia_joint_side"][0] = -0.1;
  expect_bad(j, "drives.reflected_rotor_inertia_joint_side[0]");
  j = proxy_json();
  j["joint_limits"]["lower"][3] = 4.0;
  expect_bad(j, "joint_limits.lower[3]");
  j = proxy_json();
  j["rest_configuration"]["q_dh_rad"][1] = 3.0;
  expect_bad(j, "rest_configuration.q_dh_rad[1]");
}

TEST(RobotFile, FilesOnDiskAreNamedInErrors) {
  const TempDir dir;
  const std::string good = dir.write("good.json", proxy_json().dump(2));
  EXPECT_EQ(load_robot_model(good).links[0].m, 75.831);

  json j = proxy_json();
  j["links"][2]["I"][2][0] = 0.0;
  const std::string asym = dir.write("asym.json", j.dump());
  expect_input_error([&] { load_robot_model(asym); }, asym, "links[2].I");

  const std::string broken = dir.write("broken.json", "{ \"name\": ");
  expect_input_error([&] { load_robot_model(broken); }, broken, "");
  const std::string missing = dir.write("x", "") + ".absent";
  expect_input_error([&] { load_robot_model(missing); }, missing, "");
}

TEST(RobotFileFriction, NoneZeroesTheCoefficients) {
  const RobotModel m = load_robot_model(kProxyPath);
  const Friction f = parse_friction("none", m.friction, "s.json", "system.friction");
  EXPECT_EQ(f.Fv, Vector6d::Zero());
  EXPECT_EQ(f.Fc, Vector6d::Zero());
  EXPECT_EQ(f.Fs, Vector6d::Zero());
  EXPECT_EQ(f.vs, m.friction.vs);
  EXPECT_EQ(f.eps, m.friction.eps);
}

TEST(RobotFileFriction, NumbersBroadcastAndMissingFsMeansFc) {
  const RobotModel m = load_robot_model(kProxyPath);
  const json j = {{"Fv", 2.0}, {"Fc", {1, 2, 3, 4, 5, 6}}, {"eps", 0.05}};
  const Friction f = parse_friction(j, m.friction, "s.json", "system.friction");
  EXPECT_EQ(f.Fv, Vector6d::Constant(2.0));
  EXPECT_EQ(f.Fc, (Vector6d() << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_EQ(f.Fs, f.Fc);
  EXPECT_EQ(f.vs, m.friction.vs);
  EXPECT_EQ(f.eps, Vector6d::Constant(0.05));
  const Friction g = parse_friction(json{{"Fs", 50.0}}, m.friction, "s.json", "system.friction");
  EXPECT_EQ(g.Fc, m.friction.Fc);
  EXPECT_EQ(g.Fs, Vector6d::Constant(50.0));
}

TEST(RobotFileFriction, BadOverridesAreNamed) {
  const Friction d;
  const auto bad = [&](const json& j, const std::string& key_path) {
    expect_input_error([&] { parse_friction(j, d, "s.json", "system.friction"); }, "s.json", key_path);
  };
  bad(json{{"Fx", 1.0}}, "system.friction.Fx");
  bad(json{{"Fc", {1, 2, 3}}}, "system.friction.Fc");
  bad(json{{"Fc", {1, 2, 3, 4, -5, 6}}}, "system.friction.Fc[4]");
  bad(json{{"eps", 0.0}}, "system.friction.eps");
  bad(json("off"), "system.friction");
  bad(json(3.0), "system.friction");
}

}  // namespace
}  // namespace ofc::io
