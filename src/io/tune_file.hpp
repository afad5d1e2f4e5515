#pragma once
/// Tune files (docs/reference/tune.md): a base scenario, the parameters to tune by dotted path, an NLopt
/// algorithm and budget, an objective over the metrics of docs/reference/outputs.md, search and held-out seeds, and
/// constraints.
///
///   { "base": "spacecraft_output_feedback.json",
///     "parameters": { "controller.Kv": {"min": 8.75, "max": 140, "log": true, "start": 35,
///                                       "tie": ["controller.Lambda_d"]} },
///     "algorithm": "LN_COBYLA", "max_evals": 200, "xtol_rel": 1e-4, "ftol_rel": 1e-6, "seed": 1,
///     "objective": { "weights": {"rms_att": 1, "chatter": 0.001}, "aggregate": "mean" },
///     "seeds": [1, 2, 3], "holdout_seeds": [4, 5],
///     "constraints": { "rho_max": 0.05, "max_command": 20 } }
///
/// Unknown keys are errors; every message names the tune file and the key path. The algorithm
/// names are checked by the tuner (this layer knows no NLopt); the parameter paths and values by
/// assembling the scenario (tuning::Objective).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/json_reader.hpp"

namespace ofc::io {

struct TuneParameter {
  std::string path;               ///< dotted path into the scenario
  double min = 0.0, max = 0.0;    ///< bounds, min < max (0 < min when log)
  bool log = false;               ///< optimised in log space
  double start = 0.0;             ///< x0 (default: the base scenario's value at `path`)
  std::vector<std::string> tie;   ///< further paths that receive the same value
};

enum class Aggregate { mean, p95, max };

struct TuneObjective {
  std::vector<std::pair<std::string, double>> weights;  ///< metric -> weight, in the file's order
  Aggregate aggregate = Aggregate::mean;
};

struct TuneConstraints {
  std::optional<double> stability_rho;    ///< (B11)-(B14) hold at this rho
  std::optional<double> rho_max;          ///< rho_max >= this
  std::optional<double> spectral_radius;  ///< sampled spectral radius of check's linearisation < this
  std::optional<double> max_command;      ///< max |u| (|tau|) over every seed's run <= this
};

/// How constraints reach NLopt (`constraint_method`): `auto` = native for LN_COBYLA and GN_ISRES,
/// AUGLAG around any other local (LN_) algorithm, a penalty for any other global one.
enum class ConstraintMethod { automatic, native, auglag, penalty };

struct TuneSpec {
  std::string file;              ///< the tune file as given
  std::string name;              ///< default: the file's stem
  std::string description;
  std::string base_file;         ///< resolved against the tune file's folder
  json base_document;
  std::vector<TuneParameter> parameters;  ///< in the file's key order
  std::string algorithm;         ///< NLopt name, e.g. LN_COBYLA
  std::string local_algorithm;   ///< optional polish after a global algorithm
  long max_evals = 100;
  std::optional<double> max_seconds;
  double xtol_rel = 1e-4;
  double ftol_rel = 1e-6;
  std::uint64_t seed = 0;        ///< nlopt::srand for the stochastic algorithms
  TuneObjective objective;
  std::vector<std::uint64_t> seeds;          ///< search seeds (default: the base's sensor.seed)
  std::vector<std::uint64_t> holdout_seeds;  ///< default: the 20 seeds after the largest search seed
  TuneConstraints constraints;
  ConstraintMethod constraint_method = ConstraintMethod::automatic;
};

/// The docs/reference/outputs.md metrics an objective may weigh.
const std::vector<std::string>& tune_metric_names();

/// Read and check a tune file and its base scenario document. Throws InputError.
TuneSpec load_tune(const std::string& path);

/// The number at a dotted path of a scenario document (a gain written as one number counts for
/// its `position` and `attitude` blocks); nullopt when the path holds no number.
std::optional<double> number_at_path(const json& doc, const std::string& path);

}  // namespace ofc::io
