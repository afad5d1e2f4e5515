#pragma once
/// The design search: NLopt's LN_COBYLA (Powell's derivative-free method, handling the box
/// itself) minimises a candidate's worst normalised requirement, worst_g = max_i g_i
/// (design/evaluation.hpp), over the parameter box in the tuner's unit coordinates
/// (tuning/unit_box.hpp), from the base scenario's values. It stops as soon as a candidate
/// meets every requirement with the design margin (worst_g <= target, default 0.9: 10% left for
/// the verification on fresh seeds), or on the budget (evaluations, seconds), NLopt's
/// tolerances, or `stop` (Ctrl-C). The answer is the candidate with the smallest worst_g seen.
/// Deterministic for a given design file when the seconds budget does not bind (COBYLA is
/// deterministic; the candidates' runs are, for any number of jobs).
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "design/evaluation.hpp"

namespace ofc::design {

struct SearchOptions {
  int jobs = 1;
  double target = 0.9;
  const std::atomic<bool>* stop = nullptr;
  /// After each candidate: its index, and whether it is the new best.
  std::function<void(std::size_t, const CandidateResult&, bool)> on_evaluation;
};

struct SearchResult {
  std::vector<CandidateResult> evaluations;  ///< every candidate, in order
  std::optional<std::size_t> best;           ///< smallest worst_g
  std::string stop_reason;
  bool interrupted = false;
  double seconds = 0.0;
};

SearchResult search(const Evaluator& evaluator, const SearchOptions& options);

}  // namespace ofc::design
