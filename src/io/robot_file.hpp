#pragma once
/// Reader of robot model files (`configs/robots/*.json`, format of
/// `shared/robots/comau_smart3s_proxy.json`). Strict: every required key must be present with the
/// right shape and a physically valid value; each failure is an InputError naming the file and the
/// key path (`links[2].I`, `friction.Fv[3]`, ...; array indices from 0).
///
/// Required keys: `name`, `gravity` (3 numbers), `dh` (6 rows of `a`, `alpha`, `d`, `theta0`),
/// `links` (6 of `m` > 0, `com` (3), `I` (3x3 symmetric positive definite, about the COM, axes of
/// DH frame i)), `joint_limits.lower` / `.upper` (6 each, lower < upper),
/// `drives.reflected_rotor_inertia_joint_side` (6, >= 0), `friction` (as parse_friction, with
/// `Fv`, `Fc`, `vs`, `eps` required and `Fs` defaulting to `Fc`, or "none"),
/// `rest_configuration.q_dh_rad` (6, within the joint limits).
#include <string>

#include <nlohmann/json.hpp>

#include "systems/robot_model.hpp"

namespace ofc::io {

/// Reads and validates the robot file at `path` (throws InputError).
systems::RobotModel load_robot_model(const std::string& path);

/// Validates an already parsed robot description; `file` names it in error messages.
systems::RobotModel parse_robot_model(const nlohmann::json& j, const std::string& file);

/// A friction override: either the string "none" (zero friction) or an object with any of `Fv`,
/// `Fc`, `Fs`, `vs`, `eps`, each a number (all joints) or 6 numbers. Keys not given keep
/// `defaults`, except that a missing `Fs` means the resulting `Fc` (no Stribeck peak). Fv, Fc,
/// Fs >= 0; vs, eps > 0. Unknown keys are errors. `key_path` is where `j` sits in `file`
/// (e.g. `system.friction`) and prefixes every error's key path.
systems::Friction parse_friction(const nlohmann::json& j, const systems::Friction& defaults, const std::string& file,
                                 const std::string& key_path);

}  // namespace ofc::io
