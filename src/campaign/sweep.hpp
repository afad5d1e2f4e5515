#pragma once
/// One sweep: the base scenario assembled once into a shared Problem, and per run the base
/// document with that run's overrides, parsed and validated like a file, assembled into an
/// Instance (and into a Problem of its own only when the run varies the plant, the controller's
/// model, the motion, or the arm's initial pose that the motion starts from), run without
/// keeping rows, and reduced to one CSV row: the varied values, every metric of docs/reference/outputs.md, the status,
/// and Theorem 1's verdict for the gain set (rho_max, the binding inequality; optionally the
/// sampled spectral radius of `check`'s linearisation). Robot files are read once.
/// `run` is const and thread-safe; runs are independent and deterministic.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "campaign/sweep_plan.hpp"
#include "io/robot_library.hpp"
#include "io/scenario.hpp"
#include "simulation/setup.hpp"
#include "stability/bounds.hpp"

namespace ofc::campaign {

struct SweepRow {
  long index = 0;
  std::vector<io::json> values;  ///< one per varied path (null: not set by this run)
  simulation::Metrics metrics;
  simulation::Outcome outcome = simulation::Outcome::ok;
  std::string status = "ok";
  bool output_feedback = false;
  std::optional<double> rho_max;   ///< when (B11)-(B14) hold for some rho
  std::string binding;             ///< output feedback: the inequality that binds (or fails)
  std::optional<double> spectral_radius;  ///< with `check`: sampled spectral radius at T
};

struct SweepOptions {
  bool check = false;  ///< also linearise each run's loop (costly)
};

class Sweep {
 public:
  /// Reads the robot files the base names and assembles the base problem; throws InputError.
  Sweep(const io::SweepSpec& spec, SweepOptions options = {});

  const SweepPlan& plan() const { return plan_; }
  const io::SweepSpec& spec() const { return *spec_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Assembles the scenario of every run without running it, so that an invalid varied value
  /// is reported before any run starts: InputError naming the sweep file, where the value is
  /// written in it, the value, and the scenario's own complaint.
  void validate() const;

  /// Runs `index`. A failed run is a row with its reason, never an exception (InputError only
  /// for input that validate() would have rejected).
  SweepRow run(long index) const;

  /// CSV columns: index, the varied paths, the metrics, status, rho_max, binding
  /// [, spectral_radius].
  std::vector<std::string> columns() const;
  /// The CSV fields of a row, in columns() order (numbers as the shortest round-trip text).
  std::vector<std::string> fields(const SweepRow& row) const;

 private:
  io::Scenario scenario(long index) const;

  const io::SweepSpec* spec_;
  SweepOptions options_;
  SweepPlan plan_;
  mutable io::RobotLibrary robots_;
  bool has_position_ = false;
  bool varies_problem_ = false;  ///< a varied path is part of the Problem: each run assembles its own
  io::Scenario base_;
  simulation::Problem base_problem_;
  std::optional<stability::ModelBounds> base_bounds_;
  std::vector<std::string> warnings_;
};

/// Metric columns of a sweep row, in order (docs/reference/outputs.md).
const std::vector<std::string>& metric_columns();

}  // namespace ofc::campaign
