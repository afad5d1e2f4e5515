#include "io/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "io/robot_file.hpp"
#include "io/robot_library.hpp"
#include "math/inertia.hpp"

namespace ofc::io {

using namespace scenario;

namespace {

std::string resolve(const std::string& dir, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(dir) / path).lexically_normal().string();
}

Matrix3d inertia(const JsonNode& node) {
  Matrix3d I;
  if (node.is_array() && node.size() == 3 && node[0].is_number()) {
    const Vector3d d = node.vector3();
    I = d.asDiagonal();
  } else if (node.is_array() && node.size() == 3) {
    I = node.matrix3();
  } else {
    node.fail("a diagonal [Ixx, Iyy, Izz] or a 3x3 array");
  }
  if (!symmetric_positive_definite(I)) node.fail("a symmetric positive-definite inertia");
  return I;
}

Quaternion quaternion(const JsonNode& node) {
  const auto v = node.numbers(4);
  Quaternion q(v[0], Vector3d(v[1], v[2], v[3]));
  if (std::abs(q.norm() - 1.0) > 1e-3) node.fail("a unit quaternion [eta, e1, e2, e3] (norm within 1e-3 of 1)");
  return q.normalized();
}

/// A list with one entry per body; a single bare entry is accepted (docs/reference/scenario.md).
template <class F>
auto per_body(const JsonNode& node, F&& one) -> std::vector<decltype(one(node))> {
  std::vector<decltype(one(node))> out;
  if (!node.is_array()) node.fail("a list with one entry per body");
  if (node.size() > 0 && node[0].is_number()) {
    out.push_back(one(node));
    return out;
  }
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(one(node[i]));
  return out;
}

SystemSpec parse_system(const JsonNode& node, const std::string& dir, const SystemSpec* plant, RobotLibrary& robots) {
  const bool is_controller_model = plant != nullptr;
  SystemSpec s;
  s.key = node.path();
  if (is_controller_model && !node.has("type")) {
    s.type = plant->type;
  } else {
    const std::string t = node["type"].one_of({"rigid_body", "rigid_bodies", "manipulator"});
    s.type = t == "rigid_body"     ? SystemType::rigid_body
             : t == "rigid_bodies" ? SystemType::rigid_bodies
                                   : SystemType::manipulator;
    if (is_controller_model && s.type != plant->type)
      node["type"].fail(std::string("the plant's type \"") + name(plant->type) + "\"");
  }
  if (s.type == SystemType::rigid_body) {
    node.only_keys({"type", "inertia"});
    s.bodies.push_back({inertia(node["inertia"]), 1.0, false});
  } else if (s.type == SystemType::rigid_bodies) {
    node.only_keys({"type", "bodies", "translation"});
    // A controller model may leave out `translation` and the masses: they are the plant's then.
    if (const auto t = node.get("translation")) s.translation = t->boolean();
    else if (is_controller_model)
      s.translation_inherited = true;
    const JsonNode bodies = node["bodies"];
    if (bodies.size() == 0) bodies.fail("a non-empty array of bodies");
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const JsonNode b = bodies[i];
      b.only_keys({"inertia", "mass"});
      BodySpec spec{inertia(b["inertia"]), 1.0, false};
      if (const auto m = b.get("mass")) {
        spec.mass = m->positive();
        spec.mass_given = true;
      } else if (s.translation && !is_controller_model) {
        b["mass"];  // throws: required with translation
      }
      s.bodies.push_back(spec);
    }
  } else {
    node.only_keys({"type", "model", "friction", "space"});
    if (const auto sp = node.get("space")) {
      if (is_controller_model) sp->fail("no `space` here: the controller model tracks in the plant's space");
      s.joint_space = sp->one_of({"operational", "joint"}) == std::string("joint");
    }
    if (is_controller_model && !node.has("model")) {
      s.model_path = plant->model_path;  // same model file as the plant
      s.robot = plant->robot;
    } else {
      s.model_path = resolve(dir, node["model"].string());
      s.robot = robots.get(s.model_path);
    }
    // docs/model.md §1.1: the plant has its robot file's friction; a controller model knows none unless told.
    if (!is_controller_model) s.friction = s.robot->friction;
    if (const auto f = node.get("friction")) {
      if (!(f->is_string() && f->string() == "none") && !f->is_object()) f->fail("\"none\" or a friction object");
      s.friction = parse_friction(f->raw(), s.robot->friction, node.file(), f->path());
      s.friction_given = true;
      s.friction_none = f->is_string();
      s.friction_Fs_given = f->is_object() && f->has("Fs");
    }
  }
  return s;
}

