#include "io/urdf_file.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include "io/input_error.hpp"
#include "io/json_reader.hpp"
#include "io/text_bytes.hpp"

namespace ofc::io {

using systems::ChainJoint;
using systems::JointVec;
using systems::kMaxJoints;
using systems::LinkInertial;

namespace {

/// A rigid transform [R, p].
struct Frame {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Frame operator*(const Frame& b) const { return {R * b.R, p + R * b.p}; }
};

Frame frame_of(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  Frame f;
  f.R = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  f.p = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return f;
}

/// Where the elements are in the file, from the tinyxml2 pass.
struct Lines {
  std::map<std::string, int> link, joint;
};

/// `file:LINE` when the line is known.
std::string where(const std::string& file, const std::map<std::string, int>& lines, const std::string& name) {
  const auto it = lines.find(name);
  return it == lines.end() ? file : file + ":" + std::to_string(it->second);
}

/// urdfdom reports its errors through console_bridge: collect them for the message instead of
/// printing (library code never prints). The handler is swapped under a lock for one parse.
class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) text_ += (text_.empty() ? "" : "; ") + text;
  }
  std::string text_;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& errors) {
  static std::mutex mutex;  // console_bridge's handler is process-wide
  const std::lock_guard<std::mutex> lock(mutex);
  Collector collector;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::useOutputHandler(previous);
  errors = collector.text_;
  return model;
}

/// The tinyxml2 pass: well-formed XML with a <robot> root; line numbers of links and joints; the
/// tags ofc does not use.
Lines scan(const std::string& xml, const std::string& file, std::vector<std::string>& warnings) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const int line = doc.ErrorLineNum();
    throw InputError(line > 0 ? file + ":" + std::to_string(line) : file, "(XML)",
                     std::string("expected a URDF (well-formed XML): ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(file, "(XML)", "expected a <robot> root element (a URDF)");
  Lines lines;
  std::set<std::string> reported;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    const char* name = e->Attribute("name");
    const std::string at = file + ":" + std::to_string(e->GetLineNum());
    if (tag == "link" && name) lines.link[name] = e->GetLineNum();
    if (tag == "joint" && name) {
      lines.joint[name] = e->GetLineNum();
      for (const char* sub : {"mimic", "safety_controller", "calibration"})
        if (const tinyxml2::XMLElement* s = e->FirstChildElement(sub))
          warnings.push_back(file + ":" + std::to_string(s->GetLineNum()) + ": joint '" + name + "': <" + sub +
                             "> ignored (ofc does not use it)");
      if (const tinyxml2::XMLElement* lim = e->FirstChildElement("limit"))
        if ((lim->Attribute("effort") || lim->Attribute("velocity")) && reported.insert("limit").second)
          warnings.push_back(file + ":" + std::to_string(lim->GetLineNum()) +
                             ": <limit velocity> ignored, <limit effort> used only by a design's torque_limit \"model\" "
                             "(docs/reference/design.md), here and below");
    }
    if (tag == "transmission" || tag == "gazebo" || tag == "ros2_control")
      warnings.push_back(at + ": <" + tag + "> ignored (ofc does not use it)");
  }
  return lines;
}

/// Inertial of a link in its own frame (mass, COM, inertia about the COM): the URDF gives the
/// inertia in the inertial frame <inertial><origin rpy>, so I_link = R I R^T.
LinkInertial inertial_of(const urdf::Inertial& in, const std::string& at, const std::string& link) {
  LinkInertial li;
  const Frame f = frame_of(in.origin);
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!(in.mass >= 0.0) || !std::isfinite(in.mass))
    throw InputError(at, "link '" + link + "' <inertial><mass>", "expected a mass >= 0");
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
  if (!I.allFinite() || eig.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff()))
    throw InputError(at, "link '" + link + "' <inertial><inertia>", "expected a positive semi-definite inertia");
  li.m = in.mass;
  li.com = f.p;
  li.I = f.R * I * f.R.transpose();
  return li;
}

