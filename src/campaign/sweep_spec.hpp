#pragma once
/// A sweep file as typed values (docs/reference/sweep.md): the base scenario, read once, and what
/// to vary in it by dotted path (knobs, scenario/knob.hpp). io/sweep_file fills it.
///
///   { "base": "spacecraft_output_feedback.json",
///     "grid": { "controller.Kp": [800, 1600, 3200], "controller.Lv": [60, 120, 240] },
///     "seeds": [1, 2, 3] }
///
/// Exactly one of `grid` (cartesian product, the last key varying fastest, in the file's key
/// order), `list` (an array of {path: value} objects) or `monte_carlo` ({"runs": N, "seed": s,
/// "parameters": {path: {"uniform": [a, b]} | {"log_uniform": [a, b]} | {"normal": [mean, std]}}}),
/// and optionally `seeds` (every parameter set runs once per `sensor.seed`).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scenario/knob.hpp"
#include "scenario/spec.hpp"

namespace ofc::campaign {

/// A value as the sweep file wrote it: typed for its knob, and its text for the CSV column.
struct SweepValue {
  scenario::KnobValue value;
  std::string text;
};

/// One value put into the base scenario at a dotted path.
struct Override {
  std::string path;
  SweepValue value;
  bool set = true;  ///< false: a `list` point that leaves this path out (empty CSV field)
};

struct Distribution {
  enum class Kind { uniform, log_uniform, normal } kind = Kind::uniform;
  double a = 0.0, b = 0.0;  ///< [lo, hi], or [mean, std] for normal
};

struct SweepSpec {
  std::string file;  ///< the sweep file as given
  std::string name;
  std::string description;
  scenario::Scenario base;  ///< the base scenario, resolved against the sweep file's folder
  enum class Mode { grid, list, monte_carlo } mode = Mode::grid;
  std::vector<std::pair<std::string, std::vector<SweepValue>>> grid;  ///< in the file's key order
  std::vector<std::vector<Override>> list;
  long mc_runs = 0;
  std::uint64_t mc_seed = 0;
  std::vector<std::pair<std::string, Distribution>> mc_parameters;  ///< in the file's key order
  std::vector<std::uint64_t> seeds;                                 ///< empty: the base scenario's own seed, once
  std::string fingerprint;  ///< hex digest of the sweep and base documents: which sweep a file is of
};

/// The most runs one sweep file may describe (points x seeds), and the most Monte Carlo draws
/// (monte_carlo.runs, each drawn up front): 10^9 runs of 1 ms would take 11 days on one core, and
/// beyond 10^7 draws the plan alone would hold 80 MB per parameter. Larger: an InputError.
inline constexpr long kMaxSweepRuns = 1000000000L;
inline constexpr long kMaxMonteCarloRuns = 10000000L;

}  // namespace ofc::campaign
