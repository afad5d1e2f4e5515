#include "scenario/knob.hpp"

#include "systems/robot_chain.hpp"

#include <cmath>
#include <sstream>

#include "math/inertia.hpp"
#include "scenario/dotted_path.hpp"
#include "scenario/input_error.hpp"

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

/// A number as the reader's messages show it: what a sweep or tuner computed can be NaN or
/// infinite, which no file can hold.
std::string shown(double x) {
  if (std::isnan(x)) return "NaN (a computed value)";
  if (std::isinf(x)) return x > 0 ? "+infinity (a computed value)" : "-infinity (a computed value)";
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

std::string shown(const KnobValue& v) {
  std::ostringstream os;
  auto list = [&](const std::vector<double>& x) {
    os << '[';
    for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << shown(x[i]);
    os << ']';
  };
  switch (v.kind) {
    case KnobValue::Kind::number: os << shown(v.number); break;
    case KnobValue::Kind::numbers: list(v.numbers); break;
    case KnobValue::Kind::rows:
      os << '[';
      for (std::size_t i = 0; i < v.rows.size(); ++i) {
        if (i) os << ", ";
        list(v.rows[i]);
      }
      os << ']';
      break;
    case KnobValue::Kind::word: os << '"' << v.word << '"'; break;
  }
  return os.str();
}

/// Reads a knob's value as its key expects, with the reader's words (io/json_reader).
class Reader {
 public:
  Reader(const Scenario& s, const std::string& path, const KnobValue& v) : s_(s), path_(path), v_(v) {}

  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(s_.file, path_, "expected " + expected + ", got " + shown(v_));
  }
  double number() const {
    if (v_.kind != KnobValue::Kind::number) fail("a number");
    if (!std::isfinite(v_.number)) fail("a finite number");
    return v_.number;
  }
  double positive() const {
    const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
    if (!(x > 0.0) || !std::isfinite(x)) fail("a positive number");
    return x;
  }
  double non_negative() const {
    const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
    if (!(x >= 0.0) || !std::isfinite(x)) fail("a non-negative number");
    return x;
  }
  long integer(long lo, long hi, const std::string& expected) const {
    const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
    if (!(std::floor(x) == x) || x < static_cast<double>(lo) || x > static_cast<double>(hi)) fail(expected);
    return static_cast<long>(x);
  }
  /// An array of numbers (`n` of them when n > 0), each finite.
  std::vector<double> numbers(std::size_t n = 0) const {
    if (v_.kind != KnobValue::Kind::numbers || (n > 0 && v_.numbers.size() != n) || v_.numbers.empty())
      fail(n > 0 ? "an array of " + std::to_string(n) + " numbers" : "an array of numbers");
    for (double x : v_.numbers)
      if (!std::isfinite(x)) fail("an array of finite numbers");
    return v_.numbers;
  }
  /// A number or an array of numbers, each satisfying `ok`.
  template <class Ok>
  std::vector<double> number_or_numbers(Ok ok, const std::string& expected) const {
    std::vector<double> v = v_.kind == KnobValue::Kind::number ? std::vector<double>{v_.number} : v_.numbers;
    if ((v_.kind != KnobValue::Kind::number && v_.kind != KnobValue::Kind::numbers) || v.empty()) fail(expected);
    for (double x : v)
      if (!std::isfinite(x) || !ok(x)) fail(expected);
    return v;
  }
  const std::string& word(std::initializer_list<const char*> allowed) const {
    std::string list;
    for (const char* a : allowed) {
      if (v_.kind == KnobValue::Kind::word && v_.word == a) return v_.word;
      list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
    }
    fail("one of " + list);
  }
  Matrix3d inertia() const {
    Matrix3d I;
    if (v_.kind == KnobValue::Kind::numbers && v_.numbers.size() == 3) {
      I = Vector3d(v_.numbers[0], v_.numbers[1], v_.numbers[2]).asDiagonal();
    } else if (v_.kind == KnobValue::Kind::rows && v_.rows.size() == 3 && v_.rows[0].size() == 3 && v_.rows[1].size() == 3 &&
               v_.rows[2].size() == 3) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = v_.rows[r][c];
    } else {
      fail("a diagonal [Ixx, Iyy, Izz] or a 3x3 array");
    }
    if (!symmetric_positive_definite(I)) fail("a symmetric positive-definite inertia");
    return I;
  }
  Quaternion quaternion() const {
    const auto v = numbers(4);
    const Quaternion q(v[0], Vector3d(v[1], v[2], v[3]));
    if (std::abs(q.norm() - 1.0) > 1e-3) fail("a unit quaternion [eta, e1, e2, e3] (norm within 1e-3 of 1)");
    return q.normalized();
  }
  Vector3d vector3() const {
    const auto v = numbers(3);
    return {v[0], v[1], v[2]};
  }
  const Scenario& scenario() const { return s_; }

 private:
  const Scenario& s_;
  std::string path_;  // by value: callers pass literals
  const KnobValue& v_;
};