/// Two inertials in one frame, each about its own COM: the composite about the common COM.
LinkInertial combine(const LinkInertial& a, const LinkInertial& b) {
  LinkInertial c;
  c.m = a.m + b.m;
  if (c.m <= 0.0) return c;
  c.com = (a.m * a.com + b.m * b.com) / c.m;
  auto shift = [](const LinkInertial& l, const Vector3d& to) {
    const Vector3d d = l.com - to;
    return Matrix3d(l.I + l.m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  c.I = shift(a, c.com) + shift(b, c.com);
  return c;
}

/// `li` given in a frame at `f` relative to the target frame, expressed in the target frame.
LinkInertial moved(const LinkInertial& li, const Frame& f) {
  return LinkInertial{li.m, f.p + f.R * li.com, f.R * li.I * f.R.transpose()};
}

struct Side {
  std::string tip_link;
  std::optional<Vector3d> gravity;
  std::optional<JsonNode> rotor, friction, rest;
  std::string name;
};

/// A number for every joint or one per joint.
JointVec per_joint(const JsonNode& node, int n, bool positive) {
  JointVec v(n);
  if (node.is_number()) {
    v.setConstant(positive ? node.positive() : node.non_negative());
    return v;
  }
  if (!node.is_array() || node.size() != static_cast<std::size_t>(n))
    node.fail("a number or " + std::to_string(n) + " numbers (one per joint)");
  for (int j = 0; j < n; ++j) v[j] = positive ? node[j].positive() : node[j].non_negative();
  return v;
}

}  // namespace

bool is_urdf_path(const std::string& path) { return path.size() >= 5 && path.compare(path.size() - 5, 5, ".urdf") == 0; }

std::string urdf_side_path(const std::string& urdf_path) {
  std::filesystem::path p(urdf_path);
  p.replace_extension(".robot.json");
  return p.string();
}

UrdfRobot load_urdf(const std::string& path) {
  const std::string xml = read_text_file(path);
  const std::string side = urdf_side_path(path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(side, ec)) return parse_urdf(xml, path, read_text_file(side), side);
  return parse_urdf(xml, path);
}

UrdfRobot parse_urdf(const std::string& xml, const std::string& file, const std::string& side_json,
                     const std::string& side_file) {
  UrdfRobot out;
  std::vector<std::string>& warnings = out.warnings;
  // Before either XML parser: Debian's tinyxml 2.6 (urdfdom's) reads past the end of its buffer
  // on a lead byte whose continuation bytes are missing (found by fuzz/urdf_fuzz.cpp, ASan
  // heap-buffer-overflow in TiXmlBase::ReadName), and tinyxml2 accepts such bytes.
  if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos)
    throw InputError(file, "(URDF)",
                     "UTF-8 text; the byte " + printable(xml.substr(bad, 1)) + " at " + line_and_column(xml, bad) +
                         " does not start a valid UTF-8 sequence");
  const Lines lines = scan(xml, file, warnings);
  std::string errors;
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(xml, errors);
  if (!model) throw InputError(file, "(URDF)", "a valid URDF; urdfdom: " + (errors.empty() ? "rejected the file" : errors));

  // The side file.
  json side_doc;
  Side side;
  if (!side_json.empty()) {
    side_doc = parse_json_text(side_json, side_file);
    const JsonNode root(side_doc, side_file);
    if (!root.is_object()) root.fail("a JSON object");
    root.only_keys({"name", "notes", "sources", "provenance", "tip_link", "gravity", "drives", "friction", "rest_configuration"});
    if (const auto t = root.get("tip_link")) side.tip_link = t->string();
    if (const auto g = root.get("gravity")) side.gravity = g->vector3();
    if (const auto nm = root.get("name")) side.name = nm->string();
    if (const auto d = root.get("drives")) {
      d->only_keys({"reflected_rotor_inertia_joint_side", "provenance", "notes", "gear_ratio", "rotor_inertia_motor_side"});
      if (const auto r = d->get("reflected_rotor_inertia_joint_side")) side.rotor = *r;
    }
    side.friction = root.get("friction");
    side.rest = root.get("rest_configuration");
  }

  // The tip: the side file's tip_link, or the only leaf.
  std::string tip = side.tip_link;
  if (tip.empty()) {
    std::vector<std::string> leaves;
    for (const auto& [name, link] : model->links_)
      if (link->child_joints.empty()) leaves.push_back(name);
    if (leaves.size() != 1) {
      std::string list;
      for (const auto& l : leaves) list += (list.empty() ? "" : ", ") + l;
      throw InputError(
          file, "tip_link",
          "a serial chain with one leaf link, or `tip_link` in " + urdf_side_path(file) + " (leaf links: " + list + ")");
    }
    tip = leaves.front();
  }
  const urdf::LinkConstSharedPtr tip_link = model->getLink(tip);
  if (!tip_link) throw InputError(side_file.empty() ? file : side_file, "tip_link", "a link of " + file + ", got '" + tip + "'");

  // Joints from the root to the tip.
  std::vector<urdf::JointConstSharedPtr> path;
  std::set<std::string> on_chain_links{tip};
  for (urdf::LinkConstSharedPtr l = tip_link; l->parent_joint;) {
    path.insert(path.begin(), l->parent_joint);
    l = model->getLink(l->parent_joint->parent_link_name);
    if (!l) break;
    on_chain_links.insert(l->name);
  }

  // Walk: fixed transforms accumulate into the next moving joint's origin (or the tip); each
  // moving joint starts a new body, into which links fixed to it merge.
  auto& chain = out.chain;
  chain.name = side.name.empty() ? model->getName() : side.name;
  Frame pending;  // from the current body's frame to the next joint's origin
  int body = -1;  // index of the current moving body (-1: the base)
  auto add_inertial = [&](const urdf::LinkConstSharedPtr& link, const Frame& in_body, bool required) {
    const std::string at = where(file, lines.link, link->name);
    if (!link->inertial) {
      if (required)
        throw InputError(at, "link '" + link->name + "'",
                         "an <inertial> (the link is moved by joint '" + link->parent_joint->name + "')");
      return;
    }
    LinkInertial li = moved(inertial_of(*link->inertial, at, link->name), in_body);
    ChainJoint& j = chain.joints[body];
    j.inertial = combine(j.inertial, li);
  };
  // Links hanging off the chain: merged when fixed to the current body, reported otherwise.
  std::function<void(const urdf::LinkConstSharedPtr&, const Frame&)> merge_off_chain;
  merge_off_chain = [&](const urdf::LinkConstSharedPtr& link, const Frame& in_body) {
    for (const auto& cj : link->child_joints) {
      if (on_chain_links.count(cj->child_link_name)) continue;
      const urdf::LinkConstSharedPtr child = model->getLink(cj->child_link_name);
      if (cj->type == urdf::Joint::FIXED && body >= 0) {
        const Frame f = in_body * frame_of(cj->parent_to_joint_origin_transform);
        add_inertial(child, f, false);
        merge_off_chain(child, f);
      } else if (body >= 0) {
        warnings.push_back(where(file, lines.joint, cj->name) + ": joint '" + cj->name + "' and link '" + child->name +
                           "' are off the chain to '" + tip + "': ignored (their mass does not act)");
      }
    }
  };
  for (const auto& jt : path) {
    const std::string at = where(file, lines.joint, jt->name);
    const urdf::LinkConstSharedPtr child = model->getLink(jt->child_link_name);
    const Frame origin = frame_of(jt->parent_to_joint_origin_transform);
    if (jt->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      if (body >= 0) add_inertial(child, pending, false);
      merge_off_chain(child, pending);
      continue;
    }
    if (jt->type != urdf::Joint::REVOLUTE && jt->type != urdf::Joint::CONTINUOUS)
      throw InputError(at, "joint '" + jt->name + "'",
                       "a revolute, continuous or fixed joint (ofc's chains are revolute; prismatic, floating and "
                       "planar joints are not supported)");
    if (chain.n() == kMaxJoints)
      throw InputError(at, "joint '" + jt->name + "'", "at most " + std::to_string(kMaxJoints) + " moving joints");
    ChainJoint j;
    j.name = jt->name;
    j.link = child->name;
    const Frame f = pending * origin;
    j.R = f.R;
    j.p = f.p;
    const Vector3d axis(jt->axis.x, jt->axis.y, jt->axis.z);
    if (!(axis.norm() > 1e-12)) throw InputError(at, "joint '" + jt->name + "' <axis>", "a non-zero axis");
    j.axis = axis.normalized();
    if (jt->type == urdf::Joint::REVOLUTE && jt->limits) {
      j.lower = jt->limits->lower;
      j.upper = jt->limits->upper;
      if (!(j.lower < j.upper)) throw InputError(at, "joint '" + jt->name + "' <limit>", "lower < upper");
    }
    j.inertial = LinkInertial{};
    out.effort.push_back(jt->limits && jt->limits->effort > 0.0 ? jt->limits->effort : 0.0);
    chain.joints.push_back(j);
    ++body;
    pending = Frame{};
    add_inertial(child, Frame{}, true);
    merge_off_chain(child, Frame{});
  }
  if (chain.n() == 0) throw InputError(file, "(URDF)", "at least one revolute joint between the root and '" + tip + "'");
  for (const auto& j : chain.joints)
    if (!(j.inertial.m > 0.0))
      throw InputError(where(file, lines.link, j.link), "link '" + j.link + "' <inertial><mass>",
                       "a positive mass (with the links fixed to it)");
  chain.R_tip = pending.R;
  chain.p_tip = pending.p;

  // Friction from <dynamics>, then the side file.
  const int n = chain.n();
  chain.friction = systems::ChainFriction::none(n);
  chain.friction.vs.setConstant(0.01);  // the Coulomb sign's smoothing when the URDF gives friction
  chain.friction.eps.setConstant(0.01);
  for (int j = 0; j < n; ++j) {
    const urdf::JointConstSharedPtr jt = path.empty() ? nullptr : model->getJoint(chain.joints[j].name);
    if (jt && jt->dynamics) {
      chain.friction.Fv[j] = jt->dynamics->damping;
      chain.friction.Fc[j] = jt->dynamics->friction;
      if (!(jt->dynamics->damping >= 0.0) || !(jt->dynamics->friction >= 0.0))
        throw InputError(where(file, lines.joint, jt->name), "joint '" + jt->name + "' <dynamics>",
                         "damping >= 0 and friction >= 0");
    }
  }
  chain.friction.Fs = chain.friction.Fc;
  if (side.friction) {
    const JsonNode& f = *side.friction;
    if (f.is_string() && f.string() == "none") {
      chain.friction = systems::ChainFriction::none(n);
    } else {
      f.only_keys({"Fv", "Fc", "Fs", "vs", "eps", "model", "provenance", "notes"});
      if (const auto v = f.get("Fv")) chain.friction.Fv = per_joint(*v, n, false);
      if (const auto v = f.get("Fc")) chain.friction.Fc = per_joint(*v, n, false);
      chain.friction.Fs = chain.friction.Fc;
      if (const auto v = f.get("Fs")) chain.friction.Fs = per_joint(*v, n, false);
      if (const auto v = f.get("vs")) chain.friction.vs = per_joint(*v, n, true);
      if (const auto v = f.get("eps")) chain.friction.eps = per_joint(*v, n, true);
    }
  }
  chain.rotor_inertia = side.rotor ? per_joint(*side.rotor, n, false) : JointVec(JointVec::Zero(n));
  if (side.gravity) chain.gravity = *side.gravity;
  chain.q_rest = JointVec::Zero(n);
  if (side.rest) {
    const std::vector<double> q = side.rest->numbers(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      chain.q_rest[j] = q[j];
      if (q[j] < chain.joints[j].lower || q[j] > chain.joints[j].upper)
        throw InputError(side_file, side.rest->path() + "[" + std::to_string(j) + "]",
                         "an angle within joint '" + chain.joints[j].name + "''s limits");
    }
  } else {
    for (int j = 0; j < n; ++j)  // zero, or the middle of the range when zero is outside it
      if (0.0 < chain.joints[j].lower || 0.0 > chain.joints[j].upper)
        chain.q_rest[j] = 0.5 * (chain.joints[j].lower + chain.joints[j].upper);
  }
  return out;
}

}  // namespace ofc::io
