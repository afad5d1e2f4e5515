#pragma once
/// The one parser of dotted paths into a scenario (docs/reference/sweep.md): keys joined by '.',
/// `[i]` for an array element, e.g. `controller.Kp.attitude`, `controller_model.inertia[1]`,
/// `trajectory.attitude[0].angle`. Sweep and tune files name what they vary with them.
#include <stdexcept>
#include <string>
#include <vector>

namespace ofc::scenario {

struct PathPart {
  std::string key;  ///< empty for an element
  long index = -1;  ///< >= 0 for an element `[i]`
  bool element() const { return index >= 0; }
};

/// Throws std::invalid_argument saying what was expected.
std::vector<PathPart> parse_dotted_path(const std::string& path);

}  // namespace ofc::scenario
