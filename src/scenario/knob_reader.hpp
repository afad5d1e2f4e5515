#pragma once
/// The value side of a knob (scenario/knob.hpp): a KnobValue read as its key expects, with the
/// words of the scenario reader (io/json_reader.hpp: "expected a positive number, got -3"), so
/// that a sweep's or a tuner's value is refused as a file holding it would be. Also the match of
/// a path against one row of the knob table, and the messages for what is not a knob. Internal
/// to scenario/knob*.cpp.
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "math/quaternion.hpp"
#include "scenario/knob.hpp"
#include "scenario/spec.hpp"

namespace ofc::scenario::knobs {

/// A number as the reader's messages show it: what a sweep or tuner computed can be NaN or
/// infinite, which no file can hold.
std::string shown(double x);
std::string shown(const KnobValue& v);

/// Reads a knob's value as its key expects; fail() throws InputError(file, path, "expected ...,
/// got <value>").
class Reader {
 public:
  Reader(const Scenario& s, std::string path, const KnobValue& v) : s_(s), path_(std::move(path)), v_(v) {}

  [[noreturn]] void fail(const std::string& expected) const;
  double number() const;
  double positive() const;      ///< > 0
  double non_negative() const;  ///< >= 0
  long integer(long lo, long hi, const std::string& expected) const;
  /// An array of numbers (`n` of them when n > 0), each finite.
  std::vector<double> numbers(std::size_t n = 0) const;
  /// A number or a non-empty array of numbers, each finite and satisfying `ok`.
  std::vector<double> number_or_numbers(const std::function<bool(double)>& ok, const std::string& expected) const;
  const std::string& word(std::initializer_list<const char*> allowed) const;
  Matrix3d inertia() const;       ///< a diagonal [Ixx, Iyy, Izz] or a 3x3 array, symmetric positive definite
  Quaternion quaternion() const;  ///< [eta, e1, e2, e3], norm within 1e-3 of 1, normalised
  Vector3d vector3() const;
  const Scenario& scenario() const { return s_; }
  const KnobValue& value() const { return v_; }
  const std::string& path() const { return path_; }

 private:
  const Scenario& s_;
  std::string path_;
  const KnobValue& v_;
};

using Setter = std::function<void(Scenario&, const KnobValue&)>;

/// The sizes of the assembled plant that knobs index into: asked of the system
/// (systems/mechanical_system.hpp), never re-derived from the spec.
struct SystemSizes {
  int coordinates = 0;  ///< sensor channels y
  int commands = 0;     ///< actuator channels c (u, or the joint torques)
  int bodies = 0;       ///< free rigid bodies (0 for an arm)
  int joints = 0;       ///< an arm's joints (0 for free bodies)
  int n = 0, l = 0;     ///< the block structure of the gains: position entries, attitude blocks
};

/// A path matched against one row of the table: its <...> words and its [i] indices, in order.
struct Match {
  const Scenario& base;
  const SystemSizes& sizes;
  const std::string& path;
  std::vector<std::string> words;
  std::vector<long> indices;
};

/// The path names nothing a knob can set: InputError(base.file, path, why + where the list is).
[[noreturn]] void not_a_knob(const Match& m, const std::string& why);
/// An index beyond what the system has: InputError(base.file, path, "expected an index below
/// <count> (<what>), got <index>"): the index, not a value.
[[noreturn]] void index_beyond(const Match& m, long index, long count, const std::string& what);
/// Checks `index` < `count` at compile time (index_beyond otherwise); `index` < 0 means "none".
void check_index(const Match& m, long index, long count, const std::string& what);

/// Element `i` of a per-block or per-channel list written as one value or one per item: the list
/// is widened to `count` items first (one number stands for all). `i` < count was checked when
/// the knob was compiled.
template <class T>
void set_element(std::vector<T>& v, long i, int count, const T& x, const Reader& r) {
  if (v.size() == 1 && count > 1) v.assign(static_cast<std::size_t>(count), v[0]);
  if (v.size() != static_cast<std::size_t>(count))
    r.fail("a base scenario with " + std::to_string(count) + " values to set one of");
  v[static_cast<std::size_t>(i)] = x;
}

// The makers of the table's rows (scenario/knob.cpp lists them), one file per block.
// knob_controller.cpp: controller and sampling.
Setter gain_whole(const Match& m);
Setter gain_block(const Match& m);
Setter filter_tau(const Match& m);
Setter velocity_source(const Match& m);
Setter initial_velocity_estimate(const Match& m);
Setter sampling_period(const Match& m);
// knob_signals.cpp: sensor, actuator, simulation.
Setter sensor_noise_power(const Match& m);
Setter sensor_noise_std(const Match& m);
Setter sensor_bits(const Match& m);
Setter sensor_range(const Match& m);
Setter sensor_seed(const Match& m);
Setter actuator_delay(const Match& m);
Setter actuator_limits(const Match& m);
Setter simulation_setting(const Match& m);
// knob_motion.cpp: trajectory and initial state.
Setter trajectory_duration(const Match& m);
Setter trajectory_angle(const Match& m);
Setter trajectory_axis(const Match& m);
Setter trajectory_start(const Match& m);
Setter trajectory_position(const Match& m);
Setter initial_joints(const Match& m);
Setter initial_per_body(const Match& m);
// knob_model.cpp: plant and controller model.
Setter body_inertia(const Match& m);
Setter bodies_entry(const Match& m);
Setter friction(const Match& m);

}  // namespace ofc::scenario::knobs
