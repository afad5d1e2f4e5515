#pragma once
/// `tune` (without --pareto) as a library call, shared by the CLI (src/cli/tune.cpp) and the
/// Python module (src/python/): NLopt over J(p) (tuning::tune), and for a two-stage tune file
/// (`fidelity: two_stage`) the simulated polish from the predicted search's best point.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "io/tune_file.hpp"
#include "tuning/objective.hpp"
#include "tuning/tuner.hpp"

namespace ofc::api {

struct TuneStages {
  tuning::TuneResult search;                    ///< on `J` (predicted for a staged file)
  std::optional<tuning::TuneResult> polish;     ///< two_stage: simulated, from the search's best point
  std::optional<tuning::TuneSpec> polish_spec;  ///< the polish's spec (its start points)
  /// The result that counts: the polish when there was one, else the search.
  const tuning::TuneResult& final_result() const { return polish ? *polish : search; }
  /// The polish's evaluations continue the search's numbering from here (0 without a polish).
  std::size_t offset() const { return polish ? search.evaluations.size() : 0; }
};

/// `J`: the search's objective, tuning::Objective(file.spec, jobs, staged) with staged = the
/// file's fidelity is not `simulated`. `on_evaluation(k, e, improved)` gets the evaluation's
/// number across both stages; `on_polish` is called when the polish starts, `on_search_end`
/// when the search has ended.
TuneStages tune_stages(const io::TuneFile& file, const tuning::Objective& J, int jobs, const std::atomic<bool>* stop,
                       const std::function<void(std::size_t, const tuning::Evaluation&, bool)>& on_evaluation,
                       const std::function<void(const tuning::TuneResult& search)>& on_search_end = {});

/// The provenance a tuned scenario carries in its `description`: the tune file, the algorithms,
/// the best feasible J over how many evaluations, and `version` (ofc::version_string()).
std::string tuned_description(const tuning::TuneSpec& spec, const tuning::Evaluation& best, const tuning::TuneResult& r,
                              const std::string& version);

}  // namespace ofc::api
