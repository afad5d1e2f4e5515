#include "tuning/tuner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

#include "tuning/unit_box.hpp"

namespace ofc::tuning {

namespace {

nlopt::algorithm algorithm_named(const std::string& name, const std::string& file, const std::string& key) {
  const int a = nlopt_algorithm_from_string(name.c_str());  // NLopt's own table of names
  if (a < 0)
    throw InputError(file, key,
                     "unknown NLopt algorithm \"" + name +
                         "\"; expected e.g. LN_BOBYQA, LN_SBPLX, LN_COBYLA, LN_NELDERMEAD, GN_CRS2_LM, GN_ISRES, GN_DIRECT_L");
  if (name.size() < 3 || name[1] != 'N' || name[2] != '_')
    throw InputError(
        file, key,
        "\"" + name + "\" needs gradients, which J(p) does not have; expected a derivative-free (LN_ or GN_) algorithm");
  return static_cast<nlopt::algorithm>(a);
}

/// The algorithms of NLopt 2.7.1 that take inequality constraints themselves.
bool takes_constraints(const std::string& algorithm) { return algorithm == "LN_COBYLA" || algorithm == "GN_ISRES"; }

bool has_constraints(const TuneSpec& spec) {
  const auto& c = spec.constraints;
  return c.stability_rho || c.rho_max || c.spectral_radius || c.max_command || c.saturated;
}

enum class Way { none, native, auglag, penalty };

Way way_for(const TuneSpec& spec, const std::string& algorithm) {
  if (!has_constraints(spec)) return Way::none;
  switch (spec.constraint_method) {
    case ConstraintMethod::native:
      return Way::native;
    case ConstraintMethod::auglag:
      return Way::auglag;
    case ConstraintMethod::penalty:
      return Way::penalty;
    case ConstraintMethod::automatic:
      break;
  }
  if (takes_constraints(algorithm)) return Way::native;
  return algorithm[0] == 'L' ? Way::auglag : Way::penalty;
}

std::string reason(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol_rel reached";
    case nlopt::XTOL_REACHED:
      return "xtol_rel reached";
    case nlopt::MAXEVAL_REACHED:
      return "max_evals reached";
    case nlopt::MAXTIME_REACHED:
      return "max_seconds reached";
    default:
      return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

/// One stage of the search (the global algorithm, or the polish), as NLopt's callbacks see it.
struct Stage {
  const Objective* J = nullptr;
  TuneResult* result = nullptr;
  const TunerOptions* options = nullptr;
  nlopt::opt* opt = nullptr;
  bool penalty = false;
  double penalty_weight = 0.0;
  long budget = 0;             ///< evaluations this stage may still make
  std::vector<double> u0, p0;  ///< the stage's start in both coordinates (exact, not a round trip)
  std::exception_ptr failure;
  Evaluation refused;  ///< what NLopt sees past the budget

  std::vector<double> values(unsigned n, const double* u) const {
    if (std::equal(u, u + n, u0.begin(), u0.end())) return p0;
    return from_unit(J->spec().parameters, u);
  }

  /// J at p, from the evaluations so far when p was already evaluated (NLopt asks for f and
  /// then the constraints at the same point; a polish starts where the global stage ended).
  const Evaluation& at(const std::vector<double>& p) {
    for (const auto& e : result->evaluations)
      if (e.p == p) return e;
    // Past the budget or asked to stop: no new run (a population-based algorithm may not poll
    // force_stop while it seeds its population).
    if (budget <= 0 || (options->stop && options->stop->load())) {
      refused.J = HUGE_VAL;
      refused.constraints.assign(J->constraint_names().size(), HUGE_VAL);
      opt->force_stop();
      return refused;
    }
    result->evaluations.push_back((*J)(p));
    const std::size_t k = result->evaluations.size() - 1;
    const Evaluation& last = result->evaluations[k];
    const bool better = last.feasible && (!result->best || last.J < result->evaluations[*result->best].J);
    if (better) result->best = k;
    if (options->on_evaluation) options->on_evaluation(k, last, better);
    --budget;
    if ((options->stop && options->stop->load()) || budget <= 0) opt->force_stop();
    return last;
  }
  const Evaluation& at(unsigned n, const double* u) { return at(values(n, u)); }

  double penalised(const Evaluation& e) const {
    double v = 0.0;
    for (const double g : e.constraints) v += std::max(0.0, g);
    return e.J + penalty_weight * v;
  }
};

double objective_callback(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only (check_algorithms)
  auto* s = static_cast<Stage*>(data);
  try {
    const Evaluation& e = s->at(n, u);
    return s->penalty ? s->penalised(e) : e.J;
  } catch (...) {  // kept whole (NLopt would keep only a message) and rethrown after optimize
    s->failure = std::current_exception();
    s->opt->force_stop();
    return HUGE_VAL;
  }
}

void constraints_callback(unsigned m, double* g, unsigned n, const double* u, double* grad, void* data) {
  (void)grad;
  auto* s = static_cast<Stage*>(data);
  try {
    const Evaluation& e = s->at(n, u);
    for (unsigned i = 0; i < m; ++i) g[i] = e.constraints[i];
  } catch (...) {
    s->failure = std::current_exception();
    s->opt->force_stop();
    for (unsigned i = 0; i < m; ++i) g[i] = HUGE_VAL;
  }
}

std::vector<double> to_unit(const Objective& J, const std::vector<double>& p) { return tuning::to_unit(J.spec().parameters, p); }

/// One NLopt run from `u`; returns its stop reason.
std::string run_stage(const Objective& J, const std::string& name, const std::vector<double>& p0, long budget,
                      double seconds_left, double penalty_weight, TuneResult& result, const TunerOptions& options) {
  std::vector<double> u = to_unit(J, p0);
  const TuneSpec& spec = J.spec();
  const unsigned n = static_cast<unsigned>(u.size());
  const nlopt::algorithm algorithm = algorithm_named(name, spec.file, "algorithm");
  const Way way = way_for(spec, name);
  // AUGLAG (Conn, Gould & Toint's augmented Lagrangian, as NLopt implements it) minimises a
  // sequence of bound-constrained subproblems with `algorithm` as its subsidiary optimiser.
  nlopt::opt opt(way == Way::auglag ? nlopt::AUGLAG : algorithm, n);
  auto configure = [&](nlopt::opt& o) {
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    o.set_xtol_rel(spec.xtol_rel);
    o.set_ftol_rel(spec.ftol_rel);
    o.set_initial_step(std::vector<double>(n, 0.125));
  };
  configure(opt);
  opt.set_maxeval(static_cast<int>(2 * budget + 2));  // the budget of NEW points is counted by Stage::at
  if (spec.max_seconds) opt.set_maxtime(std::max(seconds_left, 1e-3));
  if (way == Way::auglag) {
    nlopt::opt subsidiary(algorithm, n);
    configure(subsidiary);
    opt.set_local_optimizer(subsidiary);
  }
  nlopt::srand(spec.seed);
  Stage stage;
  stage.J = &J;
  stage.result = &result;
  stage.options = &options;
  stage.opt = &opt;
  stage.budget = budget;
  for (auto& x : u) x = std::clamp(x, 0.0, 1.0);
  stage.u0 = u;
  stage.p0 = p0;
  const std::size_t m = J.constraint_names().size();
  stage.penalty = way == Way::penalty;
  stage.penalty_weight = penalty_weight;
  opt.set_min_objective(objective_callback, &stage);
  if (way == Way::native || way == Way::auglag)
    opt.add_inequality_mconstraint(constraints_callback, &stage, std::vector<double>(m, 0.0));
  double f = 0.0;
  std::string why;
  try {
    why = reason(opt.optimize(u, f));
  } catch (const nlopt::forced_stop&) {
    why = options.stop && options.stop->load() ? "interrupted" : "max_evals reached";
  } catch (const nlopt::roundoff_limited&) {
    why = "roundoff-limited";
  } catch (const std::runtime_error& e) {
    if (stage.failure) std::rethrow_exception(stage.failure);
    why = std::string("NLopt failure: ") + e.what();
  }
  if (stage.failure) std::rethrow_exception(stage.failure);
  return why;
}

}  // namespace

void check_algorithms(const TuneSpec& spec) {
  algorithm_named(spec.algorithm, spec.file, "algorithm");
  if (!spec.local_algorithm.empty()) {
    algorithm_named(spec.local_algorithm, spec.file, "local_algorithm");
    if (spec.local_algorithm[0] != 'L')
      throw InputError(spec.file, "local_algorithm", "expected a local (LN_) algorithm, got \"" + spec.local_algorithm + "\"");
    if (spec.algorithm[0] != 'G')
      throw InputError(spec.file, "local_algorithm",
                       "a polish follows a global (GN_) algorithm; `algorithm` is " + spec.algorithm);
  }
  if (spec.constraint_method == ConstraintMethod::native && has_constraints(spec))
    for (const std::string* a : {&spec.algorithm, &spec.local_algorithm})
      if (!a->empty() && !takes_constraints(*a))
        throw InputError(spec.file, "constraint_method",
                         "\"native\" needs an algorithm that takes constraints (LN_COBYLA, GN_ISRES); " + *a +
                             " does not: use \"auglag\" or \"penalty\"");
}

std::string constraint_handling(const TuneSpec& spec, const std::string& algorithm) {
  switch (way_for(spec, algorithm)) {
    case Way::none:
      return "none";
    case Way::native:
      return "NLopt inequality constraints";
    case Way::auglag:
      return "NLopt inequality constraints via AUGLAG around " + algorithm;
    case Way::penalty:
      break;
  }
  return "penalty";
}

TuneResult tune(const Objective& J, const TunerOptions& options) {
  const TuneSpec& spec = J.spec();
  check_algorithms(spec);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  TuneResult result;
  // The start point first: it sets the penalty's scale and is a candidate like any other.
  const long polish = spec.local_algorithm.empty() ? 0 : spec.max_evals / 3;
  double penalty_weight = 0.0;
  {
    Stage probe;
    nlopt::opt dummy(nlopt::LN_COBYLA, static_cast<unsigned>(spec.parameters.size()));
    probe.J = &J;
    probe.result = &result;
    probe.options = &options;
    probe.opt = &dummy;
    probe.budget = 1;
    const Evaluation& e0 = probe.at(J.start());
    penalty_weight = 100.0 * std::max(std::abs(e0.J), 1e-12);
  }
  result.constraint_handling = spec.algorithm + ": " + constraint_handling(spec, spec.algorithm);
  const long global = spec.max_evals - polish - static_cast<long>(result.evaluations.size());
  if (global > 0 && !(options.stop && options.stop->load()))
    result.stop_reason = run_stage(J, spec.algorithm, J.start(), global, spec.max_seconds.value_or(0) - elapsed(), penalty_weight,
                                   result, options);
  else
    result.stop_reason = options.stop && options.stop->load() ? "interrupted" : "max_evals reached";
  const long left = spec.max_evals - static_cast<long>(result.evaluations.size());
  const bool time_left = !spec.max_seconds || elapsed() < *spec.max_seconds;
  if (!spec.local_algorithm.empty() && left > 0 && time_left && result.stop_reason != "interrupted") {
    const std::vector<double> from = result.best ? result.evaluations[*result.best].p : J.start();
    result.constraint_handling += "; " + spec.local_algorithm + ": " + constraint_handling(spec, spec.local_algorithm);
    result.stop_reason += "; polish: " + run_stage(J, spec.local_algorithm, from, left, spec.max_seconds.value_or(0) - elapsed(),
                                                   penalty_weight, result, options);
  }
  result.interrupted = options.stop && options.stop->load();
  result.seconds = elapsed();
  return result;
}

}  // namespace ofc::tuning
