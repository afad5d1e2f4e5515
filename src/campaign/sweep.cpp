#include "campaign/sweep.hpp"

#include <algorithm>

#include "io/output_file.hpp"
#include "stability/analysis.hpp"

namespace ofc::campaign {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string text(const io::json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return io::format_double(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols{"rms_pos", "max_pos", "rms_att", "max_att", "final_pos", "final_att", "chatter"};
  return cols;
}

Sweep::Sweep(const io::SweepSpec& spec, SweepOptions options) : spec_(&spec), options_(options), plan_(spec) {
  has_position_ = io::has_position_coordinates(spec.base_document);
  base_ = io::parse_scenario(spec.base_document, spec.base_file, &robots_);
  warnings_ = base_.warnings;
  base_problem_ = simulation::build_problem(base_);
  if (!spec.seeds.empty() && std::count(plan_.paths().begin(), plan_.paths().end(), "sensor.seed") > 1)
    throw io::InputError(spec.file, "seeds", "not expected together with a varied sensor.seed");
  for (const auto& path : plan_.paths())
    varies_problem_ = varies_problem_ || starts_with(path, "system") || starts_with(path, "controller_model") ||
                      starts_with(path, "trajectory") || (starts_with(path, "initial") && base_.system.type == "manipulator");
  if (base_.controller.type == "output_feedback") {
    // Gain-independent: once for every run that shares the base problem.
    const simulation::Instance in = simulation::build_instance(base_, base_problem_);
    const std::vector<double> y0 = stability::initial_coordinates(base_problem_, in);
    base_bounds_ = stability::model_bounds(*base_problem_.model, *base_problem_.motion, y0.data());
  }
}

io::Scenario Sweep::scenario(long index) const {
  io::json doc = spec_->base_document;
  const std::vector<io::Override> ov = plan_.overrides(index);
  std::string described;
  for (std::size_t k = 0; k < ov.size(); ++k) {
    if (ov[k].value.is_null()) continue;
    io::apply_override(doc, ov[k].path, ov[k].value, has_position_, spec_->file, plan_.source_key(index, k));
    described += (described.empty() ? "" : ", ") + ov[k].path + " = " + ov[k].value.dump();
  }
  doc["name"] = base_.name + "__run" + std::to_string(index);
  try {
    return io::parse_scenario(doc, spec_->base_file, &robots_);
  } catch (const io::InputError& e) {
    // Name the varied value the scenario rejects when its path is the culprit, else all of them.
    for (std::size_t k = 0; k < ov.size(); ++k)
      if (starts_with(e.key_path(), ov[k].path.c_str()) || starts_with(ov[k].path, e.key_path().c_str()))
        throw io::InputError(spec_->file, plan_.source_key(index, k),
                             "the value " + ov[k].value.dump() + " makes an invalid scenario (run " + std::to_string(index) +
                                 "): " + e.what());
    throw io::InputError(spec_->file, "run " + std::to_string(index),
                         "the varied values (" + described + ") make an invalid scenario: " + e.what());
  }
}

void Sweep::validate() const {
  for (long i = 0; i < plan_.run_count(); ++i) {
    const io::Scenario sc = scenario(i);
    try {
      simulation::build_instance(sc, varies_problem_ ? simulation::build_problem(sc) : base_problem_);
    } catch (const io::InputError& e) {
      throw io::InputError(spec_->file, "run " + std::to_string(i), std::string("makes an invalid scenario: ") + e.what());
    }
  }
}

SweepRow Sweep::run(long index) const {
  SweepRow row;
  row.index = index;
  for (const auto& o : plan_.overrides(index)) row.values.push_back(o.value);
  const io::Scenario sc = scenario(index);
  const bool own = varies_problem_;
  const simulation::Problem problem = own ? simulation::build_problem(sc) : base_problem_;
  simulation::Instance in = simulation::build_instance(sc, problem);
  in.options.keep_rows = false;  // a sweep keeps no histories
  const simulation::RunResult r = simulation::run(problem, in);
  row.metrics = r.metrics;
  row.outcome = r.outcome;
  row.status = r.status;
  row.output_feedback = in.controller.output_feedback;
  if (row.output_feedback) {
    stability::ModelBounds bounds;
    if (own || !base_bounds_) {
      const std::vector<double> y0 = stability::initial_coordinates(problem, in);
      bounds = stability::model_bounds(*problem.model, *problem.motion, y0.data());
    } else {
      bounds = *base_bounds_;
    }
    const stability::RhoMax v = stability::verdict(bounds, in.gains);
    if (v.exists) row.rho_max = v.rho;
    row.binding = stability::condition_name(v.binding);
    if (options_.check) {
      const stability::Analysis a = stability::analyse(sc, problem, in, {std::nullopt, true}, &bounds);
      if (a.lin && a.lin->sampled) row.spectral_radius = a.lin->spectral_radius;
    }
  }
  return row;
}

std::vector<std::string> Sweep::columns() const {
  std::vector<std::string> c{"index"};
  for (const auto& p : plan_.paths()) c.push_back(p);
  for (const auto& m : metric_columns()) c.push_back(m);
  c.insert(c.end(), {"status", "rho_max", "binding"});
  if (options_.check) c.push_back("spectral_radius");
  return c;
}

std::vector<std::string> Sweep::fields(const SweepRow& r) const {
  std::vector<std::string> f{std::to_string(r.index)};
  for (const auto& v : r.values) f.push_back(text(v));
  const auto& m = r.metrics;
  auto num = [](double x) { return io::format_double(x); };
  const bool pos = m.has_position;
  for (const double* x : {&m.rms_pos, &m.max_pos})
    f.push_back(pos ? num(*x) : "");
  f.push_back(num(m.rms_att));
  f.push_back(num(m.max_att));
  f.push_back(pos ? num(m.final_pos) : "");
  f.push_back(num(m.final_att));
  f.push_back(num(m.chatter));
  f.push_back(r.status);
  f.push_back(r.rho_max ? num(*r.rho_max) : "");
  f.push_back(r.output_feedback ? r.binding : "");
  if (options_.check) f.push_back(r.spectral_radius ? num(*r.spectral_radius) : "");
  return f;
}

}  // namespace ofc::campaign
