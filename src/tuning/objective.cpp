#include "tuning/objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <sstream>

#include "campaign/ordered_pool.hpp"
#include "simulation/metric_table.hpp"
#include "stability/analysis.hpp"
#include "stability/conditions.hpp"
#include "stability/noise_prediction.hpp"

namespace ofc::tuning {

namespace {

/// max over (B11)-(B14) at rho of (rhs - lhs) / rhs: < 0 iff all hold.
double stability_margin(const stability::ModelBounds& b, const controllers::Gains& gains, double rho) {
  const stability::Conditions c = stability::evaluate_conditions(b, stability::gain_eigenvalues(gains), rho);
  double g = -HUGE_VAL;
  for (const auto& q : c.B) g = std::max(g, (q.rhs - q.lhs) / std::max(std::abs(q.rhs), 1e-300));
  return g;
}

}  // namespace

namespace {

/// One evaluation from the prediction: the loop run once without its sensor (the transient, the
/// model error, the deterministic part of every metric), plus check's noise prediction at the end
/// of the motion (docs/model.md §4) for rms_pos, rms_att and chatter, the two taken as
/// independent: sqrt(nominal^2 + predicted^2). A loop that is not locally stable fails.
SeedRun predicted_run(const scenario::Problem& problem, const scenario::Instance& in) {
  scenario::Instance nominal = in;
  nominal.has_sensor = false;
  nominal.channels.clear();
  const simulation::RunResult r = scenario::run(problem, nominal);
  SeedRun out{in.seed, r.metrics, r.outcome, r.status};
  if (!r.ok()) return out;
  try {
    scenario::Setup setup = scenario::make_setup(problem, in);
    const stability::PredictedNoise p = stability::predict_noise(setup).end;
    auto add = [](double a, double b) { return std::sqrt(a * a + b * b); };
    out.metrics.chatter = add(r.metrics.chatter, p.chatter);
    if (p.has_position) out.metrics.rms_pos = add(r.metrics.rms_pos, p.rms_pos);
    if (p.has_attitude) out.metrics.rms_att = add(r.metrics.rms_att, p.rms_att);
  } catch (const std::exception& e) {
    out.outcome = simulation::Outcome::diverged;
    out.status = std::string("predicted: ") + e.what();
  }
  return out;
}

}  // namespace

Objective::Objective(const TuneSpec& spec, int jobs, bool predicted)
    : spec_(&spec), jobs_(std::max(1, jobs)), predicted_(predicted) {
  const scenario::Scenario& base = spec.base;
  base_problem_ = scenario::build_problem(base);
  const scenario::Instance base_in = scenario::build_instance(base, base_problem_);
  const bool of = base_in.controller.output_feedback;
  for (const auto& p : spec.parameters) {
    std::vector<std::string> paths{p.path};
    paths.insert(paths.end(), p.tie.begin(), p.tie.end());
    knobs_.emplace_back();
    for (const auto& path : paths) {
      if (path.rfind("sensor.seed", 0) == 0)
        throw InputError(spec.file, "parameters." + p.path, "sensor.seed is not tunable (the search seeds are `seeds`)");
      try {
        knobs_.back().push_back(scenario::Knob::compile(path, base));
      } catch (const InputError& e) {
        throw InputError(spec.file, "parameters." + p.path + (path == p.path ? "" : ".tie"),
                         std::string("cannot tune this path: ") + e.what());
      }
      varies_problem_ = varies_problem_ || knobs_.back().back().touches_problem();
    }
  }
  if (of && !varies_problem_) {
    const std::vector<double> y0 = stability::initial_coordinates(base_problem_, base_in);
    base_bounds_ = stability::model_bounds(*base_problem_.model, *base_problem_.motion, y0.data());
  }
  actuator_ = base.actuator.given;
  for (const auto& p : spec.parameters) actuator_ = actuator_ || p.path.rfind("actuator.", 0) == 0;
  for (std::size_t k = 0; k < spec.objective.weights.size(); ++k) {
    const std::string& m = spec.objective.weights[k].first;
    const simulation::MetricInfo& info = simulation::metric_table(true)[*simulation::metric_index(m, true)];
    if (!base.has_position() && info.position_only())
      throw InputError(spec.file, "objective.weights." + m, "the base scenario has no position coordinates");
    if (!actuator_ && info.actuator_only())
      throw InputError(spec.file, "objective.weights." + m, "needs an `actuator` block in the base scenario");
  }
  const auto& c = spec.constraints;
  auto need_of = [&](const char* key) {
    if (!of) throw InputError(spec.file, std::string("constraints.") + key, "needs the output_feedback controller (Theorem 1)");
  };
  if (c.stability_rho) {
    need_of("stability_rho");
    constraint_names_.push_back("stability_rho");
  }
  if (c.rho_max) {
    need_of("rho_max");
    constraint_names_.push_back("rho_max");
  }
  if (c.spectral_radius) {
    need_of("spectral_radius");
    if (!(base.period > 0))
      throw InputError(spec.file, "constraints.spectral_radius", "needs a sampled-data base scenario (sampling.period > 0)");
    constraint_names_.push_back("spectral_radius");
  }
  if (c.max_command) constraint_names_.push_back("max_command");
  if (c.saturated) {
    if (!actuator_) throw InputError(spec.file, "constraints.saturated", "needs an `actuator` block in the base scenario");
    constraint_names_.push_back("saturated");
  }

  if (predicted_ && (!(base.period > 0) || !base.sensor.present || actuator_ || !of))
    throw InputError(spec.file, "fidelity",
                     "the prediction needs an output_feedback base with sampling.period > 0, a sensor and no `actuator` block");

  // Every path at its start, min and max must make a valid scenario, before any run.
  const std::vector<double> x0 = start();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    for (const double v : {spec.parameters[i].start, spec.parameters[i].min, spec.parameters[i].max}) {
      std::vector<double> p = x0;
      p[i] = v;
      const std::string key = "parameters." + spec.parameters[i].path;
      try {
        const scenario::Scenario sc = spec_with(p);
        const scenario::Problem own = varies_problem_ ? scenario::build_problem(sc) : scenario::Problem{};
        scenario::build_instance(sc, varies_problem_ ? own : base_problem_);
      } catch (const InputError& e) {
        std::ostringstream shown;
        shown.precision(17);
        shown << v;
        throw InputError(spec.file, key, "the value " + shown.str() + " makes an invalid scenario: " + e.what());
      }
    }
}

std::vector<double> Objective::start() const {
  std::vector<double> x;
  for (const auto& p : spec_->parameters) x.push_back(p.start);
  return x;
}

scenario::Scenario Objective::spec_with(const std::vector<double>& p) const {
  scenario::Scenario sc = spec_->base;
  for (std::size_t i = 0; i < knobs_.size(); ++i)
    for (const scenario::Knob& k : knobs_[i]) k.apply(sc, p[i]);
  return sc;
}

Evaluation Objective::evaluate(const std::vector<double>& p, const std::vector<std::uint64_t>& seeds, bool predicted) const {
  Evaluation e;
  try {
    e = run(spec_with(p), seeds, predicted);
  } catch (const InputError& bad) {
    // A candidate the bounds allow can still make an invalid scenario (a NaN from the optimiser,
    // a gain combination the scenario rejects): every run of it fails with the reason, J takes
    // the failure penalty and the point is infeasible; the search goes on.
    e.runs.assign(seeds.size(), SeedRun{});
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      e.runs[k].seed = seeds[k];
      e.runs[k].outcome = simulation::Outcome::invalid_input;
      e.runs[k].status = std::string("invalid input: ") + bad.what();
    }
    e.failed = static_cast<long>(seeds.size());
    e.metrics.assign(simulation::metric_table(actuator_).size(), std::nullopt);
    e.J = kFailurePenalty + static_cast<double>(e.failed);
    e.constraints.assign(constraint_names_.size(), 1.0);  // violated, as when every run fails
    e.feasible = false;
  }
  e.p = p;
  return e;
}

