#pragma once
/// The tuning objective J(p), which knows nothing of NLopt (one pure cost function, tested
/// alone). Given values p of the tune file's parameters, the base scenario with them set by
/// knobs (scenario/knob.hpp, and their tied paths) is run once per search seed, in parallel, without keeping rows; each
/// docs/reference/outputs.md metric is aggregated over the seeds (mean, p95 = the ceil(0.95 N)-th smallest, or max,
/// as `ofc sweep`'s summary), and
///   J(p) = sum_k w_k aggregate_k(p).
/// Constraints are values g_i(p), feasible when g_i <= 0 (strict for the stability ones):
///   stability_rho r, rho_max r:  max over (B11)-(B14) at rho = r of (rhs - lhs) / rhs
///                                 (each rhs grows with rho, so rho_max >= r iff all hold at r);
///   spectral_radius b:           (sampled spectral radius of check's linearisation - b) / b;
///   max_command b:               (max over the runs of max_k ||c_k||_inf - b) / b;
/// and every run must end ok. A failed run makes J = 1e6 + the number of failed runs (a large
/// finite penalty, so an optimiser keeps going) and the point infeasible.
/// evaluate() is const and deterministic: the same p gives the same Evaluation, bit for bit.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "stability/bounds.hpp"
#include "tuning/tune_spec.hpp"

namespace ofc::tuning {

struct SeedRun {
  std::uint64_t seed = 0;
  simulation::Metrics metrics;
  simulation::Outcome outcome = simulation::Outcome::ok;
  std::string status = "ok";
};

struct Evaluation {
  std::vector<double> p;  ///< parameter values, natural units
  std::vector<std::optional<double>>
      metrics;  ///< aggregated, in simulation::metric_table() order (none: no such metric / no ok run)
  double J = 0.0;
  std::vector<double> constraints;  ///< in Objective::constraint_names() order
  bool feasible = false;
  long failed = 0;                ///< runs that did not end ok
  std::vector<SeedRun> runs;      ///< one per seed, in seed order
  std::optional<double> rho_max;  ///< Theorem 1 for these gains (output feedback)
  std::string binding;
  std::optional<double> spectral_radius;  ///< only with the spectral_radius constraint
  bool predicted = false;                 ///< from the prediction (one run, `runs` holds it), not the seeds
};

class Objective {
 public:
  static constexpr double kFailurePenalty = 1e6;

  /// Assembles the base scenario once and checks that every parameter path, at its start, min
  /// and max, makes a valid scenario (InputError naming the tune file and `parameters.<path>`).
  /// `jobs`: threads per evaluation (>= 1).
  /// `predicted`: operator() evaluates the prediction (TuneSpec::fidelity), which needs a
  /// sampled-data base with a sensor and no actuator (InputError naming `fidelity` otherwise);
  /// evaluate() and evaluate_base() on other seeds still simulate.
  Objective(const TuneSpec& spec, int jobs = 1, bool predicted = false);

  /// J and the rest at p over the search seeds.
  Evaluation operator()(const std::vector<double>& p) const { return evaluate(p, spec_->seeds, predicted_); }
  /// The same over other seeds (the held-out ones); `predicted`: the prediction instead of the runs.
  Evaluation evaluate(const std::vector<double>& p, const std::vector<std::uint64_t>& seeds, bool predicted = false) const;
  bool predicted() const { return predicted_; }
  /// The base scenario exactly as written (its own gains), over `seeds`.
  Evaluation evaluate_base(const std::vector<std::uint64_t>& seeds) const;

  /// The base spec with p set at every parameter path and its ties (InputError for a value the
  /// scenario refuses).
  scenario::Scenario spec_with(const std::vector<double>& p) const;
  std::vector<double> start() const;
  /// The base scenario's values at the parameter paths (start where it holds none).
  const std::vector<double>& base_values() const { return spec_->base_values; }
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }
  /// Whether the runs have an actuator: Evaluation::metrics then follows metric_table(true).
  bool has_actuator() const { return actuator_; }
  const TuneSpec& spec() const { return *spec_; }
  const scenario::Scenario& base() const { return spec_->base; }
  const std::vector<std::string>& warnings() const { return spec_->base.warnings; }

 private:
  Evaluation run(const scenario::Scenario& sc, const std::vector<std::uint64_t>& seeds, bool predicted = false) const;

  const TuneSpec* spec_;
  int jobs_;
  std::vector<std::vector<scenario::Knob>> knobs_;  ///< per parameter: its path, then its ties
  bool varies_problem_ = false;
  bool actuator_ = false;
  bool predicted_ = false;  ///< the base has an `actuator` block or a parameter makes one: the actuator metrics exist
  scenario::Problem base_problem_;
  std::optional<stability::ModelBounds> base_bounds_;
  std::vector<std::string> constraint_names_;
};

}  // namespace ofc::tuning
