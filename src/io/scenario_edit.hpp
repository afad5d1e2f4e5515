#pragma once
/// Edits of scenario documents that commands write back as new scenario files (io/ is the one
/// layer that reads and writes JSON): gains scaled for `check --synthesize`.
#include <array>

#include "io/json_reader.hpp"

namespace ofc::io {

/// A scenario document with its `controller` gains Kp, Kv, Lp, Lv scaled by `factor` as
/// written (a number, or the numbers of `position` / `attitude`), everything else unchanged.
json scaled_gains_document(const json& document, const std::array<double, 4>& factor);

}  // namespace ofc::io
