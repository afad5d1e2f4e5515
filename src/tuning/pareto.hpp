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
  TuneSpec spec;                 ///< the file with that weight (the Objective's own)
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

}  // namespace ofc::tuning
