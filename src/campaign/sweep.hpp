#pragma once
/// One sweep: the base scenario assembled once into a shared Problem, and per run a copy of the
/// base spec with that run's values set by knobs (compiled once from the varied paths), assembled
/// into an Instance (and into a Problem of its own only when a knob touches the plant, the
/// controller's model or the motion), run without keeping rows, and reduced to one row: the
/// varied values, every metric of simulation/metric_table.hpp, the status, and Theorem 1's
/// verdict for the gain set (rho_max, the binding inequality; optionally the sampled spectral
/// radius of `check`'s linearisation). Nothing is read or parsed per run.
/// `run` is const and thread-safe; runs are independent and deterministic.
#include <optional>
#include <string>
#include <vector>

#include "campaign/sweep_plan.hpp"
#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "stability/bounds.hpp"
#include "stability/noise_prediction.hpp"

namespace ofc::campaign {

struct SweepRow {
  long index = 0;
  std::vector<Override> values;  ///< one per varied path (`set` false: not set by this run)
  simulation::Metrics metrics;
  simulation::Outcome outcome = simulation::Outcome::ok;
  std::string status = "ok";
  bool output_feedback = false;
  std::optional<double> rho_max;          ///< when (B11)-(B14) hold for some rho
  std::string binding;                    ///< output feedback: the inequality that binds (or fails)
  std::optional<double> spectral_radius;  ///< with `check`: sampled spectral radius at T
  /// With `predict`: the noise prediction at the end of the motion (docs/model.md §4), absent
  /// when it cannot be made (continuous time, no sensor, not locally stable, an actuator block).
  std::optional<stability::PredictedNoise> predicted;
};

struct SweepOptions {
  bool check = false;    ///< also linearise each run's loop (costly)
  bool predict = false;  ///< also predict each run's noise response (one linearisation, as check)
};

class Sweep {
 public:
  /// Compiles the varied paths into knobs and assembles the base problem; throws InputError.
  Sweep(const SweepSpec& spec, SweepOptions options = {});

  const SweepPlan& plan() const { return plan_; }
  const SweepSpec& spec() const { return *spec_; }
  const SweepOptions& options() const { return options_; }
  const std::vector<std::string>& warnings() const { return spec_->base.warnings; }

  /// Checks every value the sweep file writes before any run starts: InputError naming the sweep
  /// file, where the value is written in it, the value, and the scenario's own complaint. A grid
  /// value is checked alone on the base, a list point with all its values, a Monte Carlo
  /// parameter at the ends of its range (or its mean); a combination that only fails together
  /// fails its run with `invalid input: ...`.
  void validate() const;

  /// Runs `index`. A failed run is a row with its reason, never an exception.
  SweepRow run(long index) const;

  /// CSV columns: index, the varied paths, the metrics, status, rho_max, binding
  /// [, spectral_radius].
  std::vector<std::string> columns() const;
  /// The base has an `actuator` block or a varied path is in it: the actuator metrics are columns.
  bool has_actuator() const { return actuator_; }

 private:
  /// The base spec with `values` set (InputError naming the sweep file and `where(k)`).
  scenario::Scenario with(const std::vector<Override>& values, const std::function<std::string(std::size_t)>& where) const;
  void check_values(const std::vector<Override>& values, const std::function<std::string(std::size_t)>& where,
                    const std::string& what) const;

  const SweepSpec* spec_;
  SweepOptions options_;
  SweepPlan plan_;
  std::vector<scenario::Knob> knobs_;  ///< one per plan_.paths()
  bool varies_problem_ = false;        ///< a knob touches the Problem: each run assembles its own
  bool actuator_ = false;
  scenario::Problem base_problem_;
  std::optional<stability::ModelBounds> base_bounds_;
};

}  // namespace ofc::campaign
