#pragma once
/// The NLopt adapter around J(p) (tuning/objective.hpp). NLopt sees u in [0, 1]^n, one
/// coordinate per parameter: p = min + u (max - min), or p = min (max / min)^u for a log-scale
/// parameter (optimised in log space), so one xtol_rel and one initial step (1/8 of each range)
/// suit every parameter. Debian's NLopt 2.7.1 has no std::function objective: the C callback
/// (unsigned, const double*, double*, void*) forwards to J, and the constraints' callback reads
/// the same evaluation from a one-point cache (NLopt asks for f and then c at the same u).
///
/// Constraints go to NLopt as inequality constraints where the algorithm handles them
/// (LN_COBYLA, GN_ISRES), through NLopt's AUGLAG around any other local algorithm (LN_BOBYQA,
/// LN_SBPLX, ...), and into the objective as the penalty
///   J + 100 |J(start)| sum_i max(0, g_i)
/// for the other global ones (the tune file's `constraint_method` overrides the choice). Either way the answer is the best
/// FEASIBLE evaluation seen, whatever NLopt returns. With `local_algorithm` the global stage has two thirds of max_evals and the
/// polish, from the global stage's best point, the rest. Stops on the budget (max_evals, max_seconds), the tolerances, or `stop`
/// (Ctrl-C: polled after every evaluation, then opt.force_stop()).
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tuning/objective.hpp"

namespace ofc::tuning {

/// Throws InputError naming `algorithm` / `local_algorithm` when NLopt 2.7.1 does not know
/// the name, or the algorithm needs gradients, or a local polish follows a local algorithm.
void check_algorithms(const TuneSpec& spec);

struct TuneResult {
  std::vector<Evaluation> evaluations;  ///< every evaluation of J, in order
  std::optional<std::size_t> best;      ///< the best feasible one
  std::string constraint_handling;      ///< how the constraints reached the optimiser
  std::string stop_reason;              ///< NLopt's, or "interrupted"
  bool interrupted = false;
  double seconds = 0.0;
};

struct TunerOptions {
  const std::atomic<bool>* stop = nullptr;
  /// After each evaluation: its index and whether it is the new best feasible point.
  std::function<void(std::size_t, const Evaluation&, bool)> on_evaluation;
};

/// Runs the tune file's algorithm(s) on J. Deterministic for a given file (nlopt::srand(seed)).
TuneResult tune(const Objective& J, const TunerOptions& options = {});

/// How the constraints of `spec` reach `algorithm`: "none", "NLopt inequality constraints",
/// "NLopt inequality constraints via AUGLAG around <algorithm>" or "penalty".
std::string constraint_handling(const TuneSpec& spec, const std::string& algorithm);

}  // namespace ofc::tuning
