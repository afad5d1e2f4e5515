#pragma once
/// Sweep files (docs/reference/sweep.md): a base scenario and what to vary by dotted paths into it.
///
///   { "base": "spacecraft_output_feedback.json",
///     "grid": { "controller.Kp": [800, 1600, 3200], "controller.Lv": [60, 120, 240] },
///     "seeds": [1, 2, 3] }
///
/// Exactly one of `grid` (cartesian product, the last key varying fastest, in the file's key
/// order), `list` (an array of {path: value} objects) or `monte_carlo` ({"runs": N, "seed": s,
/// "parameters": {path: {"uniform": [a, b]} | {"log_uniform": [a, b]} | {"normal": [mean, std]}}}),
/// and optionally `seeds` (every parameter set runs once per `sensor.seed`), `name` (default: the
/// file's stem) and `description`. Unknown keys are errors. Paths: keys joined by '.', with
/// `[i]` for an array element (`controller_model.inertia[1]`).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/json_reader.hpp"

namespace ofc::io {

/// One value put into the base scenario at a dotted path.
struct Override {
  std::string path;
  json value;
};

struct Distribution {
  enum class Kind { uniform, log_uniform, normal } kind = Kind::uniform;
  double a = 0.0, b = 0.0;  ///< [lo, hi], or [mean, std] for normal
};

struct SweepSpec {
  std::string file;            ///< the sweep file as given
  std::string name;
  std::string description;
  std::string base_file;       ///< the base scenario, resolved against the sweep file's folder
  json base_document;          ///< the base scenario as read
  enum class Mode { grid, list, monte_carlo } mode = Mode::grid;
  std::vector<std::pair<std::string, std::vector<json>>> grid;  ///< in the file's key order
  std::vector<std::vector<Override>> list;
  long mc_runs = 0;
  std::uint64_t mc_seed = 0;
  std::vector<std::pair<std::string, Distribution>> mc_parameters;  ///< in the file's key order
  std::vector<std::uint64_t> seeds;  ///< empty: the base scenario's own seed, once
  std::string fingerprint;     ///< hex digest of the sweep and base documents: which sweep a file is of
};

/// Read and check a sweep file and its base scenario document (the base's own validity and every
/// varied value are checked by the campaign, which knows how to assemble scenarios).
SweepSpec load_sweep(const std::string& path);

/// The most runs one sweep file may describe (points x seeds), and the most Monte Carlo draws
/// (monte_carlo.runs, each drawn up front): 10^9 runs of 1 ms would take 11 days on one core, and
/// beyond 10^7 draws the plan alone would hold 80 MB per parameter. Larger: an InputError.
inline constexpr long kMaxSweepRuns = 1000000000L;
inline constexpr long kMaxMonteCarloRuns = 10000000L;

/// Puts `value` at the dotted `path` of a scenario document. Missing objects on the way are
/// created. A gain written as a number (`"Kp": 1600`) that a path enters by `position` or
/// `attitude` becomes {"position": 1600, "attitude": 1600} first (`position` only when the
/// system has position coordinates, `has_position`), so `controller.Kp.attitude` varies one
/// block and keeps the other. Throws InputError(file, key, ...) when the path cannot be applied.
void apply_override(json& doc, const std::string& path, const json& value, bool has_position, const std::string& file,
                    const std::string& key);

/// The base scenario a sweep or tune file names: `base` resolved against the folder of
/// `campaign_file`, and its document (an object). Throws InputError.
std::pair<std::string, json> read_base_scenario(const std::string& campaign_file, const std::string& base);

/// Whether a scenario document's system has position coordinates (n > 0): the arm, or
/// translating rigid bodies.
bool has_position_coordinates(const json& scenario);

/// 64-bit FNV-1a of a text, as 16 hex digits (a stable fingerprint, not a security hash).
std::string fingerprint(const std::string& text);

/// Reads the key order of the objects at `keys` (e.g. {"grid"}) of a JSON file: nlohmann::json
/// sorts object keys, and a grid's order is part of its meaning.
std::vector<std::string> ordered_keys(const std::string& text, const std::vector<std::string>& keys);

}  // namespace ofc::io