GainSpec parse_gain(const JsonNode& node) {
  GainSpec g;
  g.given = true;
  g.key = node.path();
  if (node.is_number()) {
    g.value = node.positive();
    return g;
  }
  if (!node.is_object()) node.fail("a positive number or {\"position\": ..., \"attitude\": ...}");
  node.only_keys({"position", "attitude"});
  g.scalar = false;
  auto values = [](const JsonNode& n) {
    std::vector<double> v;
    if (n.is_number()) return std::vector<double>{n.positive()};
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(n[i].positive());
    if (v.empty()) n.fail("a positive number or a non-empty array of positive numbers");
    return v;
  };
  if (const auto p = node.get("position")) g.position = values(*p);
  if (const auto a = node.get("attitude")) g.attitude = values(*a);
  return g;
}

ControllerSpec parse_controller(const JsonNode& node) {
  ControllerSpec c;
  c.type = node["type"].one_of({"output_feedback", "passivity"}) == "output_feedback" ? ControllerType::output_feedback
                                                                                      : ControllerType::passivity;
  if (c.type == ControllerType::output_feedback) {
    node.only_keys({"type", "Kp", "Kv", "Lambda_d", "Lp", "Lv", "Lambda_e", "initial_velocity_estimate"});
    c.Lp = parse_gain(node["Lp"]);
    c.Lv = parse_gain(node["Lv"]);
    c.Lambda_e = parse_gain(node["Lambda_e"]);
    if (const auto v = node.get("initial_velocity_estimate")) c.initial_velocity_estimate = v->numbers();
  } else {
    node.only_keys({"type", "velocity", "filter_tau", "Kp", "Kv", "Lambda_d"});
    const std::string v = node["velocity"].one_of({"true", "quaternion_filter", "difference"});
    c.velocity = v == "true"         ? controllers::VelocitySource::true_velocity
                 : v == "difference" ? controllers::VelocitySource::difference
                                     : controllers::VelocitySource::quaternion_filter;
    if (c.velocity == controllers::VelocitySource::quaternion_filter) c.filter_tau = node["filter_tau"].positive();
    else if (node.has("filter_tau"))
      node["filter_tau"].positive();
  }
  c.Kp = parse_gain(node["Kp"]);
  c.Kv = parse_gain(node["Kv"]);
  c.Lambda_d = parse_gain(node["Lambda_d"]);
  return c;
}

TrajectorySpec parse_trajectory(const JsonNode& node) {
  node.only_keys({"duration", "attitude", "position", "joints"});
  TrajectorySpec t;
  t.duration = node["duration"].positive();
  if (const auto att = node.get("attitude")) {
    for (std::size_t i = 0; i < att->size(); ++i) {
      const JsonNode a = (*att)[i];
      a.only_keys({"start", "axis", "angle"});
      AttitudeSpec s;
      if (const auto st = a.get("start")) s.start = quaternion(*st);
      s.axis = a["axis"].vector3();
      if (!(s.axis.norm() > 1e-12)) a["axis"].fail("a non-zero axis");
      s.angle = a["angle"].number();
      t.attitude.push_back(s);
    }
  }
  if (const auto pos = node.get("position")) {
    pos->only_keys({"start", "displacement"});
    if (const auto st = pos->get("start")) t.position_start = st->numbers();
    t.displacement = (*pos)["displacement"].numbers();
  }
  if (const auto jn = node.get("joints")) {  // joint space: sizes are checked against the robot
    jn->only_keys({"start", "goal"});
    if (const auto st = jn->get("start")) t.joints_start = st->numbers();
    if (const auto g = jn->get("goal")) t.joints_goal = g->numbers();
  }
  return t;
}

InitialSpec parse_initial(const JsonNode& node, bool manipulator, bool joint_space) {
  InitialSpec s;
  if (manipulator) {
    node.only_keys({"q", "qdot"});
    // Joint space: any number of joints, checked against the robot when the system is built.
    if (const auto q = node.get("q")) s.q = joint_space ? q->numbers() : q->numbers(6);
    if (const auto qd = node.get("qdot")) s.qdot = joint_space ? qd->numbers() : qd->numbers(6);
    return s;
  }
  node.only_keys({"attitude", "attitude_error", "position", "velocity", "linear_velocity"});
  if (node.has("attitude") && node.has("attitude_error"))
    node["attitude_error"].fail("either `attitude` or `attitude_error`, not both");
  if (const auto a = node.get("attitude")) s.attitude = per_body(*a, [](const JsonNode& n) { return quaternion(n); });
  if (const auto a = node.get("attitude_error"))
    s.attitude_error = per_body(*a, [](const JsonNode& n) {
      const Vector3d e = n.vector3();
      if (!(e.norm() < 1.0)) n.fail("a quaternion vector part with norm below 1 (eta~_d(0) > 0)");
      return e;
    });
  auto vec3 = [](const JsonNode& n) { return n.vector3(); };
  if (const auto p = node.get("position")) s.position = per_body(*p, vec3);
  if (const auto v = node.get("velocity")) s.velocity = per_body(*v, vec3);
  if (const auto v = node.get("linear_velocity")) s.linear_velocity = per_body(*v, vec3);
  return s;
}