using Setter = std::function<void(Scenario&, const KnobValue&)>;

[[noreturn]] void not_a_knob(const Scenario& base, const std::string& path, const std::string& why) {
  throw InputError(base.file, path, why + " (docs/reference/sweep.md lists what a sweep or a tuning may vary)");
}

/// Joints of the arm: a URDF robot's chain length, 6 for a DH file.
int arm_joints(const Scenario& s) { return s.system.robot && s.system.robot->chain ? s.system.robot->chain->n() : 6; }

int coordinate_count(const Scenario& s) {
  if (s.manipulator()) return arm_joints(s);
  const int k = static_cast<int>(s.system.bodies.size());
  return s.system.type == SystemType::rigid_bodies && s.system.translation ? 7 * k : 4 * k;
}

/// Element `i` of a per-block or per-channel list written as one value or one per item: the list
/// is widened to `count` items first (one number stands for all).
template <class T>
void set_element(std::vector<T>& v, long i, int count, const T& x, const Reader& r) {
  if (i >= count) r.fail("an index below " + std::to_string(count));
  if (v.size() == 1 && count > 1) v.assign(static_cast<std::size_t>(count), v[0]);
  if (v.size() != static_cast<std::size_t>(count)) r.fail("a base scenario with " + std::to_string(count) + " values to set one of");
  v[static_cast<std::size_t>(i)] = x;
}

// ---- controller -------------------------------------------------------------------------------

GainSpec* gain(ControllerSpec& c, const std::string& k) {
  if (k == "Kp") return &c.Kp;
  if (k == "Kv") return &c.Kv;
  if (k == "Lambda_d") return &c.Lambda_d;
  if (k == "Lp") return &c.Lp;
  if (k == "Lv") return &c.Lv;
  if (k == "Lambda_e") return &c.Lambda_e;
  return nullptr;
}

