#include "campaign/sweep.hpp"

#include <algorithm>

#include "simulation/metric_table.hpp"
#include "stability/analysis.hpp"

namespace ofc::campaign {

Sweep::Sweep(const SweepSpec& spec, SweepOptions options) : spec_(&spec), options_(options), plan_(spec) {
  if (!spec.seeds.empty() && std::count(plan_.paths().begin(), plan_.paths().end(), "sensor.seed") > 1)
    throw InputError(spec.file, "seeds", "not expected together with a varied sensor.seed");
  for (std::size_t k = 0; k < plan_.paths().size(); ++k) {
    const std::string& path = plan_.paths()[k];
    try {
      knobs_.push_back(scenario::Knob::compile(path, spec.base));
    } catch (const InputError& e) {
      const std::string where = k + 1 == plan_.paths().size() && !spec.seeds.empty() ? "seeds"
                                : spec.mode == SweepSpec::Mode::grid                 ? "grid." + path
                                : spec.mode == SweepSpec::Mode::list                 ? "list"
                                                                                     : "monte_carlo.parameters." + path;
      throw InputError(spec.file, where, std::string("cannot vary this path: ") + e.what());
    }
    varies_problem_ = varies_problem_ || knobs_.back().touches_problem();
    actuator_ = actuator_ || path.rfind("actuator.", 0) == 0;
  }
  actuator_ = actuator_ || spec.base.actuator.given;
  base_problem_ = scenario::build_problem(spec.base);
  if (spec.base.output_feedback()) {
    // Gain-independent: once for every run that shares the base problem.
    const scenario::Instance in = scenario::build_instance(spec.base, base_problem_);
    const std::vector<double> y0 = stability::initial_coordinates(base_problem_, in);
    base_bounds_ = stability::model_bounds(*base_problem_.model, *base_problem_.motion, y0.data());
  }
}

scenario::Scenario Sweep::with(const std::vector<Override>& values, const std::function<std::string(std::size_t)>& where) const {
  scenario::Scenario sc = spec_->base;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!values[k].set) continue;
    try {
      knobs_[k].apply(sc, values[k].value.value);
    } catch (const InputError& e) {
      const std::string& text = values[k].value.text;
      throw InputError(spec_->file, where(k),
                       "the value " + (text.empty() ? std::to_string(values[k].value.value.number) : text) +
                           " makes an invalid scenario: " + e.what());
    }
  }
  return sc;
}

void Sweep::check_values(const std::vector<Override>& values, const std::function<std::string(std::size_t)>& where,
                         const std::string& what) const {
  const scenario::Scenario sc = with(values, where);
  try {
    const scenario::Problem own = varies_problem_ ? scenario::build_problem(sc) : scenario::Problem{};
    scenario::build_instance(sc, varies_problem_ ? own : base_problem_);
  } catch (const InputError& e) {
    throw InputError(spec_->file, what, std::string("makes an invalid scenario: ") + e.what());
  }
}

void Sweep::validate() const {
  const std::vector<std::string>& paths = plan_.paths();
  auto alone = [&](std::size_t k, const SweepValue& v, const std::string& where) {
    std::vector<Override> one(paths.size());
    for (std::size_t j = 0; j < paths.size(); ++j) one[j] = {paths[j], {}, false};
    one[k] = {paths[k], v, true};
    check_values(
        one, [&](std::size_t) { return where; }, where);
  };
  switch (spec_->mode) {
    case SweepSpec::Mode::grid:
      for (std::size_t k = 0; k < spec_->grid.size(); ++k)
        for (std::size_t i = 0; i < spec_->grid[k].second.size(); ++i)
          alone(k, spec_->grid[k].second[i], "grid." + paths[k] + "[" + std::to_string(i) + "]");
      break;
    case SweepSpec::Mode::list:
      for (long p = 0; p < plan_.point_count(); ++p) {
        std::vector<Override> point = plan_.overrides(p * plan_.seed_count());
        if (!spec_->seeds.empty()) point.back().set = false;  // any seed is valid
        check_values(
            point, [&](std::size_t k) { return "list[" + std::to_string(p) + "]." + paths[k]; },
            "list[" + std::to_string(p) + "]");
      }
      break;
    case SweepSpec::Mode::monte_carlo:
      for (std::size_t k = 0; k < spec_->mc_parameters.size(); ++k) {
        const Distribution& d = spec_->mc_parameters[k].second;
        const std::string where = "monte_carlo.parameters." + paths[k];
        for (double x : d.kind == Distribution::Kind::normal ? std::vector<double>{d.a} : std::vector<double>{d.a, d.b})
          alone(k, {x, ""}, where);
      }
      break;
  }
}

SweepRow Sweep::run(long index) const {
  SweepRow row;
  row.index = index;
  row.values = plan_.overrides(index);
  row.output_feedback = spec_->base.output_feedback();
  scenario::Scenario sc;
  scenario::Problem own;
  scenario::Instance in;
  try {
    sc = with(row.values, [&](std::size_t k) { return plan_.source_key(index, k); });
    if (varies_problem_) own = scenario::build_problem(sc);
    in = scenario::build_instance(sc, varies_problem_ ? own : base_problem_);
  } catch (const InputError& e) {  // a combination of values that only fails together
    row.outcome = simulation::Outcome::invalid_input;
    row.status = std::string("invalid input: ") + e.what();
    return row;
  }
  const scenario::Problem& problem = varies_problem_ ? own : base_problem_;
  in.options.keep_rows = false;  // a sweep keeps no histories
  const simulation::RunResult r = scenario::run(problem, in);
  row.metrics = r.metrics;
  row.outcome = r.outcome;
  row.status = r.status;
  if (row.output_feedback) {
    stability::ModelBounds bounds;
    if (varies_problem_ || !base_bounds_) {
      const std::vector<double> y0 = stability::initial_coordinates(problem, in);
      bounds = stability::model_bounds(*problem.model, *problem.motion, y0.data());
    } else {
      bounds = *base_bounds_;
    }
    const stability::RhoMax v = stability::verdict(bounds, in.gains);
    if (v.exists) row.rho_max = v.rho;
    row.binding = stability::condition_name(v.binding);
    if (options_.check || options_.predict) {
      const stability::Analysis a = stability::analyse(sc, problem, in, {std::nullopt, true}, &bounds);
      if (options_.check && a.lin && a.lin->sampled) row.spectral_radius = a.lin->spectral_radius;
      if (options_.predict && a.prediction) row.predicted = a.prediction->end;
    }
  }
  return row;
}

std::vector<std::string> Sweep::columns() const {
  std::vector<std::string> c{"index"};
  for (const auto& p : plan_.paths()) c.push_back(p);
  for (const auto& m : simulation::metric_table(actuator_)) c.push_back(m.name);
  c.insert(c.end(), {"status", "rho_max", "binding"});
  if (options_.check) c.push_back("spectral_radius");
  if (options_.predict) c.insert(c.end(), {"predicted_chatter", "predicted_rms_pos", "predicted_rms_att", "predicted_rms_est"});
  return c;
}

}  // namespace ofc::campaign
