#include "scenario/knob.hpp"

#include <algorithm>

#include "scenario/dotted_path.hpp"
#include "scenario/input_error.hpp"
#include "scenario/knob_reader.hpp"
#include "scenario/system_factory.hpp"

namespace ofc::scenario {

KnobValue KnobValue::of_numbers(std::vector<double> v) {
  KnobValue k;
  k.kind = Kind::numbers;
  k.numbers = std::move(v);
  return k;
}

KnobValue KnobValue::of_rows(std::vector<std::vector<double>> r) {
  KnobValue k;
  k.kind = Kind::rows;
  k.rows = std::move(r);
  return k;
}

KnobValue KnobValue::of_word(std::string w) {
  KnobValue k;
  k.kind = Kind::word;
  k.word = std::move(w);
  return k;
}

namespace {

using knobs::Match;
using knobs::Setter;

/// Whether a knob changes the immutable Problem (plant, controller model, desired motion:
/// assembled again for every run) or only the per-run Instance.
enum class Touches {
  instance,
  problem,
  /// initial.position of free bodies: their position motion starts there unless
  /// trajectory.position.start says otherwise.
  motion_start,
};

/// One row of the table: a path pattern, what the knob touches, and the maker of its setter
/// (which checks the indices against the system's sizes and reads the value with io's words).
/// A pattern's segments are keys, `<gain>` (Kp, Kv, Lambda_d, Lp, Lv, Lambda_e), `<friction>`
/// (Fv, Fc, Fs, vs, eps), `<model>` (system, controller_model) or `<word>` (any key), and
/// `[i]` (any index).
struct Rule {
  const char* pattern;
  Touches touches;
  Setter (*make)(const Match&);
};

// docs/reference/sweep.md lists the same paths.
const Rule kRules[] = {
    {"controller.<gain>", Touches::instance, knobs::gain_whole},
    {"controller.<gain>.<block>", Touches::instance, knobs::gain_block},
    {"controller.<gain>.<block>[i]", Touches::instance, knobs::gain_block},
    {"controller.filter_tau", Touches::instance, knobs::filter_tau},
    {"controller.velocity", Touches::instance, knobs::velocity_source},
    {"controller.initial_velocity_estimate", Touches::instance, knobs::initial_velocity_estimate},
    {"controller.initial_velocity_estimate[i]", Touches::instance, knobs::initial_velocity_estimate},
    {"sampling.period", Touches::instance, knobs::sampling_period},
    {"sensor.noise_power", Touches::instance, knobs::sensor_noise_power},
    {"sensor.noise_std", Touches::instance, knobs::sensor_noise_std},
    {"sensor.noise_std[i]", Touches::instance, knobs::sensor_noise_std},
    {"sensor.bits", Touches::instance, knobs::sensor_bits},
    {"sensor.bits[i]", Touches::instance, knobs::sensor_bits},
    {"sensor.range", Touches::instance, knobs::sensor_range},
    {"sensor.seed", Touches::instance, knobs::sensor_seed},
    {"actuator.delay", Touches::instance, knobs::actuator_delay},
    {"actuator.<limit>", Touches::instance, knobs::actuator_limits},
    {"actuator.<limit>[i]", Touches::instance, knobs::actuator_limits},
    {"simulation.<simulation>", Touches::instance, knobs::simulation_setting},
    {"trajectory.duration", Touches::problem, knobs::trajectory_duration},
    {"trajectory.attitude[i].angle", Touches::problem, knobs::trajectory_angle},
    {"trajectory.attitude[i].axis", Touches::problem, knobs::trajectory_axis},
    {"trajectory.attitude[i].axis[i]", Touches::problem, knobs::trajectory_axis},
    {"trajectory.attitude[i].start", Touches::problem, knobs::trajectory_start},
    {"trajectory.position.<position>", Touches::problem, knobs::trajectory_position},
    {"trajectory.position.<position>[i]", Touches::problem, knobs::trajectory_position},
    {"initial.<joints>", Touches::problem, knobs::initial_joints},  // the arm's motion starts at FK(q(0))
    {"initial.<joints>[i]", Touches::problem, knobs::initial_joints},
    {"initial.position", Touches::motion_start, knobs::initial_per_body},
    {"initial.position[i]", Touches::motion_start, knobs::initial_per_body},
    {"initial.position[i][i]", Touches::motion_start, knobs::initial_per_body},
    {"initial.<body>", Touches::instance, knobs::initial_per_body},
    {"initial.<body>[i]", Touches::instance, knobs::initial_per_body},
    {"initial.<body>[i][i]", Touches::instance, knobs::initial_per_body},
    {"<model>.inertia", Touches::problem, knobs::body_inertia},
    {"<model>.inertia[i]", Touches::problem, knobs::body_inertia},
    {"<model>.bodies[i].<body_parameter>", Touches::problem, knobs::bodies_entry},
    {"<model>.friction.<friction>", Touches::problem, knobs::friction},
    {"<model>.friction.<friction>[i]", Touches::problem, knobs::friction},
};

/// The keys a `<...>` segment of a pattern stands for.
std::vector<std::string> choices(const std::string& wildcard) {
  if (wildcard == "gain") return {"Kp", "Kv", "Lambda_d", "Lp", "Lv", "Lambda_e"};
  if (wildcard == "block") return {"position", "attitude"};
  if (wildcard == "limit") return {"limit", "rate_limit", "gain"};
  if (wildcard == "simulation")
    return {"t_final",     "rtol",      "atol",      "log_period", "min_singular_value", "max_step",
            "max_seconds", "max_steps", "log_every", "order",      "integrator",         "method"};
  if (wildcard == "position") return {"start", "displacement"};
  if (wildcard == "joints") return {"q", "qdot"};
  if (wildcard == "body") return {"attitude", "attitude_error", "velocity", "linear_velocity"};
  if (wildcard == "model") return {"system", "controller_model"};
  if (wildcard == "body_parameter") return {"inertia", "mass"};
  return {"Fv", "Fc", "Fs", "vs", "eps"};  // friction
}

/// Matches `p` against `pattern`, filling the words of its wildcards and its indices.
bool matches(const std::string& pattern, const std::vector<PathPart>& p, Match& m) {
  std::vector<std::string> tokens;  // "key", "<wildcard>" or "[i]"
  std::string cur;
  for (char c : pattern) {
    if (c == '.' || c == '[') {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
    } else if (c == ']') {
      tokens.push_back("[i]");
      cur.clear();  // the "i" between the brackets
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) tokens.push_back(cur);
  if (tokens.size() != p.size()) return false;
  m.words.clear();
  m.indices.clear();
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::string& t = tokens[k];
    if (t == "[i]") {
      if (!p[k].element()) return false;
      m.indices.push_back(p[k].index);
    } else if (p[k].element()) {
      return false;
    } else if (t.front() == '<') {
      const auto allowed = choices(t.substr(1, t.size() - 2));
      if (std::find(allowed.begin(), allowed.end(), p[k].key) == allowed.end()) return false;
      m.words.push_back(p[k].key);
    } else if (t != p[k].key) {
      return false;
    }
  }
  return true;
}

/// What a path that matches no row is not, by its first key.
std::string not_a_setting(const Scenario& base, const std::string& root) {
  if (root == "controller") return std::string("not a setting of the ") + name(base.controller.type) + " controller";
  if (root == "sampling") return "not a sampling setting (`sampling.period`)";
  if (root == "sensor") return "not a sensor setting";
  if (root == "actuator") return "not an actuator setting (`actuator.limit`, `actuator.rate_limit`, `actuator.delay`)";
  if (root == "simulation") return "not a simulation setting that a knob may vary";
  if (root == "trajectory") return "not a trajectory setting that a knob may vary";
  if (root == "initial") return "not an initial-state entry";
  if (root == "system" || root == "controller_model")
    return std::string("not a setting of the ") + name(base.system.type) + " that a knob may vary";
  return "not a scenario block a knob may vary";
}

knobs::SystemSizes sizes_of(const systems::MechanicalSystem& plant) {
  const systems::Layout L = plant.layout();
  return {plant.coordinate_count(), plant.actuator_count(), plant.free_body_count(), plant.joint_count(), L.n, L.l};
}

}  // namespace

Knob Knob::compile(const std::string& path, const Scenario& base) {
  return compile(path, base, *make_system(base, base.system, nullptr));
}

Knob Knob::compile(const std::string& path, const Scenario& base, const systems::MechanicalSystem& plant) {
  std::vector<PathPart> p;
  try {
    p = parse_dotted_path(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(base.file, path, e.what());
  }
  const knobs::SystemSizes sizes = sizes_of(plant);
  Match m{base, sizes, path, {}, {}};
  for (const Rule& rule : kRules) {
    if (!matches(rule.pattern, p, m)) continue;
    const bool problem =
        rule.touches == Touches::problem || (rule.touches == Touches::motion_start && !base.trajectory.position_start);
    return Knob(path, problem, rule.make(m));
  }
  knobs::not_a_knob(m, not_a_setting(base, p[0].key));
}

}  // namespace ofc::scenario
