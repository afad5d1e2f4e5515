#pragma once
/// Systems, desired motion and initial plant state from a scenario's `system`,
/// `controller_model`, `trajectory` and `initial` blocks (docs/reference/scenario.md).
#include <memory>

#include "scenario/input_error.hpp"
#include "scenario/spec.hpp"
#include "systems/mechanical_system.hpp"
#include "trajectory/desired_motion.hpp"

namespace ofc::scenario {

/// The system a block describes. `plant_spec` is given for `controller_model`, whose omitted
/// keys (e.g. the robot file) default to the plant's.
std::shared_ptr<const systems::MechanicalSystem> make_system(const Scenario& sc, const SystemSpec& spec,
                                                             const SystemSpec* plant_spec);

std::unique_ptr<trajectory::DesiredMotion> make_motion(const Scenario& sc, const systems::MechanicalSystem& plant);

/// s0 = [y; nu] of the plant.
StateVec initial_state(const Scenario& sc, const systems::MechanicalSystem& plant, const trajectory::DesiredMotion& motion);

}  // namespace ofc::scenario