SensorSpec parse_sensor(const JsonNode& node) {
  node.only_keys({"noise_power", "noise_std", "bits", "range", "seed"});
  SensorSpec s;
  s.given = true;
  s.present = true;
  if (node.has("noise_power") && node.has("noise_std")) node["noise_std"].fail("either `noise_power` or `noise_std`, not both");
  if (const auto p = node.get("noise_power")) s.noise_power = p->non_negative();
  if (const auto sd = node.get("noise_std")) {
    if (sd->is_number()) s.noise_std = {sd->non_negative()};
    else
      for (std::size_t i = 0; i < sd->size(); ++i) s.noise_std.push_back((*sd)[i].non_negative());
  }
  if (const auto b = node.get("bits")) {
    // One number: every channel is quantised, 1..52 bits (no quantiser: leave `bits` out). In a
    // per-channel list, 0 marks a channel that is not quantised (e.g. positions beside quaternions).
    auto one = [](const JsonNode& n, long lowest) {
      const long v = n.integer();
      if (v < lowest || v > 52)
        n.fail(lowest == 1 ? "a number of bits between 1 and 52 (leave `bits` out for no quantiser)"
                           : "a number of bits between 0 (this channel not quantised) and 52");
      return v;
    };
    if (b->is_number()) s.bits = {one(*b, 1)};
    else
      for (std::size_t i = 0; i < b->size(); ++i) s.bits.push_back(one((*b)[i], 0));
  }
  if (const auto r = node.get("range")) {
    auto one = [](const JsonNode& n) {
      const auto v = n.numbers(2);
      if (!(v[1] > v[0])) n.fail("a range [lo, hi] with hi > lo");
      return std::make_pair(v[0], v[1]);
    };
    if (r->size() > 0 && (*r)[0].is_number()) s.ranges = {one(*r)};
    else
      for (std::size_t i = 0; i < r->size(); ++i) s.ranges.push_back(one((*r)[i]));
  }
  if (const auto seed = node.get("seed")) {
    const long v = seed->integer();
    if (v < 0) seed->fail("a non-negative integer seed");
    s.seed = static_cast<std::uint64_t>(v);
  }
  return s;
}

/// `actuator` (docs/reference/scenario.md): `limit` and `rate_limit` a positive number (every
/// channel) or one per channel (counted by the assembly), `delay` a number >= 0.
ActuatorSpec parse_actuator(const JsonNode& node) {
  if (!node.is_object()) node.fail("an object with any of `limit`, `rate_limit`, `delay`, `gain`");
  node.only_keys({"limit", "rate_limit", "delay", "gain"});
  ActuatorSpec a;
  a.given = true;
  auto values = [](const JsonNode& n) {
    if (n.is_number()) return std::vector<double>{n.positive()};
    if (!n.is_array() || n.size() == 0) n.fail("a positive number or an array of positive numbers, one per channel");
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(n[i].positive());
    return v;
  };
  if (const auto v = node.get("limit")) a.limit = values(*v);
  if (const auto v = node.get("rate_limit")) a.rate_limit = values(*v);
  if (const auto v = node.get("delay")) a.delay = v->non_negative();
  if (const auto v = node.get("gain")) a.gain = values(*v);
  return a;
}

