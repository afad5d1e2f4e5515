#pragma once
/// A design file as typed values (docs/reference/design.md): a base scenario, the parameters the
/// design may choose (as in a tune file), and requirements that the final design must meet on
/// the nonlinear sampled loop. io/design_file fills it; design/designer searches and verifies.
///
///   { "name": "spacecraft_design", "base": "spacecraft_output_feedback.json",
///     "parameters": { "controller.Kp": [100, 5000], "controller.Lv": [10, 1000] },
///     "requirements": [ { "kind": "tracking", "metric": "max_att", "after": 2.0, "max": 2e-3 },
///                       { "kind": "torque_limit", "limit": 1.0, "saturated_max": 0.05 }, ... ],
///     "seeds": { "search": [1, 2, 3, 4], "verify": [101, 102, 103] },
///     "budget": { "evaluations": 400, "seconds": 600 } }
///
/// Two sorts of requirement: `torque_limit`, `delay` and `model_error` change every run (the
/// actuator's limit and delay, the controller model's error at the corners and the nominal);
/// the others are bounds on every run's outcome, each normalised to g = value / bound (g <= 1
/// passes; for a lower bound g = bound / value).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/spec.hpp"
#include "tuning/tune_spec.hpp"

namespace ofc::design {

enum class RequirementKind { tracking, torque_limit, delay, delay_margin, disk_margin, model_error, chatter, certificate };

/// The kind's name in design files and tables.
const char* name(RequirementKind kind);

/// The error coordinates a `certificate` requirement bounds (stability::CoordinateBound::Block).
enum class CertificateBlock { position, attitude, estimate };

struct Requirement {
  RequirementKind kind = RequirementKind::tracking;
  std::string key;  ///< `requirements[i]`, for messages
  // tracking
  std::string metric;           ///< a metric of docs/reference/outputs.md
  std::optional<double> after;  ///< [s] the metric over t >= after (rms_/max_ metrics only)
  double max = 0.0;             ///< tracking, chatter: the bound on the worst run; certificate: on the l1 bound
  // torque_limit
  std::vector<double> limit;     ///< 1 or one per command channel, > 0
  std::string limit_from_model;  ///< "model": the URDF the limits were read from (else empty)
  double saturated_max = 1.0;    ///< bound on `saturated` of every run
  // delay
  double delay = 0.0;  ///< [s] the actuator delay of every run
  // delay_margin: `min` [s] of extra input delay (linearised loop)
  double min = 0.0;
  // model_error: the controller model's inertias and masses times each factor (and 1)
  double scale_low = 1.0, scale_high = 1.0;
  // disk_margin: `min_alpha` on the all-channel alpha (guaranteed, mu's upper bound) or on the
  // smallest loop-at-a-time alpha, with the disk's skew sigma (`ofc loop --skew`)
  double min_alpha = 0.0;
  bool disk_all_channels = true;
  double skew = 0.0;
  // certificate: `ofc certify`'s certificate exists (spectral radius < 1 at the noise-free fixed
  // point) and, with `coordinates`, the largest l1 ultimate bound of that block <= `max`
  std::optional<CertificateBlock> certificate_block;
  double noise_sigmas = 4.0;  ///< K of the error box (`ofc certify --noise-sigmas`)
};

struct DesignBudget {
  long evaluations = 200;         ///< candidate evaluations of the search (each: every corner x search seed)
  std::optional<double> seconds;  ///< wall-time budget of the search
};

struct DesignSpec {
  std::string file;  ///< the design file as given
  std::string name;  ///< default: the file's stem
  std::string description;
  scenario::Scenario base;  ///< the base scenario as written (before any requirement changes it)
  std::vector<tuning::TuneParameter> parameters;
  std::vector<double> base_values;  ///< the base scenario's values at the parameter paths
  std::vector<Requirement> requirements;
  std::vector<std::uint64_t> search_seeds, verify_seeds;
  DesignBudget budget;
  std::uint64_t seed = 0;  ///< nlopt::srand (the search's algorithm is deterministic; kept for a stochastic one)
};

}  // namespace ofc::design
