#pragma once
/// A scenario as typed values (docs/reference/scenario.md): what io/ reads from a scenario file
/// and what knobs (scenario/knob.hpp) edit. No JSON here. Shape and sign of every value are
/// checked where it is read or set; the checks that need the system's block structure (gain
/// sizes, one attitude entry per body, sensor channels) are made by the assembly
/// (scenario/assembly.hpp), the one place a scenario becomes the objects of a run.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controllers/velocity_estimator.hpp"
#include "math/quaternion.hpp"
#include "simulation/ode_integrator.hpp"
#include "systems/robot_model.hpp"

namespace ofc::scenario {

enum class SystemType { rigid_body, rigid_bodies, manipulator };
enum class ControllerType { output_feedback, passivity };

/// The names used in scenario files and messages.
const char* name(SystemType type);
const char* name(ControllerType type);
const char* name(controllers::VelocitySource source);

struct BodySpec {
  Matrix3d inertia = Matrix3d::Identity();  ///< [kg m^2] about the centre of mass, body frame
  double mass = 1.0;                        ///< [kg]
  bool mass_given = false;
};

struct SystemSpec {
  SystemType type = SystemType::rigid_body;
  std::vector<BodySpec> bodies;  ///< free bodies
  bool translation = false;
  bool translation_inherited = false;  ///< controller model without `translation`: the plant's
  std::string model_path;              ///< manipulator: robot model file, resolved (controller model: the plant's if not given)
  std::shared_ptr<const systems::RobotModel> robot;  ///< manipulator: the loaded robot file
  /// manipulator: the friction this system applies (plant) or compensates (controller model),
  /// resolved: the robot file's for the plant, none for a controller model, unless `friction`
  /// overrides it ("none", or an object whose missing keys keep the robot file's values).
  systems::Friction friction;
  bool friction_given = false;     ///< manipulator: a `friction` key was written
  bool friction_none = false;      ///< ... as "none"
  bool friction_Fs_given = false;  ///< ... as an object with `Fs` (a missing Fs means Fc)
  bool joint_space = false;        ///< manipulator: `space` "joint" (R^n, l = 0) instead of "operational"
  std::string key;                 ///< key path of this block (`system`, `controller_model`)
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
  ControllerType type = ControllerType::output_feedback;
  controllers::VelocitySource velocity = controllers::VelocitySource::true_velocity;  ///< passivity only
  double filter_tau = 0.0;                                                            ///< [s] passivity with quaternion_filter
  GainSpec Kp, Kv, Lambda_d, Lp, Lv, Lambda_e;
  std::vector<double> initial_velocity_estimate;  ///< v_e(0), p values (empty: zero)
};

struct SensorSpec {
  bool given = false;                             ///< a `sensor` block was written
  bool present = false;                           ///< given and sampled data (continuous time ignores the sensor)
  std::optional<double> noise_power;              ///< [unit^2 s] PSD P, per sample variance P / T
  std::vector<double> noise_std;                  ///< 1 or per channel
  std::vector<long> bits;                         ///< 1 or per channel; 0 = none
  std::vector<std::pair<double, double>> ranges;  ///< 1 or per channel; empty: system defaults
  std::uint64_t seed = 0;
};

struct AttitudeSpec {
  std::optional<Quaternion> start;
  Vector3d axis = Vector3d::UnitZ();  ///< base frame, not normalised (the motion normalises it)
  double angle = 0.0;                 ///< [rad]
};

struct TrajectorySpec {
  double duration = 0.0;  ///< [s] of the quintic time law
  std::vector<AttitudeSpec> attitude;
  std::optional<std::vector<double>> position_start;             ///< [m]
  std::vector<double> displacement;                              ///< [m]
  std::optional<std::vector<double>> joints_start, joints_goal;  ///< [rad] joint space: `joints.start`, `joints.goal`
};

struct InitialSpec {
  std::vector<Quaternion> attitude;
  std::vector<Vector3d> attitude_error;
  std::vector<Vector3d> position;
  std::vector<Vector3d> velocity;              ///< [rad/s] body-frame angular velocity per body
  std::vector<Vector3d> linear_velocity;       ///< [m/s] base-frame, translating bodies
  std::optional<std::vector<double>> q, qdot;  ///< [rad], [rad/s] manipulator
};

struct SimulationSpec {
  simulation::Method integrator = simulation::Method::cvode_adams;  ///< `integrator` with `method`
  int order = 4;
  std::string table;              ///< arkode_erk: a named ARKODE ERK table (overrides order); empty = default
  std::optional<double> t_final;  ///< [s]; default duration + 1
  double rtol = 1e-8, atol = 1e-10;
  int log_every = 1;
  double log_period = 1e-3;  ///< [s] continuous time
  double min_singular_value = 1e-3;
  double max_step = 0.0;     ///< [s]; 0: no limit
  long max_steps = 0;        ///< the run's budget of integrator steps; 0: none
  double max_seconds = 0.0;  ///< [s] the run's wall-time budget; 0: none
};

/// `actuator` (docs/reference/scenario.md): what the plant receives of the command c (u for free
/// bodies, tau for the arm). Each of `limit` and `rate_limit` holds 1 value (every channel) or one
/// per channel (the assembly checks the count); empty: no such effect.
struct ActuatorSpec {
  bool given = false;              ///< an `actuator` block was written (or a knob made one)
  std::vector<double> limit;       ///< L_i > 0: c_i clamped to [-L_i, L_i]
  std::vector<double> rate_limit;  ///< r_i > 0 [unit/s]: |c_k,i - c_k-1,i| <= r_i T after the clamp
  double delay = 0.0;              ///< d >= 0 [s]: the command of t_k acts over [t_k + d, t_k+1 + d)
  std::vector<double> gain;        ///< g_i > 0: the command times g_i before the clamp (empty: 1)
};

struct Scenario {
  std::string file;  ///< path as given, for messages
  std::string dir;   ///< folder against which relative paths resolve
  std::string name, description;
  SystemSpec system;
  std::optional<SystemSpec> controller_model;
  TrajectorySpec trajectory;
  InitialSpec initial;
  ControllerSpec controller;
  double period = 0.0;  ///< sampling.period [s]; 0: continuous time
  SensorSpec sensor;
  ActuatorSpec actuator;
  SimulationSpec simulation;
  std::vector<std::string> warnings;

  bool manipulator() const { return system.type == SystemType::manipulator; }
  /// n > 0: the arm, or translating free bodies.
  bool has_position() const { return manipulator() || (system.type == SystemType::rigid_bodies && system.translation); }
  bool output_feedback() const { return controller.type == ControllerType::output_feedback; }
};

}  // namespace ofc::scenario
