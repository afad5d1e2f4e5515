#pragma once
/// From a scenario's plain structs to the immutable objects of one run: plant and controller
/// models, desired motion, controller, sensor, initial state and loop options. The checks that
/// need the block structure (gain sizes, one attitude entry per body, sensor channels) are here
/// and throw io::InputError naming the key.
#include <memory>

#include "io/scenario.hpp"
#include "simulation/closed_loop.hpp"

namespace ofc::simulation {

struct Setup {
  std::shared_ptr<const systems::MechanicalSystem> plant;
  std::shared_ptr<const systems::MechanicalSystem> model;  ///< the controller's model (may be the plant)
  std::unique_ptr<trajectory::DesiredMotion> motion;
  controllers::Gains gains;
  std::unique_ptr<controllers::Controller> controller;
  std::unique_ptr<sensors::Sensor> sensor;
  StateVec s0;
  LoopOptions options;

  ClosedLoop loop() { return {plant.get(), motion.get(), controller.get(), sensor.get(), s0}; }
};

Setup build_setup(const io::Scenario& scenario);

/// Build and run a scenario. Throws io::InputError for invalid input; numerical failures are
/// reported in RunResult::status.
RunResult simulate(const io::Scenario& scenario);

/// Resolve a gain as written into the diagonal of its p x p matrix.
Vec resolve_gain(const io::GainSpec& g, const systems::Layout& L, const std::string& file);

}  // namespace ofc::simulation
