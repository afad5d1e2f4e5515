#pragma once
/// The error-vs-chatter front of a tune file (`ofc tune --pareto K`): K tunings of the same
/// file that differ only in the weight w_c of `chatter` in J = sum_k w_k m_k, log-spaced over
/// [w_lo, w_hi], each from the file's start point, each then run on the held-out seeds. The
/// front's two coordinates are the error part E = sum over the other metrics of w_k m_k (the
/// file's weights, so E = rms_att for the spacecraft preset) and the chatter, both on the
/// held-out seeds, and a point is on the front when no other point (the base gains included)
/// has E and chatter both no larger and one smaller.
#include <atomic>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tuning/tuner.hpp"

namespace ofc::tuning {

/// K weights log-spaced over [lo, hi] (0 < lo <= hi; K = 1 gives lo).
std::vector<double> front_weights(double lo, double hi, int K);

/// The error part E and the chatter of an evaluation under `spec`'s weights (chatter's own
/// weight left out of E); nullopt where a metric is missing (no run ok).
std::optional<double> error_part(const TuneSpec& spec, const Evaluation& e);
std::optional<double> chatter_of(const Evaluation& e);

/// For points (E_i, c_i): true where no other point dominates (both <=, one <).
std::vector<bool> non_dominated(const std::vector<std::pair<double, double>>& points);

struct FrontPoint {
  double chatter_weight = 0.0;
  TuneSpec spec;  ///< the file with that weight (the Objective's own)
  TuneResult result;
  std::optional<Evaluation> holdout;  ///< the best feasible point on the held-out seeds
};

struct FrontOptions {
  int jobs = 1;
  const std::atomic<bool>* stop = nullptr;
  /// Before each tuning (its index), and per evaluation as TunerOptions::on_evaluation.
  std::function<void(std::size_t)> on_point;
  std::function<void(std::size_t, std::size_t, const Evaluation&, bool)> on_evaluation;
};

/// The K tunings, in weight order; stops after the tuning under way when `stop` is set (the
/// points done are returned). Throws InputError naming `objective.weights` when the file
/// weighs no chatter.
std::deque<FrontPoint> tune_front(const TuneSpec& spec, const std::vector<double>& weights, const FrontOptions& options = {});

/// One row of the front's table: the base gains (label "base") or a tuned point, with its
/// evaluations on the search and the held-out seeds.
struct FrontRow {
  std::string label;
  double chatter_weight = 0.0;  ///< 0 for the base
  std::vector<double> p;        ///< parameter values
  Evaluation search, holdout;
  long evaluations = 0;           ///< of its tuning (0 for the base)
  double E = 0.0, chatter = 0.0;  ///< held-out error part and chatter (+inf where missing)
  bool on_front = false;          ///< no other row (the base included) dominates it
};

/// What `--pareto` reports: the rows (the base first, then every point with a feasible best, in
/// weight order), which tuned points dominate the base, and the chatter of the tuned front at the
/// base's error (linear between the two front points whose E bracket it; none outside them).
struct FrontAnalysis {
  std::vector<FrontRow> rows;
  std::vector<std::string> dominating_base;
  std::optional<double> chatter_at_base_error;
  std::vector<std::size_t> without_feasible;  ///< front indices whose tuning found no feasible point
};

FrontAnalysis analyse_front(const TuneSpec& spec, const Evaluation& base_search, const Evaluation& base_holdout,
                            const std::deque<FrontPoint>& front);

}  // namespace ofc::tuning
