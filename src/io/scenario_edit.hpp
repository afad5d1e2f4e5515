#pragma once
/// Edits of scenario documents that commands write back as new scenario files (io/ is the one
/// layer that reads and writes JSON): gains scaled for `check --synthesize`.
#include <array>
#include <string>

#include "io/json_reader.hpp"

namespace ofc::io {

/// A scenario document with its `controller` gains Kp, Kv, Lp, Lv scaled by `factor` as
/// written (a number, or the numbers of `position` / `attitude`), everything else unchanged.
json scaled_gains_document(const json& document, const std::array<double, 4>& factor);

/// Rewrites the robot model paths (`system.model`, `controller_model.model`) of a scenario
/// document that will be written to `out`, relative to the folder of `out`; `system_model` and
/// `controller_model` are those paths as resolved when the document was read (empty: none).
void rebase_model_paths(json& doc, const std::string& out, const std::string& system_model, const std::string& controller_model);

}  // namespace ofc::io
