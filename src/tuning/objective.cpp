#include "tuning/objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>

#include "campaign/ordered_pool.hpp"
#include "io/sweep_file.hpp"
#include "stability/analysis.hpp"
#include "stability/conditions.hpp"

namespace ofc::tuning {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

/// The aggregate of `v` (non-empty) as `ofc sweep`'s summary computes it.
double aggregate(std::vector<double> v, io::Aggregate a) {
  std::sort(v.begin(), v.end());
  if (a == io::Aggregate::max) return v.back();
  if (a == io::Aggregate::p95) {
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
    return v[std::max<std::size_t>(rank, 1) - 1];
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double metric(const simulation::Metrics& m, std::size_t k) {
  switch (k) {
    case 0: return m.rms_pos;
    case 1: return m.max_pos;
    case 2: return m.rms_att;
    case 3: return m.max_att;
    case 4: return m.final_pos;
    case 5: return m.final_att;
    default: return m.chatter;
  }
}

/// max over (B11)-(B14) at rho of (rhs - lhs) / rhs: < 0 iff all hold.
double stability_margin(const stability::ModelBounds& b, const controllers::Gains& gains, double rho) {
  const stability::Conditions c = stability::evaluate_conditions(b, stability::gain_eigenvalues(gains), rho);
  double g = -HUGE_VAL;
  for (const auto& q : c.B) g = std::max(g, (q.rhs - q.lhs) / std::max(std::abs(q.rhs), 1e-300));
  return g;
}

}  // namespace

Objective::Objective(const io::TuneSpec& spec, int jobs) : spec_(&spec), jobs_(std::max(1, jobs)) {
  has_position_ = io::has_position_coordinates(spec.base_document);
  base_ = io::parse_scenario(spec.base_document, spec.base_file, &robots_);
  base_problem_ = simulation::build_problem(base_);
  const simulation::Instance base_in = simulation::build_instance(base_, base_problem_);
  const bool of = base_in.controller.output_feedback;
  auto paths_of = [](const io::TuneParameter& p) {
    std::vector<std::string> all{p.path};
    all.insert(all.end(), p.tie.begin(), p.tie.end());
    return all;
  };
  for (const auto& p : spec.parameters)
    for (const auto& path : paths_of(p)) {
      if (starts_with(path, "sensor.seed"))
        throw io::InputError(spec.file, "parameters." + p.path, "sensor.seed is not tunable (the search seeds are `seeds`)");
      if (starts_with(path, "system") || starts_with(path, "controller_model") || starts_with(path, "trajectory") ||
          (starts_with(path, "initial") && base_.system.type == "manipulator"))
        varies_problem_ = true;
    }
  if (of && !varies_problem_) {
    const std::vector<double> y0 = stability::initial_coordinates(base_problem_, base_in);
    base_bounds_ = stability::model_bounds(*base_problem_.model, *base_problem_.motion, y0.data());
  }
  for (std::size_t k = 0; k < spec.objective.weights.size(); ++k) {
    const std::string& m = spec.objective.weights[k].first;
    if (!has_position_ && (m == "rms_pos" || m == "max_pos" || m == "final_pos"))
      throw io::InputError(spec.file, "objective.weights." + m, "the base scenario has no position coordinates");
  }
  const auto& c = spec.constraints;
  auto need_of = [&](const char* key) {
    if (!of) throw io::InputError(spec.file, std::string("constraints.") + key, "needs the output_feedback controller (Theorem 1)");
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
    if (!(base_.period > 0))
      throw io::InputError(spec.file, "constraints.spectral_radius", "needs a sampled-data base scenario (sampling.period > 0)");
    constraint_names_.push_back("spectral_radius");
  }
  if (c.max_command) constraint_names_.push_back("max_command");

  // Every path at its start, min and max must make a valid scenario, before any run.
  const std::vector<double> x0 = start();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    for (const double v : {spec.parameters[i].start, spec.parameters[i].min, spec.parameters[i].max}) {
      std::vector<double> p = x0;
      p[i] = v;
      const std::string key = "parameters." + spec.parameters[i].path;
      try {
        const io::Scenario sc = io::parse_scenario(document(p), spec.base_file, &robots_);
        const simulation::Problem own = varies_problem_ ? simulation::build_problem(sc) : simulation::Problem{};
        simulation::build_instance(sc, varies_problem_ ? own : base_problem_);
      } catch (const io::InputError& e) {
        throw io::InputError(spec.file, key, "the value " + io::json(v).dump() + " makes an invalid scenario: " + e.what());
      }
    }
  for (const auto& p : spec.parameters) base_values_.push_back(io::number_at_path(spec.base_document, p.path).value_or(p.start));
}

std::vector<double> Objective::start() const {
  std::vector<double> x;
  for (const auto& p : spec_->parameters) x.push_back(p.start);
  return x;
}

io::json Objective::document(const std::vector<double>& p) const {
  io::json doc = spec_->base_document;
  for (std::size_t i = 0; i < spec_->parameters.size(); ++i) {
    const auto& par = spec_->parameters[i];
    const std::string key = "parameters." + par.path;
    io::apply_override(doc, par.path, p[i], has_position_, spec_->file, key);
    for (const auto& t : par.tie) io::apply_override(doc, t, p[i], has_position_, spec_->file, key + ".tie");
  }
  return doc;
}

io::Scenario Objective::scenario(const io::json& doc) const { return io::parse_scenario(doc, spec_->base_file, &robots_); }

Evaluation Objective::evaluate(const std::vector<double>& p, const std::vector<std::uint64_t>& seeds) const {
  Evaluation e;
  try {
    e = run(scenario(document(p)), seeds);
  } catch (const io::InputError& bad) {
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
    e.metrics.assign(io::tune_metric_names().size(), std::nullopt);
    e.J = kFailurePenalty + static_cast<double>(e.failed);
    e.constraints.assign(constraint_names_.size(), 1.0);  // violated, as when every run fails
    e.feasible = false;
  }
  e.p = p;
  return e;
}

Evaluation Objective::evaluate_base(const std::vector<std::uint64_t>& seeds) const {
  Evaluation e = run(base_, seeds);
  e.p = base_values_;
  return e;
}

Evaluation Objective::run(const io::Scenario& sc, const std::vector<std::uint64_t>& seeds) const {
  const simulation::Problem own = varies_problem_ ? simulation::build_problem(sc) : simulation::Problem{};
  const simulation::Problem& problem = varies_problem_ ? own : base_problem_;
  simulation::Instance in = simulation::build_instance(sc, problem);
  in.options.keep_rows = false;

  Evaluation e;
  e.runs.resize(seeds.size());
  static const std::atomic<bool> never{false};  // an evaluation always completes; the tuner stops between them
  const std::function<SeedRun(long)> work = [&](long k) {
    simulation::Instance mine = in;
    mine.seed = seeds[static_cast<std::size_t>(k)];  // what build_instance reads from sensor.seed
    const simulation::RunResult r = simulation::run(problem, mine);
    return SeedRun{mine.seed, r.metrics, r.outcome, r.status};
  };
  const std::function<void(long, SeedRun&)> emit = [&](long k, SeedRun& r) { e.runs[static_cast<std::size_t>(k)] = std::move(r); };
  campaign::ordered_parallel<SeedRun>(static_cast<long>(seeds.size()), std::min<int>(jobs_, static_cast<int>(seeds.size())), never,
                                      work, emit);

  const auto& names = io::tune_metric_names();
  double max_command = 0.0;
  for (const auto& r : e.runs) {
    if (r.outcome != simulation::Outcome::ok) ++e.failed;
    else max_command = std::max(max_command, r.metrics.max_command);
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::vector<double> v;
    const bool pos = k == 0 || k == 1 || k == 4;
    for (const auto& r : e.runs)
      if (r.outcome == simulation::Outcome::ok && (!pos || r.metrics.has_position)) v.push_back(metric(r.metrics, k));
    e.metrics.push_back(v.empty() ? std::nullopt : std::optional<double>(aggregate(v, spec_->objective.aggregate)));
  }
  if (e.failed > 0) {
    e.J = kFailurePenalty + static_cast<double>(e.failed);
  } else {
    for (const auto& [m, w] : spec_->objective.weights) {
      const std::size_t k = static_cast<std::size_t>(std::find(names.begin(), names.end(), m) - names.begin());
      e.J += w * e.metrics[k].value_or(0.0);
    }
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
  e.feasible = feasible;
  return e;
}

}  // namespace ofc::tuning