SimulationSpec parse_simulation(const JsonNode& node) {
  node.only_keys({"integrator", "method", "order", "table", "t_final", "rtol", "atol", "log_every", "log_period",
                  "min_singular_value", "max_step", "max_steps", "max_seconds"});
  SimulationSpec s;
  std::string integrator = "cvode", method = "adams";
  if (const auto v = node.get("integrator")) integrator = v->one_of({"cvode", "arkode_erk"});
  if (const auto v = node.get("method")) method = v->one_of({"adams", "bdf"});
  s.integrator = integrator == "arkode_erk" ? simulation::Method::arkode_erk
                 : method == "bdf"          ? simulation::Method::cvode_bdf
                                            : simulation::Method::cvode_adams;
  if (const auto v = node.get("order")) {
    const long o = v->integer();
    if (o < 2 || o > 8) v->fail("an explicit Runge-Kutta order between 2 and 8");
    s.order = static_cast<int>(o);
  }
  // ARKODE 6.4's embedded ERK tables (ARKODE_ERKTableID without KNOTH_WOLKE_3_3, which has no
  // embedding for adaptive steps); the integrator checks the same list.
  if (const auto v = node.get("table")) {
    if (s.integrator != simulation::Method::arkode_erk) v->fail("no table: it applies to \"integrator\": \"arkode_erk\" only");
    s.table =
        v->one_of({"ARKODE_HEUN_EULER_2_1_2", "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
                   "ARKODE_ZONNEVELD_5_3_4", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_SAYFY_ABURUB_6_3_4", "ARKODE_CASH_KARP_6_4_5",
                   "ARKODE_FEHLBERG_6_4_5", "ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",
                   "ARKODE_FEHLBERG_13_7_8", "ARKODE_ARK437L2SA_ERK_7_3_4", "ARKODE_ARK548L2SAb_ERK_8_4_5"});
  }
  if (const auto v = node.get("t_final")) s.t_final = v->positive();
  if (const auto v = node.get("rtol")) s.rtol = v->positive();
  if (const auto v = node.get("atol")) s.atol = v->positive();
  if (const auto v = node.get("log_every")) {
    const long k = v->integer();
    if (k < 1) v->fail("a positive integer");
    s.log_every = static_cast<int>(k);
  }
  if (const auto v = node.get("log_period")) s.log_period = v->positive();
  if (const auto v = node.get("min_singular_value")) s.min_singular_value = v->non_negative();
  if (const auto v = node.get("max_step")) s.max_step = v->non_negative();
  if (const auto v = node.get("max_steps")) {
    s.max_steps = v->integer();
    if (s.max_steps < 1) v->fail("a positive integer (the run's budget of integrator steps)");
  }
  if (const auto v = node.get("max_seconds")) s.max_seconds = v->positive();
  return s;
}

}  // namespace

Scenario parse_scenario(const json& document, const std::string& file, RobotLibrary* robots) {
  RobotLibrary own;
  RobotLibrary& lib = robots ? *robots : own;
  Scenario sc;
  sc.file = file;
  sc.dir = std::filesystem::path(file).parent_path().string();
  const JsonNode root(document, file);
  root.only_keys({"name", "description", "system", "controller_model", "trajectory", "initial", "controller", "sampling",
                  "sensor", "actuator", "simulation"});
  sc.name = root["name"].string();
  if (sc.name.empty() || sc.name.find_first_of("/\\") != std::string::npos) root["name"].fail("a non-empty name without slashes");
  if (const auto d = root.get("description")) sc.description = d->string();
  sc.system = parse_system(root["system"], sc.dir, nullptr, lib);
  if (const auto cm = root.get("controller_model")) sc.controller_model = parse_system(*cm, sc.dir, &sc.system, lib);
  sc.trajectory = parse_trajectory(root["trajectory"]);
  if (const auto init = root.get("initial")) sc.initial = parse_initial(*init, sc.manipulator(), sc.system.joint_space);
  if (sc.manipulator())  // what the robot reader ignored (URDF tags), said once per scenario
    for (const auto& note : sc.system.robot->notes) sc.warnings.push_back(note);
  sc.controller = parse_controller(root["controller"]);
  if (const auto smp = root.get("sampling")) {
    smp->only_keys({"period"});
    sc.period = (*smp)["period"].non_negative();
  }
  if (const auto sen = root.get("sensor")) {
    sc.sensor = parse_sensor(*sen);
    if (sc.period == 0.0) {
      sc.sensor.present = false;
      sc.warnings.push_back(file + ": sensor: ignored in continuous time (sampling.period = 0): exact measurements");
    }
  }
  if (const auto act = root.get("actuator")) sc.actuator = parse_actuator(*act);
  if (const auto sim = root.get("simulation")) sc.simulation = parse_simulation(*sim);
  if (sc.controller.velocity == controllers::VelocitySource::difference && sc.period == 0.0)
    root["controller"]["velocity"].fail(
        "`true` or `quaternion_filter` in continuous time (`difference` needs sampling.period > 0)");
  return sc;
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_json_file(path), path); }

}  // namespace ofc::io
