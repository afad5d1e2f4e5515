#pragma once
/// One candidate of a design, evaluated against its requirements (docs/reference/design.md).
///
/// The runs: the base scenario with the requirements that change every run applied (the
/// actuator's `limit` from `torque_limit`, its `delay`), once per model corner (the nominal
/// model, then the controller model's inertias and masses times each `model_error` factor),
/// with the candidate's parameter values set by knobs, once per seed. Each outcome requirement
/// reads the worst run of all corners and seeds (a run that does not end `ok` fails every
/// requirement); `delay_margin` reads the linearised loop of every corner (the smallest extra
/// delay at which the spectral radius of `check`'s sampled linearisation reaches 1).
///
/// Normalised values: g = value / bound for an upper bound, bound / value for a lower bound
/// (so g <= 1 passes and g is the factor by which the requirement is used up); the candidate's
/// worst_g = max over the requirements. A candidate whose runs fail has worst_g = 1e3 + the
/// number of failed runs, so that a search still orders such points.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "design/design_spec.hpp"
#include "scenario/knob.hpp"
#include "simulation/metrics.hpp"

namespace ofc::design {

/// A run's tracking metrics over t >= after (rms and max of ||x~_d|| and of ||eps~_d||).
struct WindowMetrics {
  double rms_pos = 0.0, max_pos = 0.0, rms_att = 0.0, max_att = 0.0;
  long rows = 0;  ///< logged instants in the window
};

struct RunOutcome {
  std::size_t corner = 0;
  std::uint64_t seed = 0;
  simulation::Metrics metrics;
  std::vector<std::optional<WindowMetrics>> windows;  ///< per requirement: a tracking one with `after`
  bool ok = false;
  std::string status;
};

/// One requirement's verdict on a candidate.
struct RequirementValue {
  std::optional<double> value;  ///< what was measured (none: not measurable, e.g. every run failed)
  double bound = 0.0;           ///< the requirement's bound (the applied value for `delay`, `torque_limit`'s saturated_max, ...)
  double g = 0.0;               ///< normalised: <= 1 passes
  bool pass = false;
  std::string method;  ///< how the value was obtained (shown in the table)
};

struct Corner {
  std::string label;            ///< "nominal", "model x0.6", ...
  double model_scale = 1.0;     ///< the controller model's inertias and masses times this
  scenario::Scenario scenario;  ///< the base with the per-run requirements and the corner applied
};

struct CandidateResult {
  std::vector<double> p;
  std::vector<RunOutcome> runs;          ///< corner-major, then seed order
  std::vector<RequirementValue> values;  ///< one per requirement, in the file's order
  double worst_g = 0.0;
  long failed = 0;    ///< runs that did not end ok
  bool pass = false;  ///< every requirement passes
};

struct EvaluationOptions {
  double tolerance_factor = 1.0;  ///< the integrator's rtol and atol times this (verification: 0.1)
  int jobs = 1;
};

/// The design's runs and its verdicts. Immutable after construction; evaluate() is const,
/// thread-safe and deterministic (the same p and seeds give the same result, bit for bit, for
/// any number of jobs).
class Evaluator {
 public:
  /// Compiles the parameter knobs against the base (InputError naming `parameters.<path>`) and
  /// makes the corners.
  explicit Evaluator(const DesignSpec& spec);

  CandidateResult evaluate(const std::vector<double>& p, const std::vector<std::uint64_t>& seeds,
                           const EvaluationOptions& options) const;

  /// The scenario of corner k with p set (the designed scenario is corner 0's without the
  /// per-run requirements: see designed_scenario).
  scenario::Scenario corner_with(std::size_t k, const std::vector<double>& p) const;
  /// The base as written with p set: what design.json holds (plus the requirements' actuator).
  scenario::Scenario designed_scenario(const std::vector<double>& p) const;
  const std::vector<Corner>& corners() const { return corners_; }
  const DesignSpec& spec() const { return *spec_; }

 private:
  const DesignSpec* spec_;
  std::vector<std::vector<scenario::Knob>> knobs_;  ///< per parameter: its path, then its ties
  std::vector<Corner> corners_;
  bool windows_ = false;  ///< a tracking requirement has `after`: runs stream their rows to a window sink
};

/// The base with the per-run requirements (torque_limit, delay) applied: the scenario a
/// design's every run starts from. Throws InputError for a limit the system cannot take.
scenario::Scenario with_run_requirements(const DesignSpec& spec);

}  // namespace ofc::design
