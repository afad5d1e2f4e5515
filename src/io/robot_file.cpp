#include "io/robot_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "io/input_error.hpp"
#include "io/json_reader.hpp"
#include "systems/robot_chain.hpp"

namespace ofc::io {

using nlohmann::json;
using systems::Friction;
using systems::kArmJoints;
using systems::RobotModel;

// Keys of a robot file this reader does not use, accepted and ignored because they document the
// data rather than define the model: `units`, `base_frame`, `end_effector`, `q_zero_pose`,
// `urdf_joint_map`, `base_link_not_moving`, `task`, `path_check`, every `provenance`/`notes`,
// `links[i].com_frame` / `.inertia`, `drives.gear_ratio` / `.rotor_inertia_motor_side` / `.sensor`,
// `friction.model`, `joint_limits.source`, `rest_configuration.q_dh_deg` / `.q_urdf_rad` / `.p0` /
// `.R0`. Two informational keys are checked because a wrong value would silently change the model:
// `dh_convention` (if given, it must say "standard") and `dh[i].i` (if given, it must be i + 1).
namespace {

std::string member(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// A short rendering of an offending value for messages.
std::string shown(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string number_text(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

/// Names the file in every error the helpers below raise.
struct Ctx {
  const std::string& file;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const { throw InputError(file, path, what); }
};

void expect_object(const Ctx& ctx, const json& j, const std::string& path) {
  if (!j.is_object()) ctx.fail(path, "expected an object, got " + shown(j));
}

const json& required(const Ctx& ctx, const json& obj, const std::string& path, const std::string& key) {
  expect_object(ctx, obj, path);
  const auto it = obj.find(key);
  if (it == obj.end()) ctx.fail(member(path, key), "missing required key");
  return *it;
}

double number(const Ctx& ctx, const json& j, const std::string& path) {
  if (!j.is_number()) ctx.fail(path, "expected a number, got " + shown(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) ctx.fail(path, "expected a finite number, got " + shown(j));
  return x;
}

const json& array_of(const Ctx& ctx, const json& j, const std::string& path, std::size_t n, const char* what) {
  if (!j.is_array() || j.size() != n) {
    ctx.fail(path,
             std::string("expected ") + what + ", got " + (j.is_array() ? std::to_string(j.size()) + " elements" : shown(j)));
  }
  return j;
}

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const Ctx& ctx, const json& j, const std::string& path) {
  const std::string what = "an array of " + std::to_string(N) + " numbers";
  array_of(ctx, j, path, N, what.c_str());
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number(ctx, j[i], element(path, i));
  return v;
}

/// A number for all joints or one per joint.
Vector6d per_joint(const Ctx& ctx, const json& j, const std::string& path) {
  if (j.is_number()) return Vector6d::Constant(number(ctx, j, path));
  if (!j.is_array()) ctx.fail(path, "expected a number or an array of 6 numbers, got " + shown(j));
  return vector_of<kArmJoints>(ctx, j, path);
}

void check_each(const Ctx& ctx, const Vector6d& v, const std::string& path, bool scalar, bool strictly_positive) {
  for (int i = 0; i < kArmJoints; ++i) {
    const bool ok = strictly_positive ? v[i] > 0.0 : v[i] >= 0.0;
    if (!ok) {
      ctx.fail(scalar ? path : element(path, i),
               std::string(strictly_positive ? "expected a positive number, got " : "expected a non-negative number, got ") +
                   number_text(v[i]));
    }
  }
}

Matrix3d inertia_about_com(const Ctx& ctx, const json& j, const std::string& path) {
  array_of(ctx, j, path, 3, "a 3x3 array (3 rows of 3 numbers)");
  Matrix3d I;
  for (int r = 0; r < 3; ++r) I.row(r) = vector_of<3>(ctx, j[r], element(path, r)).transpose();
  // Exactly written files are exactly symmetric; the tolerance only forgives round-off in
  // files produced by a transform (e.g. R I R^T), and the average removes it.
  const double scale = I.cwiseAbs().maxCoeff();
  for (int r = 0; r < 3; ++r) {
    for (int c = r + 1; c < 3; ++c) {
      if (std::abs(I(r, c) - I(c, r)) > 1e-9 * scale) {
        ctx.fail(path, "expected a symmetric matrix, got [" + std::to_string(r) + "][" + std::to_string(c) +
                           "] = " + number_text(I(r, c)) + " but [" + std::to_string(c) + "][" + std::to_string(r) +
                           "] = " + number_text(I(c, r)));
      }
    }
  }
  I = 0.5 * (I + I.transpose()).eval();
  const double lowest = Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues()[0];
  if (!(lowest > 0.0)) {
    ctx.fail(path, "expected a positive-definite inertia, got smallest eigenvalue " + number_text(lowest));
  }
  return I;
}

bool mentions_standard(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s.find("standard") != std::string::npos;
}

Friction friction_from(const Ctx& ctx, const json& j, const Friction& defaults, const std::string& path, bool file_form) {
  if (j.is_string()) {
    if (j.get<std::string>() != "none") ctx.fail(path, "expected \"none\" or an object, got " + shown(j));
    Friction none = defaults;
    none.Fv.setZero();
    none.Fc.setZero();
    none.Fs.setZero();
    return none;
  }
  expect_object(ctx, j, path);
  static constexpr const char* kKeys[] = {"Fv", "Fc", "Fs", "vs", "eps"};
  if (!file_form) {
    // In a scenario every key is part of the interface, so a misspelt one must not pass silently.
    for (const auto& item : j.items()) {
      if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return item.key() == k; }) == std::end(kKeys)) {
        ctx.fail(member(path, item.key()), "unknown key (expected one of Fv, Fc, Fs, vs, eps)");
      }
    }
  } else {
    for (const char* k : {"Fv", "Fc", "vs", "eps"}) required(ctx, j, path, k);
  }
  Friction f = defaults;
  const auto read = [&](const char* key, Vector6d& out, bool positive) {
    const auto it = j.find(key);
    if (it == j.end()) return false;
    const std::string p = member(path, key);
    out = per_joint(ctx, *it, p);
    check_each(ctx, out, p, it->is_number(), positive);
    return true;
  };
  read("Fv", f.Fv, false);
  read("Fc", f.Fc, false);
  if (!read("Fs", f.Fs, false)) f.Fs = f.Fc;
  read("vs", f.vs, true);
  read("eps", f.eps, true);
  return f;
}

}  // namespace

Friction parse_friction(const json& j, const Friction& defaults, const std::string& file, const std::string& key_path) {
  return friction_from(Ctx{file}, j, defaults, key_path, false);
}

RobotModel parse_robot_model(const json& j, const std::string& file) {
  const Ctx ctx{file};
  expect_object(ctx, j, "");
  RobotModel model;

  const json& name = required(ctx, j, "", "name");
  if (!name.is_string()) ctx.fail("name", "expected a string, got " + shown(name));
  model.name = name.get<std::string>();

  if (const auto it = j.find("dh_convention"); it != j.end()) {
    if (!it->is_string() || !mentions_standard(it->get<std::string>())) {
      ctx.fail("dh_convention", "expected standard (distal) DH, got " + shown(*it));
    }
  }

  model.gravity = vector_of<3>(ctx, required(ctx, j, "", "gravity"), "gravity");

  const json& dh = array_of(ctx, required(ctx, j, "", "dh"), "dh", kArmJoints, "an array of 6 DH rows");
  for (int i = 0; i < kArmJoints; ++i) {
    const std::string p = element("dh", i);
    const json& row = dh[i];
    expect_object(ctx, row, p);
    if (const auto it = row.find("i"); it != row.end() && !(it->is_number() && it->get<double>() == i + 1)) {
      ctx.fail(member(p, "i"), "expected " + std::to_string(i + 1) + " (rows in joint order), got " + shown(*it));
    }
    systems::DHRow& r = model.dh[i];
    r.a = number(ctx, required(ctx, row, p, "a"), member(p, "a"));
    r.alpha = number(ctx, required(ctx, row, p, "alpha"), member(p, "alpha"));
    r.d = number(ctx, required(ctx, row, p, "d"), member(p, "d"));
    r.theta0 = number(ctx, required(ctx, row, p, "theta0"), member(p, "theta0"));
  }

  const json& links = array_of(ctx, required(ctx, j, "", "links"), "links", kArmJoints, "an array of 6 links");
  for (int i = 0; i < kArmJoints; ++i) {
    const std::string p = element("links", i);
    systems::LinkInertial& l = model.links[i];
    l.m = number(ctx, required(ctx, links[i], p, "m"), member(p, "m"));
    if (!(l.m > 0.0)) ctx.fail(member(p, "m"), "expected a positive mass, got " + number_text(l.m));
    l.com = vector_of<3>(ctx, required(ctx, links[i], p, "com"), member(p, "com"));
    l.I = inertia_about_com(ctx, required(ctx, links[i], p, "I"), member(p, "I"));
  }

  const json& limits = required(ctx, j, "", "joint_limits");
  model.limits.lower = vector_of<kArmJoints>(ctx, required(ctx, limits, "joint_limits", "lower"), "joint_limits.lower");
  model.limits.upper = vector_of<kArmJoints>(ctx, required(ctx, limits, "joint_limits", "upper"), "joint_limits.upper");
  for (int i = 0; i < kArmJoints; ++i) {
    if (!(model.limits.lower[i] < model.limits.upper[i])) {
      ctx.fail(element("joint_limits.lower", i), "expected a value below joint_limits.upper[" + std::to_string(i) +
                                                     "] = " + number_text(model.limits.upper[i]) + ", got " +
                                                     number_text(model.limits.lower[i]));
    }
  }

  const std::string rotor_path = "drives.reflected_rotor_inertia_joint_side";
  const json& rotor = required(ctx, required(ctx, j, "", "drives"), "drives", "reflected_rotor_inertia_joint_side");
  model.rotor_inertia = vector_of<kArmJoints>(ctx, rotor, rotor_path);
  check_each(ctx, model.rotor_inertia, rotor_path, false, false);

  model.friction = friction_from(ctx, required(ctx, j, "", "friction"), systems::Friction{}, "friction", true);

  const std::string rest_path = "rest_configuration.q_dh_rad";
  const json& rest = required(ctx, required(ctx, j, "", "rest_configuration"), "rest_configuration", "q_dh_rad");
  model.q_rest = vector_of<kArmJoints>(ctx, rest, rest_path);
  for (int i = 0; i < kArmJoints; ++i) {
    if (model.q_rest[i] < model.limits.lower[i] || model.q_rest[i] > model.limits.upper[i]) {
      ctx.fail(element(rest_path, i), "expected a value within the joint limits [" + number_text(model.limits.lower[i]) + ", " +
                                          number_text(model.limits.upper[i]) + "], got " + number_text(model.q_rest[i]));
    }
  }
  // The DH table is a file format: the arm every algorithm reads is its joint list.
  model.chain = std::make_shared<const systems::RobotChain>(systems::chain_from_dh(model));
  return model;
}

RobotModel load_robot_model(const std::string& path) { return parse_robot_model(read_json_file(path), path); }

}  // namespace ofc::io
