#include "design/search.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

#include "tuning/unit_box.hpp"

namespace ofc::design {

namespace {

/// What NLopt's callback sees: the evaluator, the budget and the results so far.
struct Run {
  const Evaluator* evaluator = nullptr;
  const SearchOptions* options = nullptr;
  SearchResult* result = nullptr;
  nlopt::opt* opt = nullptr;
  long budget = 0;
  std::vector<double> u0, p0;  ///< the start in both coordinates (exact, not a round trip)
  std::exception_ptr failure;
  bool reached = false;  ///< a candidate met the target

  double at(unsigned n, const double* u) {
    const std::vector<TuneParameter>& ps = evaluator->spec().parameters;
    const std::vector<double> p = std::equal(u, u + n, u0.begin(), u0.end()) ? p0 : tuning::from_unit(ps, u);
    for (const CandidateResult& c : result->evaluations)
      if (c.p == p) return c.worst_g;
    if (budget <= 0 || reached || (options->stop && options->stop->load())) {
      opt->force_stop();
      return HUGE_VAL;
    }
    EvaluationOptions eo;
    eo.jobs = options->jobs;
    result->evaluations.push_back(evaluator->evaluate(p, evaluator->spec().search_seeds, eo));
    const std::size_t k = result->evaluations.size() - 1;
    const CandidateResult& last = result->evaluations[k];
    const bool better = !result->best || last.worst_g < result->evaluations[*result->best].worst_g;
    if (better) result->best = k;
    if (options->on_evaluation) options->on_evaluation(k, last, better);
    --budget;
    reached = reached || (last.pass && last.worst_g <= options->target);
    if (reached || budget <= 0 || (options->stop && options->stop->load())) opt->force_stop();
    return last.worst_g;
  }
  using TuneParameter = tuning::TuneParameter;
};

double callback(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;  // derivative-free
  auto* run = static_cast<Run*>(data);
  try {
    return run->at(n, u);
  } catch (...) {  // kept whole and rethrown after optimize (NLopt would keep only a message)
    run->failure = std::current_exception();
    run->opt->force_stop();
    return HUGE_VAL;
  }
}

}  // namespace

SearchResult search(const Evaluator& evaluator, const SearchOptions& options) {
  const DesignSpec& spec = evaluator.spec();
  SearchResult result;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> p0;
  for (const auto& par : spec.parameters) p0.push_back(par.start);
  std::vector<double> u = tuning::to_unit(spec.parameters, p0);
  for (double& x : u) x = std::clamp(x, 0.0, 1.0);
  const unsigned n = static_cast<unsigned>(u.size());
  nlopt::opt opt(nlopt::LN_COBYLA, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_xtol_rel(1e-4);
  opt.set_initial_step(std::vector<double>(n, 0.125));
  opt.set_maxeval(static_cast<int>(2 * spec.budget.evaluations + 2));  // new points are counted by Run::at
  if (spec.budget.seconds) opt.set_maxtime(*spec.budget.seconds);
  nlopt::srand(spec.seed);
  Run run;
  run.evaluator = &evaluator;
  run.options = &options;
  run.result = &result;
  run.opt = &opt;
  run.budget = spec.budget.evaluations;
  run.u0 = u;
  run.p0 = p0;
  opt.set_min_objective(callback, &run);
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(u, f);
    result.stop_reason = r == nlopt::XTOL_REACHED      ? "xtol_rel reached"
                         : r == nlopt::MAXTIME_REACHED ? "seconds budget reached"
                         : r == nlopt::MAXEVAL_REACHED ? "evaluations budget reached"
                                                       : "nlopt result " + std::to_string(static_cast<int>(r));
  } catch (const nlopt::forced_stop&) {
    result.stop_reason = options.stop && options.stop->load() ? "interrupted"
                         : run.reached                        ? "every requirement met with the design margin"
                                                              : "evaluations budget reached";
  } catch (const nlopt::roundoff_limited&) {
    result.stop_reason = "roundoff-limited";
  } catch (const std::runtime_error& e) {
    if (run.failure) std::rethrow_exception(run.failure);
    result.stop_reason = std::string("NLopt failure: ") + e.what();
  }
  if (run.failure) std::rethrow_exception(run.failure);
  result.interrupted = options.stop && options.stop->load();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace ofc::design
