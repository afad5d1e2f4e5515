#pragma once
/// Sweep files (docs/reference/sweep.md) into campaign::SweepSpec: the base scenario parsed once,
/// every varied path compiled into a knob against it and every value converted to the knob's
/// type. Unknown keys are errors; every message names the sweep file and the key path.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "campaign/sweep_spec.hpp"
#include "io/json_reader.hpp"

namespace ofc::io {

class RobotLibrary;

/// Read and check a sweep file and its base scenario. Throws InputError.
campaign::SweepSpec load_sweep(const std::string& path);
/// The same from the text of a sweep document that came from `file` (`base` resolves against the
/// folder of `file`; the Python module's dicts come as text). Throws InputError.
campaign::SweepSpec parse_sweep(const std::string& text, const std::string& file);

/// A JSON value as a knob's value (a number, an array of numbers, an array of such arrays, a
/// word), and its text as a sweep CSV field. Throws InputError(file, key) for anything else.
campaign::SweepValue sweep_value(const json& value, const std::string& file, const std::string& key);

/// Puts `value` at the dotted `path` of a scenario document (for the scenario files that
/// commands write: a tuned scenario is its base document with the tuned values at their paths).
/// Missing objects on the way are created. A gain written as a number (`"Kp": 1600`) that a
/// path enters by `position` or `attitude` becomes {"position": 1600, "attitude": 1600} first
/// (`position` only when the system has position coordinates, `has_position`), as a knob does.
/// Throws InputError(file, key, ...) when the path cannot be applied.
void apply_override(json& doc, const std::string& path, const json& value, bool has_position, const std::string& file,
                    const std::string& key);

/// The base scenario a sweep or tune file names: `base` resolved against the folder of
/// `campaign_file`, and its document (an object). Throws InputError.
std::pair<std::string, json> read_base_scenario(const std::string& campaign_file, const std::string& base);

/// 64-bit FNV-1a of a text, as 16 hex digits (a stable fingerprint, not a security hash).
std::string fingerprint(const std::string& text);

/// Reads the key order of the objects at `keys` (e.g. {"grid"}) of a JSON file: nlohmann::json
/// sorts object keys, and a grid's order is part of its meaning.
std::vector<std::string> ordered_keys(const std::string& text, const std::vector<std::string>& keys);

}  // namespace ofc::io
