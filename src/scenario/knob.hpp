#pragma once
/// Knobs: the one way campaigns vary a scenario. A knob is a dotted path (scenario/dotted_path.hpp)
/// compiled once, against the base scenario and its assembled plant, into a typed setter on
/// scenario::Scenario that checks a value as a scenario file's reader would (sign, range, size:
/// io/json_reader.hpp's words) and knows whether it touches the Problem (plant, controller model,
/// desired motion: reassembled per run) or only the Instance (gains, sensor, period, options:
/// cheap). A sweep, a tuning, a margins stress and a region run copy the base spec, apply their
/// knobs and assemble; nothing is parsed per run.
///
/// One table (scenario/knob.cpp) maps each path pattern to what it touches and to the maker of
/// its setter; the makers live by block in knob_controller.cpp (controller, sampling),
/// knob_signals.cpp (sensor, actuator, simulation), knob_motion.cpp (trajectory, initial state)
/// and knob_model.cpp (plant and controller model), on the value reader of knob_reader.hpp.
/// Every index in a path is checked when the knob is compiled against the sizes the assembled
/// plant reports (coordinate_count, actuator_count, free_body_count, joint_count, layout), so
/// `actuator.limit[6]` is a knob of the 7-joint Panda and not of a 6-joint arm.
///
/// What a knob may set (docs/reference/sweep.md lists them): every gain (`controller.Kp`,
/// `controller.Kp.attitude`, `controller.Kp.position[1]`, ...), `controller.filter_tau`,
/// `controller.velocity`, `controller.initial_velocity_estimate[i]`, `sampling.period`, the sensor
/// (`noise_power`, `noise_std`, `bits`, `range`, `seed`, per channel with `[i]`), the numeric
/// `simulation` options and `integrator`/`method`, the trajectory (`duration`, `attitude[i].angle`,
/// `.axis`, `.start`, `position.start`, `position.displacement`), the actuator (`limit`,
/// `rate_limit`, per channel with `[i]`, `delay`: setting one makes the block), the initial state, and the
/// plant's and controller model's `inertia` (`[i]`: a diagonal element), `bodies[i].inertia`,
/// `bodies[i].mass` and `friction.{Fv,Fc,Fs,vs,eps}` (`[j]`: one joint of a 6-joint arm). A gain
/// written as one number that a knob enters by `position` or `attitude` is split into its blocks
/// first, so the other block keeps its value. Besides paths, two stresses of `ofc margins` are
/// knobs: model_scale() and friction_scale().
#include <functional>
#include <string>
#include <vector>

#include "scenario/spec.hpp"
#include "systems/mechanical_system.hpp"

namespace ofc::scenario {

/// A value for a knob: a number, an array of numbers, an array of such arrays (a 3x3 inertia, one
/// range per channel), or a word (`controller.velocity`, `simulation.integrator`).
struct KnobValue {
  enum class Kind { number, numbers, rows, word } kind = Kind::number;
  double number = 0.0;
  std::vector<double> numbers;
  std::vector<std::vector<double>> rows;
  std::string word;

  KnobValue() = default;
  KnobValue(double x) : number(x) {}  // NOLINT: a number is the common case
  static KnobValue of_numbers(std::vector<double> v);
  static KnobValue of_rows(std::vector<std::vector<double>> r);
  static KnobValue of_word(std::string w);
};

class Knob {
 public:
  /// Compiles `path` for scenarios shaped like `base`, whose assembled plant is `plant` (its
  /// sizes bound every index of the path). Throws InputError(base.file, path, ...) when the path
  /// names nothing a knob can set, or an index the plant does not have.
  static Knob compile(const std::string& path, const Scenario& base, const systems::MechanicalSystem& plant);
  /// The same, assembling the plant of `base` first (scenario/system_factory.hpp).
  static Knob compile(const std::string& path, const Scenario& base);
  /// The controller model's inertias and masses (free bodies: every body; the arm: every link's
  /// mass and inertia and the rotor inertias) times the value, on top of the base's own model.
  static Knob model_scale(const Scenario& base);
  /// The arm plant's joint friction Fv, Fc, Fs times the value (the controller's model unchanged).
  static Knob friction_scale(const Scenario& base);

  const std::string& path() const { return path_; }
  bool touches_problem() const { return problem_; }

  /// Sets `value` in `s` (shaped like the base). Throws InputError(s.file, path, what was
  /// expected) for a value of the wrong shape, sign or range.
  void apply(Scenario& s, const KnobValue& value) const { set_(s, value); }

 private:
  using Setter = std::function<void(Scenario&, const KnobValue&)>;
  Knob(std::string path, bool problem, Setter set) : path_(std::move(path)), problem_(problem), set_(std::move(set)) {}

  std::string path_;
  bool problem_ = false;
  Setter set_;
};

}  // namespace ofc::scenario