Setter controller_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() > 1 ? p[1].key : std::string();
  const bool of = base.output_feedback();
  const bool observer = k == "Lp" || k == "Lv" || k == "Lambda_e";
  if (ControllerSpec probe; gain(probe, k) && (of || !observer)) {
    const bool joint_space = base.manipulator() && base.system.joint_space;  // R^n, l = 0
    const int n = joint_space ? arm_joints(base)
                  : base.has_position() ? (base.manipulator() ? 3 : 3 * static_cast<int>(base.system.bodies.size())) : 0;
    const int l = joint_space ? 0 : base.manipulator() ? 1 : static_cast<int>(base.system.bodies.size());
    if (p.size() == 2)
      return [k](Scenario& s, const KnobValue& v) {
        GainSpec& g = *gain(s.controller, k);
        g.value = Reader(s, "controller." + k, v).positive();
        g.scalar = true;
        g.given = true;
        g.position.clear();
        g.attitude.clear();
      };
    const std::string& block = p[2].key;
    if ((block == "position" && n > 0) || block == "attitude") {
      const bool pos = block == "position";
      const int count = pos ? n : l;
      const long element = p.size() == 4 && p[3].element() ? p[3].index : -1;
      if (p.size() > 4 || (p.size() == 4 && element < 0)) not_a_knob(base, path, "not a gain block or one of its elements");
      return [k, pos, count, element, has_position = n > 0, path](Scenario& s, const KnobValue& v) {
        GainSpec& g = *gain(s.controller, k);
        if (g.scalar) {  // a gain written as one number: into its blocks first
          g.scalar = false;
          g.attitude = {g.value};
          if (has_position) g.position = {g.value};
        }
        std::vector<double>& b = pos ? g.position : g.attitude;
        const Reader r(s, path, v);
        if (element >= 0) set_element(b, element, count, r.positive(), r);
        else b = r.number_or_numbers([](double x) { return x > 0; }, "a positive number or a non-empty array of positive numbers");
        g.given = true;
      };
    }
    if (block == "position") not_a_knob(base, path, "not expected: this system has no position coordinates (n = 0)");
    not_a_knob(base, path, "expected `position` or `attitude` after a gain");
  }
  if (p.size() == 2 && !of && k == "filter_tau")
    return [](Scenario& s, const KnobValue& v) { s.controller.filter_tau = Reader(s, "controller.filter_tau", v).positive(); };
  if (p.size() == 2 && !of && k == "velocity")
    return [](Scenario& s, const KnobValue& v) {
      const Reader r(s, "controller.velocity", v);
      const std::string& w = r.word({"true", "quaternion_filter", "difference"});
      s.controller.velocity = w == "true" ? controllers::VelocitySource::true_velocity
                              : w == "difference" ? controllers::VelocitySource::difference
                                                  : controllers::VelocitySource::quaternion_filter;
      if (s.controller.velocity == controllers::VelocitySource::quaternion_filter && !(s.controller.filter_tau > 0))
        r.fail("a velocity source whose settings the base scenario has (`quaternion_filter` needs controller.filter_tau)");
      if (s.controller.velocity == controllers::VelocitySource::difference && s.period == 0.0)
        r.fail("`true` or `quaternion_filter` in continuous time (`difference` needs sampling.period > 0)");
    };
  if (of && k == "initial_velocity_estimate" && (p.size() == 2 || (p.size() == 3 && p[2].element()))) {
    const long i = p.size() == 3 ? p[2].index : -1;
    return [i, path](Scenario& s, const KnobValue& v) {
      const Reader r(s, path, v);
      auto& e = s.controller.initial_velocity_estimate;
      if (i < 0) e = r.numbers();
      else if (i < static_cast<long>(e.size())) e[static_cast<std::size_t>(i)] = r.number();
      else r.fail("a base scenario whose controller.initial_velocity_estimate has an element " + std::to_string(i));
    };
  }
  not_a_knob(base, path, std::string("not a setting of the ") + name(base.controller.type) + " controller");
}

// ---- sampling, sensor, simulation -------------------------------------------------------------

/// A sensor block exists once a knob writes into it; continuous time ignores it (as the reader does).
SensorSpec& sensor_of(Scenario& s) {
  s.sensor.given = true;
  s.sensor.present = s.period > 0.0;
  return s.sensor;
}

Setter sensor_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() > 1 ? p[1].key : std::string();
  const long i = p.size() == 3 && p[2].element() ? p[2].index : -1;
  if (p.size() > 3 || (p.size() == 3 && i < 0)) not_a_knob(base, path, "not a sensor setting");
  if (k == "noise_power" && i < 0)
    return [](Scenario& s, const KnobValue& v) {
      const Reader r(s, "sensor.noise_power", v);
      if (!s.sensor.noise_std.empty()) r.fail("either `noise_power` or `noise_std`, not both (the base has noise_std)");
      sensor_of(s).noise_power = r.non_negative();
    };
  if (k == "noise_std")
    return [i, path](Scenario& s, const KnobValue& v) {
      const Reader r(s, path, v);
      if (s.sensor.noise_power) r.fail("either `noise_power` or `noise_std`, not both (the base has noise_power)");
      auto& sd = sensor_of(s).noise_std;
      if (i >= 0) set_element(sd, i, coordinate_count(s), r.non_negative(), r);
      else sd = r.number_or_numbers([](double x) { return x >= 0; }, "a non-negative number or an array of them");
    };
  if (k == "bits")
    return [i, path](Scenario& s, const KnobValue& v) {
      const Reader r(s, path, v);
      auto& b = sensor_of(s).bits;
      if (i >= 0) {
        set_element(b, i, coordinate_count(s), r.integer(0, 52, "a number of bits between 0 (this channel not quantised) and 52"), r);
      } else if (v.kind == KnobValue::Kind::number) {
        b = {r.integer(1, 52, "a number of bits between 1 and 52 (leave `bits` out for no quantiser)")};
      } else {
        const auto all = r.number_or_numbers([](double x) { return std::floor(x) == x && x >= 0 && x <= 52; },
                                             "an array of bit counts between 0 and 52");
        b.assign(all.begin(), all.end());
      }
    };
  if (k == "range" && i < 0)
    return [](Scenario& s, const KnobValue& v) {
      const Reader r(s, "sensor.range", v);
      std::vector<std::vector<double>> rows = v.kind == KnobValue::Kind::rows ? v.rows : std::vector<std::vector<double>>{r.numbers(2)};
      std::vector<std::pair<double, double>> ranges;
      for (const auto& row : rows) {
        if (row.size() != 2 || !(row[1] > row[0]) || !std::isfinite(row[0]) || !std::isfinite(row[1])) r.fail("a range [lo, hi] with hi > lo, or one per channel");
        ranges.emplace_back(row[0], row[1]);
      }
      sensor_of(s).ranges = std::move(ranges);
    };
  if (k == "seed" && i < 0)
    return [](Scenario& s, const KnobValue& v) {
      sensor_of(s).seed = static_cast<std::uint64_t>(Reader(s, "sensor.seed", v).integer(0, 9007199254740992L, "a non-negative integer seed"));
    };
  not_a_knob(base, path, "not a sensor setting");
}

