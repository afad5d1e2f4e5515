#pragma once
/// A scenario file (docs/reference/scenario.md) as plain structs. `load_scenario` checks every key's shape and sign
/// and rejects unknown keys; `simulation/setup` turns the structs into immutable objects and
/// performs the checks that need the system's block structure.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <memory>

#include "io/json_reader.hpp"
#include "math/quaternion.hpp"
#include "systems/robot_model.hpp"

namespace ofc::io {

struct BodySpec {
  Matrix3d inertia = Matrix3d::Identity();  ///< [kg m^2]
  double mass = 1.0;                        ///< [kg]
  bool mass_given = false;
};

struct SystemSpec {
  std::string type;                 ///< rigid_body | rigid_bodies | manipulator
  std::vector<BodySpec> bodies;     ///< free bodies
  bool translation = false;
  bool translation_inherited = false;  ///< controller model without `translation`: the plant's
  std::string model_path;           ///< manipulator: robot model file, resolved (controller model: the plant's if not given)
  std::shared_ptr<const systems::RobotModel> robot;  ///< manipulator: the loaded robot file
  /// manipulator: the friction this system applies (plant) or compensates (controller model),
  /// resolved: the robot file's for the plant, none for a controller model, unless `friction`
  /// overrides it ("none", or an object whose missing keys keep the robot file's values).
  systems::Friction friction;
  bool friction_given = false;      ///< manipulator: a `friction` key was written
  std::string key;                  ///< key path of this block (`system`, `controller_model`)
};

/// A gain as written: a number (times I) or per-block values.
struct GainSpec {
  bool given = false;
  bool scalar = true;
  double value = 0.0;
  std::vector<double> position;  ///< 1 or n values
  std::vector<double> attitude;  ///< 1 or l values
  std::string key;
};

struct ControllerSpec {
  std::string type;                ///< output_feedback | passivity
  std::string velocity = "true";   ///< passivity: true | quaternion_filter | difference
  double filter_tau = 0.0;         ///< [s]
  GainSpec Kp, Kv, Lambda_d, Lp, Lv, Lambda_e;
  std::vector<double> initial_velocity_estimate;  ///< v_e(0), p values (empty: zero)
};

struct SensorSpec {
  bool present = false;
  std::optional<double> noise_power;  ///< [unit^2 s] PSD P, per sample variance P / T
  std::vector<double> noise_std;      ///< 1 or per channel
  std::vector<long> bits;             ///< 1 or per channel; 0 = none
  std::vector<std::pair<double, double>> ranges;  ///< 1 or per channel; empty: system defaults
  std::uint64_t seed = 0;
};

struct AttitudeSpec {
  std::optional<Quaternion> start;
  Vector3d axis = Vector3d::UnitZ();
  double angle = 0.0;
};

struct TrajectorySpec {
  double duration = 0.0;
  std::vector<AttitudeSpec> attitude;
  std::optional<std::vector<double>> position_start;
  std::vector<double> displacement;
};

struct InitialSpec {
  std::vector<Quaternion> attitude;
  std::vector<Vector3d> attitude_error;
  std::vector<Vector3d> position;
  std::vector<Vector3d> velocity;         ///< body-frame angular velocity per body
  std::vector<Vector3d> linear_velocity;  ///< base-frame, translating bodies
  std::optional<std::vector<double>> q, qdot;
};

struct SimulationSpec {
  std::string integrator = "cvode";  ///< cvode | arkode_erk
  std::string method = "adams";      ///< cvode: adams | bdf
  int order = 4;
  std::string table;                 ///< arkode_erk: a named ARKODE ERK table (overrides order); empty = default
  std::optional<double> t_final;
  double rtol = 1e-8, atol = 1e-10;
  int log_every = 1;
  double log_period = 1e-3;
  double min_singular_value = 1e-3;
  double max_step = 0.0;
};

struct Scenario {
  std::string file;  ///< path as given
  std::string dir;   ///< folder against which relative paths resolve
  std::string name, description;
  SystemSpec system;
  std::optional<SystemSpec> controller_model;
  TrajectorySpec trajectory;
  InitialSpec initial;
  ControllerSpec controller;
  double period = 0.0;  ///< sampling.period [s]
  SensorSpec sensor;
  SimulationSpec simulation;
  std::vector<std::string> warnings;
  json document;  ///< the file as read
};

class RobotLibrary;

/// Read and check a scenario file, and the robot files it names. Throws InputError.
Scenario load_scenario(const std::string& path);
/// Parse a scenario from a JSON document that came from `file` (relative paths resolve against
/// the folder of `file`). Robot files come from `robots` (loaded there once; a private library
/// when null). Throws InputError.
Scenario parse_scenario(const json& document, const std::string& file, RobotLibrary* robots = nullptr);

}  // namespace ofc::io
