#pragma once
/// From a scenario's plain structs to the objects of a run, in two parts (Pinocchio's
/// Model/Data, Drake's System/Context):
///  - a `Problem`: plant and controller models and the desired motion; immutable after
///    assembly, shared by every run and thread that differs only in per-run settings;
///  - an `Instance`: gains, controller choice, sensor channels and seed, initial state and loop
///    options; cheap to make (no file access, no model assembly).
/// A run builds its controller and sensor afresh from the two, so running the same instance
/// twice gives the same result, bit for bit. The checks that need the block structure (gain
/// sizes, one attitude entry per body, sensor channels) are here and throw InputError.
#include <cstdint>
#include <memory>
#include <optional>

#include "controllers/velocity_estimator.hpp"
#include "scenario/input_error.hpp"
#include "scenario/spec.hpp"
#include "simulation/closed_loop.hpp"

namespace ofc::scenario {

using simulation::LoopOptions;
using simulation::RowSink;
using simulation::RunResult;

struct Problem {
  std::shared_ptr<const systems::MechanicalSystem> plant;
  std::shared_ptr<const systems::MechanicalSystem> model;  ///< the controller's model (may be the plant)
  std::shared_ptr<const trajectory::DesiredMotion> motion;
};

/// Which controller a run uses, as resolved from `controller`.
struct ControllerChoice {
  bool output_feedback = true;
  controllers::VelocitySource velocity = controllers::VelocitySource::true_velocity;  ///< passivity only
  double filter_tau = 0.0;                                                            ///< [s] passivity with quaternion_filter
  Vec v_e0;                                                                           ///< output feedback: v_e(0) (empty: zero)
  /// output feedback: the observer's initial estimate {x_e(0), Q_e(0)} (absent: the first
  /// measurement, so that e_e(0) = 0); set with v_e0 by campaign::set_initial_zeta (33).
  std::optional<systems::Configuration> X_e0;
};

struct Instance {
  controllers::Gains gains;
  ControllerChoice controller;
  bool has_sensor = false;
  std::vector<sensors::ChannelSpec> channels;
  std::uint64_t seed = 0;
  StateVec s0;
  LoopOptions options;
};

/// Everything one run needs, with its own controller and sensor (Problem's parts are shared).
struct Setup {
  std::shared_ptr<const systems::MechanicalSystem> plant;
  std::shared_ptr<const systems::MechanicalSystem> model;
  std::shared_ptr<const trajectory::DesiredMotion> motion;
  controllers::Gains gains;
  std::unique_ptr<controllers::Controller> controller;
  std::unique_ptr<sensors::Sensor> sensor;
  StateVec s0;
  LoopOptions options;

  simulation::ClosedLoop loop() { return {plant.get(), motion.get(), controller.get(), sensor.get(), s0}; }
};

Problem build_problem(const Scenario& scenario);
Instance build_instance(const Scenario& scenario, const Problem& problem);
Setup make_setup(const Problem& problem, const Instance& instance);
Setup build_setup(const Scenario& scenario);

/// Why `instance` cannot run on `problem`, or "" when it can: what a sweep's computed value or a
/// tuner's candidate can produce and a scenario file cannot hold (JSON has no NaN): a gain that
/// is not a finite positive number, a non-finite initial state, sampling period or final time,
/// `difference` velocity in continuous time, a plant or controller model whose M at q(0) is not
/// finite and positive definite (Property 1).
std::string invalid_run_reason(const Problem& problem, const Instance& instance);

/// One run of `instance` on `problem` (status `invalid input: <reason>` without running when
/// invalid_run_reason says so). Rows go to `sink` when given (nothing is stored), else
/// into RunResult::data unless `instance.options.keep_rows` is false (metrics only).
RunResult run(const Problem& problem, const Instance& instance, RowSink* sink = nullptr);

/// Build and run a scenario. Throws InputError for invalid input; numerical failures are
/// reported in RunResult::status.
RunResult simulate(const Scenario& scenario);

/// The model the controller believes (docs/reference/scenario.md `controller_model`): the given block, or else the
/// plant itself for free bodies and, for the arm, the plant's robot file without friction
/// (docs/model.md §1.1: plant friction is unknown to the controller unless `controller_model.friction`
/// says otherwise).
std::shared_ptr<const systems::MechanicalSystem> controller_model(const Scenario& scenario,
                                                                  std::shared_ptr<const systems::MechanicalSystem> plant);

/// Resolve a gain as written into the diagonal of its p x p matrix.
Vec resolve_gain(const GainSpec& g, const systems::Layout& L, const std::string& file);

}  // namespace ofc::scenario