// ---- actuator ---------------------------------------------------------------------------------

/// Channels of the actuator command: u (p = n + 3l) for free bodies, the 6 joint torques.
int actuator_count(const Scenario& s) {
  if (s.manipulator()) return 6;
  const int k = static_cast<int>(s.system.bodies.size());
  return s.system.type == SystemType::rigid_bodies && s.system.translation ? 6 * k : 3 * k;
}

/// `actuator.limit`, `actuator.rate_limit`, `actuator.gain` (a number for every channel, an array,
/// or `[i]` one channel) and `actuator.delay`; setting any of them makes an `actuator` block.
Setter actuator_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() >= 2 ? p[1].key : std::string();
  const long i = p.size() == 3 && p[2].element() ? p[2].index : -1;
  const bool shape_ok = p.size() == 2 && !p[1].element();
  if (k == "delay" && shape_ok)
    return [path](Scenario& s, const KnobValue& v) {
      s.actuator.delay = Reader(s, path, v).non_negative();
      s.actuator.given = true;
    };
  if ((k == "limit" || k == "rate_limit" || k == "gain") && (shape_ok || i >= 0)) {
    return [k, i, path](Scenario& s, const KnobValue& v) {
      const Reader r(s, path, v);
      std::vector<double>& field = k == "limit" ? s.actuator.limit : k == "gain" ? s.actuator.gain : s.actuator.rate_limit;
      if (k == "gain" && i >= 0 && field.empty()) field.assign(1, 1.0);  // the unstressed channels keep 1
      if (i >= 0) set_element(field, i, actuator_count(s), r.positive(), r);
      else field = r.number_or_numbers([](double x) { return x > 0; }, "a positive number or an array of them, one per channel");
      s.actuator.given = true;
    };
  }
  not_a_knob(base, path, "not an actuator setting (`actuator.limit`, `actuator.rate_limit`, `actuator.gain`, `actuator.delay`)");
}