Evaluation Objective::evaluate_base(const std::vector<std::uint64_t>& seeds) const {
  Evaluation e = run(spec_->base, seeds);
  e.p = spec_->base_values;
  return e;
}

Evaluation Objective::run(const scenario::Scenario& sc, const std::vector<std::uint64_t>& seeds, bool predicted) const {
  const scenario::Problem own = varies_problem_ ? scenario::build_problem(sc) : scenario::Problem{};
  const scenario::Problem& problem = varies_problem_ ? own : base_problem_;
  scenario::Instance in = scenario::build_instance(sc, problem);
  in.options.keep_rows = false;

  Evaluation e;
  e.predicted = predicted;
  e.runs.resize(predicted ? 1 : seeds.size());
  static const std::atomic<bool> never{false};  // an evaluation always completes; the tuner stops between them
  const std::function<SeedRun(long)> work = [&](long k) {
    scenario::Instance mine = in;
    mine.seed = seeds[static_cast<std::size_t>(k)];  // what build_instance reads from sensor.seed
    const simulation::RunResult r = scenario::run(problem, mine);
    return SeedRun{mine.seed, r.metrics, r.outcome, r.status};
  };
  const std::function<void(long, SeedRun&)> emit = [&](long k, SeedRun& r) {
    e.runs[static_cast<std::size_t>(k)] = std::move(r);
  };
  if (predicted) e.runs[0] = predicted_run(problem, in);
  else
    campaign::ordered_parallel<SeedRun>(static_cast<long>(seeds.size()), std::min<int>(jobs_, static_cast<int>(seeds.size())),
                                        never, work, emit);

  const auto& table = simulation::metric_table(actuator_);  // the actuator's metrics last: the others keep their index
  double max_command = 0.0;
  for (const auto& r : e.runs) {
    if (r.outcome != simulation::Outcome::ok) ++e.failed;
    else
      max_command = std::max(max_command, r.metrics.max_command);
  }
  for (const auto& m : table) {
    std::vector<double> v;
    for (const auto& r : e.runs)
      if (r.outcome == simulation::Outcome::ok && (!m.position_only() || r.metrics.has_position)) v.push_back(m.value(r.metrics));
    e.metrics.push_back(v.empty() ? std::nullopt : std::optional<double>(simulation::aggregate(v, spec_->objective.aggregate)));
  }
  if (e.failed > 0) {
    e.J = kFailurePenalty + static_cast<double>(e.failed);
  } else {
    for (const auto& [m, w] : spec_->objective.weights)
      e.J += w * e.metrics[*simulation::metric_index(m, actuator_)].value_or(0.0);
  }

  bool feasible = e.failed == 0;
  if (in.controller.output_feedback) {
    stability::ModelBounds bounds;
    if (base_bounds_) {
      bounds = *base_bounds_;
    } else {
      const std::vector<double> y0 = stability::initial_coordinates(problem, in);
      bounds = stability::model_bounds(*problem.model, *problem.motion, y0.data());
    }
    const stability::RhoMax v = stability::verdict(bounds, in.gains);
    if (v.exists) e.rho_max = v.rho;
    e.binding = stability::condition_name(v.binding);
    const auto& c = spec_->constraints;
    for (const auto& r : {c.stability_rho, c.rho_max})
      if (r) {
        e.constraints.push_back(stability_margin(bounds, in.gains, *r));
        feasible = feasible && e.constraints.back() < 0;
      }
    if (c.spectral_radius) {
      double g = 1.0;  // no linearisation: infeasible
      try {
        const stability::Analysis a = stability::analyse(sc, problem, in, {std::nullopt, true}, &bounds);
        if (a.lin && a.lin->sampled) {
          e.spectral_radius = a.lin->spectral_radius;
          g = (a.lin->spectral_radius - *c.spectral_radius) / *c.spectral_radius;
        }
      } catch (const std::runtime_error&) {
      }
      e.constraints.push_back(g);
      feasible = feasible && g < 0;
    }
  }
  if (spec_->constraints.max_command) {
    const double b = *spec_->constraints.max_command;
    e.constraints.push_back(e.failed == static_cast<long>(e.runs.size()) ? 1.0 : (max_command - b) / b);
    feasible = feasible && e.constraints.back() <= 0;
  }
  if (spec_->constraints.saturated) {
    // A fraction already: g = max over the ok runs of `saturated` - s (1 when every run failed).
    double sat = 0.0;
    for (const auto& r : e.runs)
      if (r.outcome == simulation::Outcome::ok) sat = std::max(sat, r.metrics.saturated);
    e.constraints.push_back(e.failed == static_cast<long>(e.runs.size()) ? 1.0 : sat - *spec_->constraints.saturated);
    feasible = feasible && e.constraints.back() <= 0;
  }
  e.feasible = feasible;
  return e;
}

}  // namespace ofc::tuning
