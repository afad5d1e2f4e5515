#pragma once
/// A tune file as typed values (docs/reference/tune.md): the base scenario read once, the
/// parameters to tune by dotted path (knobs, scenario/knob.hpp), an NLopt algorithm and budget,
/// an objective over the metrics of simulation/metric_table.hpp, search and held-out seeds, and
/// constraints. io/tune_file fills it.
///
///   { "base": "spacecraft_output_feedback.json",
///     "parameters": { "controller.Kv": {"min": 8.75, "max": 140, "log": true, "start": 35,
///                                       "tie": ["controller.Lambda_d"]} },
///     "algorithm": "LN_COBYLA", "max_evals": 200, "xtol_rel": 1e-4, "ftol_rel": 1e-6, "seed": 1,
///     "objective": { "weights": {"rms_att": 1, "chatter": 0.001}, "aggregate": "mean" },
///     "seeds": [1, 2, 3], "holdout_seeds": [4, 5],
///     "constraints": { "rho_max": 0.05, "max_command": 20 } }
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario/spec.hpp"
#include "simulation/metric_table.hpp"

namespace ofc::tuning {

struct TuneParameter {
  std::string path;              ///< dotted path into the scenario
  double min = 0.0, max = 0.0;   ///< bounds, min < max (0 < min when log)
  bool log = false;              ///< optimised in log space
  double start = 0.0;            ///< x0 (default: the base scenario's value at `path`)
  std::vector<std::string> tie;  ///< further paths that receive the same value
};

using simulation::Aggregate;

struct TuneObjective {
  std::vector<std::pair<std::string, double>> weights;  ///< metric -> weight, in the file's order
  Aggregate aggregate = Aggregate::mean;
};

struct TuneConstraints {
  std::optional<double> stability_rho;    ///< (B11)-(B14) hold at this rho
  std::optional<double> rho_max;          ///< rho_max >= this
  std::optional<double> spectral_radius;  ///< sampled spectral radius of check's linearisation < this
  std::optional<double> max_command;      ///< max |u| (|tau|) over every seed's run <= this
  std::optional<double> saturated;        ///< `saturated` of every seed's run <= this (an `actuator` block)
};

/// How constraints reach NLopt (`constraint_method`): `auto` = native for LN_COBYLA and GN_ISRES,
/// AUGLAG around any other local (LN_) algorithm, a penalty for any other global one.
enum class ConstraintMethod { automatic, native, auglag, penalty };

/// What the search evaluates (docs/reference/tune.md#fidelity): `simulated` runs every search
/// seed; `predicted` runs the loop once without its sensor and adds check's end-of-motion noise
/// prediction (rms and chatter combined as sqrt(nominal^2 + predicted^2)); `two_stage` searches
/// on the prediction, then polishes on simulation from its best point.
enum class Fidelity { simulated, predicted, two_stage };

struct TuneSpec {
  std::string file;  ///< the tune file as given
  std::string name;  ///< default: the file's stem
  std::string description;
  scenario::Scenario base;                ///< the base scenario, resolved against the tune file's folder
  std::vector<double> base_values;        ///< the base's values at the parameter paths (start where it holds none)
  std::vector<TuneParameter> parameters;  ///< in the file's key order
  std::string algorithm;                  ///< NLopt name, e.g. LN_COBYLA
  std::string local_algorithm;            ///< optional polish after a global algorithm
  long max_evals = 100;
  std::optional<double> max_seconds;
  double xtol_rel = 1e-4;
  double ftol_rel = 1e-6;
  std::uint64_t seed = 0;  ///< nlopt::srand for the stochastic algorithms
  TuneObjective objective;
  std::vector<std::uint64_t> seeds;          ///< search seeds (default: the base's sensor.seed)
  std::vector<std::uint64_t> holdout_seeds;  ///< default: the 20 seeds after the largest search seed
  TuneConstraints constraints;
  ConstraintMethod constraint_method = ConstraintMethod::automatic;
  Fidelity fidelity = Fidelity::simulated;
};

}  // namespace ofc::tuning