Setter simulation_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() == 2 ? p[1].key : std::string();
  using S = SimulationSpec;
  auto positive = [path](double S::*field) {
    return [field, path](Scenario& s, const KnobValue& v) { s.simulation.*field = Reader(s, path, v).positive(); };
  };
  auto non_negative = [path](double S::*field) {
    return [field, path](Scenario& s, const KnobValue& v) { s.simulation.*field = Reader(s, path, v).non_negative(); };
  };
  if (k == "t_final") return [](Scenario& s, const KnobValue& v) { s.simulation.t_final = Reader(s, "simulation.t_final", v).positive(); };
  if (k == "rtol") return positive(&S::rtol);
  if (k == "atol") return positive(&S::atol);
  if (k == "log_period") return positive(&S::log_period);
  if (k == "min_singular_value") return non_negative(&S::min_singular_value);
  if (k == "max_step") return non_negative(&S::max_step);
  if (k == "max_seconds") return positive(&S::max_seconds);
  if (k == "max_steps")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.max_steps = Reader(s, "simulation.max_steps", v).integer(1, 1L << 62, "a positive integer (the run's budget of integrator steps)");
    };
  if (k == "log_every")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.log_every = static_cast<int>(Reader(s, "simulation.log_every", v).integer(1, 1L << 30, "a positive integer"));
    };
  if (k == "order")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.order = static_cast<int>(Reader(s, "simulation.order", v).integer(2, 8, "an explicit Runge-Kutta order between 2 and 8"));
    };
  if (k == "integrator")
    return [](Scenario& s, const KnobValue& v) {
      const bool erk = Reader(s, "simulation.integrator", v).word({"cvode", "arkode_erk"}) == "arkode_erk";
      const bool bdf = s.simulation.integrator == simulation::Method::cvode_bdf;
      s.simulation.integrator = erk ? simulation::Method::arkode_erk : bdf ? simulation::Method::cvode_bdf : simulation::Method::cvode_adams;
    };
  if (k == "method")
    return [](Scenario& s, const KnobValue& v) {
      const bool bdf = Reader(s, "simulation.method", v).word({"adams", "bdf"}) == "bdf";
      if (s.simulation.integrator != simulation::Method::arkode_erk)  // CVODE's method; ERK has none
        s.simulation.integrator = bdf ? simulation::Method::cvode_bdf : simulation::Method::cvode_adams;
    };
  not_a_knob(base, path, "not a simulation setting that a knob may vary");
}

// ---- trajectory and initial state -------------------------------------------------------------

Setter trajectory_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() > 1 ? p[1].key : std::string();
  if (k == "duration" && p.size() == 2)
    return [](Scenario& s, const KnobValue& v) { s.trajectory.duration = Reader(s, "trajectory.duration", v).positive(); };
  if (k == "attitude" && p.size() >= 4 && p[2].element() && p.size() <= 5) {
    const std::size_t i = static_cast<std::size_t>(p[2].index);
    if (i >= base.trajectory.attitude.size()) not_a_knob(base, path, "the base scenario has no trajectory.attitude[" + std::to_string(i) + "]");
    const std::string& f = p[3].key;
    const long j = p.size() == 5 && p[4].element() ? p[4].index : -1;
    if (f == "angle" && p.size() == 4)
      return [i, path](Scenario& s, const KnobValue& v) { s.trajectory.attitude[i].angle = Reader(s, path, v).number(); };
    if (f == "axis" && (p.size() == 4 || j >= 0))
      return [i, j, path](Scenario& s, const KnobValue& v) {
        const Reader r(s, path, v);
        Vector3d& axis = s.trajectory.attitude[i].axis;
        if (j > 2) r.fail("an index below 3");
        if (j >= 0) axis[j] = r.number();
        else axis = r.vector3();
        if (!(axis.norm() > 1e-12)) r.fail("a non-zero axis");
      };
    if (f == "start" && p.size() == 4)
      return [i, path](Scenario& s, const KnobValue& v) { s.trajectory.attitude[i].start = Reader(s, path, v).quaternion(); };
  }
  if (k == "position" && base.has_position() && (p.size() == 3 || (p.size() == 4 && p[3].element()))) {
    const bool start = p[2].key == "start";
    const long j = p.size() == 4 ? p[3].index : -1;
    if (start || p[2].key == "displacement")
      return [start, j, path](Scenario& s, const KnobValue& v) {
        const Reader r(s, path, v);
        std::vector<double>* target = &s.trajectory.displacement;
        if (start) {
          if (!s.trajectory.position_start && j >= 0) r.fail("a base scenario that writes trajectory.position.start");
          if (!s.trajectory.position_start) s.trajectory.position_start.emplace();
          target = &*s.trajectory.position_start;
        }
        if (j < 0) *target = r.numbers();
        else if (j < static_cast<long>(target->size())) (*target)[static_cast<std::size_t>(j)] = r.number();
        else r.fail("a base scenario with an element " + std::to_string(j) + " there");
      };
  }
  not_a_knob(base, path, "not a trajectory setting that a knob may vary");
}

/// A per-body list of the initial state (`initial.attitude` ...): the whole list, one body's
/// entry `[i]` or one component `[i][j]`.
template <class T, class Read>
Setter per_body(std::vector<T> InitialSpec::*field, long i, long j, std::string path, Read read) {
  return [=](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    std::vector<T>& list = s.initial.*field;
    const std::size_t bodies = s.system.bodies.size();
    if (i < 0) {
      list.clear();
      if (v.kind == KnobValue::Kind::rows)
        for (const auto& row : v.rows) list.push_back(read(Reader(s, path, KnobValue::of_numbers(row))));
      else list.push_back(read(r));  // one body's entry, bare
      return;
    }
    if (list.empty() || static_cast<std::size_t>(i) >= list.size())
      r.fail("a base scenario whose " + path.substr(0, path.find('[')) + " has an entry " + std::to_string(i) + " (of " + std::to_string(bodies) + ")");
    if (j < 0) {
      list[static_cast<std::size_t>(i)] = read(r);
    } else {
      Eigen::Matrix<double, Eigen::Dynamic, 1> c(static_cast<Eigen::Index>(sizeof(T) / sizeof(double)));
      if constexpr (std::is_same_v<T, Quaternion>) c = list[static_cast<std::size_t>(i)].to_vector();
      else c = list[static_cast<std::size_t>(i)];
      if (j >= c.size()) r.fail("an index below " + std::to_string(c.size()));
      c[j] = r.number();
      list[static_cast<std::size_t>(i)] = read(Reader(s, path, KnobValue::of_numbers(std::vector<double>(c.data(), c.data() + c.size()))));
    }
  };
}

Setter initial_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const std::string& k = p.size() > 1 ? p[1].key : std::string();
  const long i = p.size() >= 3 && p[2].element() ? p[2].index : -1;
  const long j = p.size() == 4 && p[3].element() ? p[3].index : -1;
  if (p.size() > 4 || (p.size() >= 3 && i < 0) || (p.size() == 4 && j < 0)) not_a_knob(base, path, "not an initial-state entry");
  if (base.manipulator()) {
    if ((k == "q" || k == "qdot") && p.size() <= 3) {
      const bool q = k == "q";
      const int joints = arm_joints(base);
      return [q, i, path, joints](Scenario& s, const KnobValue& v) {
        const Reader r(s, path, v);
        auto& target = q ? s.initial.q : s.initial.qdot;
        if (i < 0) target = r.numbers(static_cast<std::size_t>(joints));
        else if (target && i < joints) (*target)[static_cast<std::size_t>(i)] = r.number();
        else r.fail("a base scenario that writes initial." + std::string(q ? "q" : "qdot") + " (" + std::to_string(joints) + " joints)");
      };
    }
    not_a_knob(base, path, "not an initial state of the manipulator (initial.q, initial.qdot)");
  }
  auto vec3 = [](const Reader& r) { return r.vector3(); };
  if (k == "attitude")
    return per_body<Quaternion>(&InitialSpec::attitude, i, j, path, [](const Reader& r) {
      if (!r.scenario().initial.attitude_error.empty()) r.fail("either `attitude` or `attitude_error`, not both (the base has attitude_error)");
      return r.quaternion();
    });
  if (k == "attitude_error")
    return per_body<Vector3d>(&InitialSpec::attitude_error, i, j, path, [](const Reader& r) {
      if (!r.scenario().initial.attitude.empty()) r.fail("either `attitude` or `attitude_error`, not both (the base has attitude)");
      const Vector3d e = r.vector3();
      if (!(e.norm() < 1.0)) r.fail("a quaternion vector part with norm below 1 (eta~_d(0) > 0)");
      return e;
    });
  if (k == "velocity") return per_body<Vector3d>(&InitialSpec::velocity, i, j, path, vec3);
  if (k == "position" || k == "linear_velocity") {
    if (!base.has_position()) not_a_knob(base, path, "not expected without translation");
    return per_body<Vector3d>(k == "position" ? &InitialSpec::position : &InitialSpec::linear_velocity, i, j, path, vec3);
  }
  not_a_knob(base, path, "not an initial-state entry");
}

// ---- plant and controller model ---------------------------------------------------------------

/// The controller model a knob edits: the scenario's, or one written out as a `controller_model`
/// block that names only what the knob sets (the rest is the plant's, as the reader resolves it).
SystemSpec& model_of(Scenario& s, bool controller) {
  if (!controller) return s.system;
  if (!s.controller_model) {
    SystemSpec m;
    m.type = s.system.type;
    m.key = "controller_model";
    m.translation_inherited = true;
    for (BodySpec b : s.system.bodies) {
      b.mass_given = false;  // the plant's mass, as a controller model that leaves it out
      m.bodies.push_back(b);
    }
    m.model_path = s.system.model_path;
    m.robot = s.system.robot;  // friction: none, unless a knob sets it
    s.controller_model = std::move(m);
  }
  return *s.controller_model;
}

Setter friction_knob(const std::string& key, long j, bool controller, const std::string& path) {
  return [=](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    SystemSpec& m = model_of(s, controller);
    if (m.friction_none) r.fail("a base scenario whose " + m.key + ".friction is an object (it is \"none\")");
    if (!m.friction_given) {  // a friction object's missing keys keep the robot file's values
      m.friction = m.robot->friction;
      m.friction_given = true;
    }
    const bool shape = key == "vs" || key == "eps";  // > 0; the levels are >= 0
    const auto ok = [shape](double x) { return shape ? x > 0 : x >= 0; };
    const std::string expected = shape ? "a positive number" : "a non-negative number";
    Vector6d& target = key == "Fv" ? m.friction.Fv : key == "Fc" ? m.friction.Fc : key == "Fs" ? m.friction.Fs : key == "vs" ? m.friction.vs : m.friction.eps;
    if (j >= 6) r.fail("a joint index below 6");
    if (j >= 0) {
      const double x = v.kind == KnobValue::Kind::number ? v.number : NAN;
      if (!std::isfinite(x) || !ok(x)) r.fail(expected);
      target[j] = x;
    } else {
      const auto x = r.number_or_numbers(ok, expected + " or 6 of them, one per joint");
      if (x.size() != 1 && x.size() != 6) r.fail(expected + " or 6 of them, one per joint");
      for (int q = 0; q < 6; ++q) target[q] = x.size() == 1 ? x[0] : x[static_cast<std::size_t>(q)];
    }
    if (key == "Fs") m.friction_Fs_given = true;
    if (!m.friction_Fs_given) m.friction.Fs = m.friction.Fc;  // a missing Fs means Fc
  };
}

Setter system_knob(const std::vector<PathPart>& p, const Scenario& base, const std::string& path) {
  const bool controller = p[0].key == "controller_model";
  const std::string& k = p.size() > 1 ? p[1].key : std::string();
  const SystemType type = base.system.type;
  if (type == SystemType::rigid_body && k == "inertia" && (p.size() == 2 || (p.size() == 3 && p[2].element()))) {
    const long i = p.size() == 3 ? p[2].index : -1;
    return [controller, i, path](Scenario& s, const KnobValue& v) {
      const Reader r(s, path, v);
      Matrix3d& I = model_of(s, controller).bodies[0].inertia;
      if (i > 2) r.fail("an index below 3 (a diagonal element)");
      if (i >= 0) {
        Matrix3d J = I;
        J(i, i) = r.number();
        if (!symmetric_positive_definite(J)) r.fail("a diagonal element that keeps the inertia positive definite");
        I = J;
      } else {
        I = r.inertia();
      }
    };
  }
  if (type == SystemType::rigid_bodies && k == "bodies" && p.size() == 4 && p[2].element()) {
    const std::size_t i = static_cast<std::size_t>(p[2].index);
    const SystemSpec* m = controller ? (base.controller_model ? &*base.controller_model : nullptr) : &base.system;
    if (!m || i >= m->bodies.size()) not_a_knob(base, path, "the base scenario has no " + p[0].key + ".bodies[" + std::to_string(i) + "]");
    if (p[3].key == "inertia")
      return [controller, i, path](Scenario& s, const KnobValue& v) { model_of(s, controller).bodies[i].inertia = Reader(s, path, v).inertia(); };
    if (p[3].key == "mass")
      return [controller, i, path](Scenario& s, const KnobValue& v) {
        BodySpec& b = model_of(s, controller).bodies[i];
        b.mass = Reader(s, path, v).positive();
        b.mass_given = true;
      };
  }
  if (type == SystemType::manipulator && k == "friction" && p.size() >= 3 && p.size() <= 4 && !p[2].element()) {
    const std::string& f = p[2].key;
    const long j = p.size() == 4 && p[3].element() ? p[3].index : -1;
    if ((f == "Fv" || f == "Fc" || f == "Fs" || f == "vs" || f == "eps") && (p.size() == 3 || j >= 0))
      return friction_knob(f, j, controller, path);
  }
  not_a_knob(base, path, std::string("not a setting of the ") + name(type) + " that a knob may vary");
}

}  // namespace

Knob Knob::compile(const std::string& path, const Scenario& base) {
  std::vector<PathPart> p;
  try {
    p = parse_dotted_path(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(base.file, path, e.what());
  }
  const std::string& root = p[0].key;
  if (root == "controller") return Knob(path, false, controller_knob(p, base, path));
  if (root == "sampling" && p.size() == 2 && p[1].key == "period")
    return Knob(path, false, [](Scenario& s, const KnobValue& v) {
      const Reader r(s, "sampling.period", v);
      s.period = r.non_negative();
      if (s.period == 0.0 && s.controller.velocity == controllers::VelocitySource::difference && !s.output_feedback())
        r.fail("a period > 0: `difference` velocity needs sampling.period > 0");
      s.sensor.present = s.sensor.given && s.period > 0.0;  // continuous time ignores the sensor
    });
  if (root == "sensor") return Knob(path, false, sensor_knob(p, base, path));
  if (root == "actuator") return Knob(path, false, actuator_knob(p, base, path));
  if (root == "simulation") return Knob(path, false, simulation_knob(p, base, path));
  if (root == "trajectory") return Knob(path, true, trajectory_knob(p, base, path));
  if (root == "initial") {
    // The arm's desired motion starts at FK(q(0)); free bodies' position motion at initial.position
    // unless trajectory.position.start says otherwise.
    const bool problem = base.manipulator() || (p.size() > 1 && p[1].key == "position" && !base.trajectory.position_start);
    return Knob(path, problem, initial_knob(p, base, path));
  }
  if (root == "system" || root == "controller_model") return Knob(path, true, system_knob(p, base, path));
  not_a_knob(base, path, "not a scenario block a knob may vary");
}

Knob Knob::model_scale(const Scenario& base) {
  (void)base;
  return Knob("model_scale", true, [](Scenario& s, const KnobValue& v) {
    const double f = Reader(s, "model_scale", v).positive();
    SystemSpec& m = model_of(s, true);
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      BodySpec& b = m.bodies[i];
      // A controller model's missing mass is the plant's: write it out to scale it.
      const double mass = b.mass_given || i >= s.system.bodies.size() ? b.mass : s.system.bodies[i].mass;
      b.inertia *= f;
      b.mass = mass * f;
      b.mass_given = true;
    }
    if (m.robot) {
      systems::RobotModel robot = *m.robot;
      for (auto& link : robot.links) {
        link.m *= f;
        link.I *= f;
      }
      robot.rotor_inertia *= f;
      if (robot.chain) {  // a URDF robot: its joint list carries the inertias
        systems::RobotChain chain = *robot.chain;
        for (auto& j : chain.joints) {
          j.inertial.m *= f;
          j.inertial.I *= f;
        }
        chain.rotor_inertia *= f;
        robot.chain = std::make_shared<const systems::RobotChain>(std::move(chain));
      }
      m.robot = std::make_shared<const systems::RobotModel>(std::move(robot));
    }
  });
}

Knob Knob::friction_scale(const Scenario& base) {
  (void)base;
  return Knob("friction_scale", true, [](Scenario& s, const KnobValue& v) {
    const double f = Reader(s, "friction_scale", v).positive();
    model_of(s, true);  // the controller's default model (the plant's robot without friction) stays so
    s.system.friction.Fv *= f;
    s.system.friction.Fc *= f;
    s.system.friction.Fs *= f;
  });
}

int actuator_channels(const Scenario& s) { return actuator_count(s); }

}  // namespace ofc::scenario
