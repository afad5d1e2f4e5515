#include "design/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "campaign/ordered_pool.hpp"
#include "design/linear_requirements.hpp"
#include "io/number_text.hpp"
#include "scenario/assembly.hpp"
#include "scenario/input_error.hpp"
#include "simulation/metric_table.hpp"
#include "stability/linearisation.hpp"

namespace ofc::design {

namespace {

constexpr double kFailureG = 1e3;  // worst_g of a candidate with failed runs: 1e3 + their count

/// Streams a run's rows and keeps, per window start, rms and max of ||x~_d|| and ||eps~_d|| over
/// t >= after (columns t, ed_1..ed_n (position), ed_n+1..ed_p (attitude), as csv_columns).
class WindowSink : public simulation::RowSink {
 public:
  WindowSink(int n, int p, std::vector<std::optional<double>> after) : n_(n), p_(p), after_(std::move(after)) {
    sums_.assign(after_.size(), Sums{});
  }
  void row(const double* v, std::size_t) override {
    double pos2 = 0.0, att2 = 0.0;
    for (int j = 0; j < n_; ++j) pos2 += v[1 + j] * v[1 + j];
    for (int j = n_; j < p_; ++j) att2 += v[1 + j] * v[1 + j];
    for (std::size_t k = 0; k < after_.size(); ++k) {
      if (!after_[k] || v[0] < *after_[k] - 1e-12) continue;
      Sums& s = sums_[k];
      s.pos2 += pos2;
      s.att2 += att2;
      s.max_pos = std::max(s.max_pos, std::sqrt(pos2));
      s.max_att = std::max(s.max_att, std::sqrt(att2));
      ++s.rows;
    }
  }
  std::vector<std::optional<WindowMetrics>> result() const {
    std::vector<std::optional<WindowMetrics>> out(after_.size());
    for (std::size_t k = 0; k < after_.size(); ++k) {
      if (!after_[k]) continue;
      const Sums& s = sums_[k];
      WindowMetrics w;
      w.rows = s.rows;
      if (s.rows > 0) {
        w.rms_pos = std::sqrt(s.pos2 / static_cast<double>(s.rows));
        w.rms_att = std::sqrt(s.att2 / static_cast<double>(s.rows));
        w.max_pos = s.max_pos;
        w.max_att = s.max_att;
      }
      out[k] = w;
    }
    return out;
  }

 private:
  struct Sums {
    double pos2 = 0.0, att2 = 0.0, max_pos = 0.0, max_att = 0.0;
    long rows = 0;
  };
  int n_, p_;
  std::vector<std::optional<double>> after_;
  std::vector<Sums> sums_;
};

/// The value of `metric` in a run (over the window when the requirement has one).
std::optional<double> metric_value(const Requirement& r, const RunOutcome& run, std::size_t index) {
  if (r.after) {
    const std::optional<WindowMetrics>& w = run.windows[index];
    if (!w || w->rows == 0) return std::nullopt;
    if (r.metric == "rms_pos") return w->rms_pos;
    if (r.metric == "max_pos") return w->max_pos;
    if (r.metric == "rms_att") return w->rms_att;
    return w->max_att;
  }
  const std::optional<std::size_t> k = simulation::metric_index(r.metric, true);
  if (!k) return std::nullopt;
  const simulation::MetricInfo& info = simulation::metric_table(true)[*k];
  if (info.actuator_only() && !run.metrics.has_actuator) return std::nullopt;
  return info.value(run.metrics);
}

std::string short_number(double x) { return io::significant(x, 4); }

}  // namespace

const char* name(RequirementKind kind) {
  switch (kind) {
    case RequirementKind::tracking:
      return "tracking";
    case RequirementKind::torque_limit:
      return "torque_limit";
    case RequirementKind::delay:
      return "delay";
    case RequirementKind::delay_margin:
      return "delay_margin";
    case RequirementKind::disk_margin:
      return "disk_margin";
    case RequirementKind::model_error:
      return "model_error";
    case RequirementKind::chatter:
      return "chatter";
    case RequirementKind::certificate:
      return "certificate";
  }
  return "?";
}

scenario::Scenario with_run_requirements(const DesignSpec& spec) {
  scenario::Scenario sc = spec.base;
  for (const Requirement& r : spec.requirements) {
    if (r.kind == RequirementKind::torque_limit) {
      const scenario::Knob limit = scenario::Knob::compile("actuator.limit", sc);
      try {
        limit.apply(sc, r.limit.size() == 1 ? scenario::KnobValue(r.limit[0]) : scenario::KnobValue::of_numbers(r.limit));
      } catch (const InputError& e) {
        throw InputError(spec.file, r.key + ".limit", e.what());
      }
    } else if (r.kind == RequirementKind::delay) {
      scenario::Knob::compile("actuator.delay", sc).apply(sc, r.delay);
    }
  }
  return sc;
}

Evaluator::Evaluator(const DesignSpec& spec) : spec_(&spec) {
  const scenario::Scenario base = with_run_requirements(spec);
  for (const auto& p : spec.parameters) {
    std::vector<std::string> paths{p.path};
    paths.insert(paths.end(), p.tie.begin(), p.tie.end());
    knobs_.emplace_back();
    for (const auto& path : paths) {
      try {
        knobs_.back().push_back(scenario::Knob::compile(path, base));
      } catch (const InputError& e) {
        throw InputError(spec.file, "parameters." + p.path, std::string("cannot design this path: ") + e.what());
      }
    }
  }
  corners_.push_back({"nominal", 1.0, base});
  for (const Requirement& r : spec.requirements) {
    if (r.kind != RequirementKind::model_error) continue;
    const scenario::Knob scale = scenario::Knob::model_scale(base);
    for (double f : {r.scale_low, r.scale_high}) {
      if (f == 1.0) continue;
      Corner c{"model x" + short_number(f), f, base};
      scale.apply(c.scenario, f);
      corners_.push_back(std::move(c));
    }
  }
  for (const Requirement& r : spec.requirements) windows_ = windows_ || (r.kind == RequirementKind::tracking && r.after);
  for (const Requirement& r : spec.requirements) {
    if (r.kind != RequirementKind::certificate || !r.certificate_block) continue;
    const systems::Layout L = scenario::build_problem(base).plant->layout();
    if ((*r.certificate_block == CertificateBlock::attitude && L.l == 0) ||
        (*r.certificate_block == CertificateBlock::estimate && !base.output_feedback()))
      throw InputError(spec.file, r.key + ".coordinates",
                       *r.certificate_block == CertificateBlock::attitude
                           ? "position or estimate: the base scenario has no attitude coordinates"
                           : "position or attitude: the base scenario's controller has no observer (no estimate error)");
  }
}

scenario::Scenario Evaluator::corner_with(std::size_t k, const std::vector<double>& p) const {
  scenario::Scenario sc = corners_[k].scenario;
  for (std::size_t i = 0; i < knobs_.size(); ++i)
    for (const scenario::Knob& knob : knobs_[i]) knob.apply(sc, p[i]);
  return sc;
}

scenario::Scenario Evaluator::designed_scenario(const std::vector<double>& p) const { return corner_with(0, p); }

CandidateResult Evaluator::evaluate(const std::vector<double>& p, const std::vector<std::uint64_t>& seeds,
                                    const EvaluationOptions& options) const {
  const DesignSpec& spec = *spec_;
  CandidateResult out;
  out.p = p;
  const std::size_t nc = corners_.size(), ns = seeds.size();
  out.runs.resize(nc * ns);

  // Per corner: the problem (the corners differ in the controller model) and the instance.
  std::vector<scenario::Problem> problems(nc);
  std::vector<scenario::Instance> instances(nc);
  std::string invalid;
  for (std::size_t c = 0; c < nc && invalid.empty(); ++c) {
    try {
      const scenario::Scenario sc = corner_with(c, p);
      problems[c] = scenario::build_problem(sc);
      instances[c] = scenario::build_instance(sc, problems[c]);
      instances[c].options.keep_rows = false;
      instances[c].options.integrator.rtol *= options.tolerance_factor;
      instances[c].options.integrator.atol *= options.tolerance_factor;
    } catch (const InputError& e) {
      invalid = std::string("invalid input: ") + e.what();  // a candidate the bounds allow can still be refused
    }
  }
  std::vector<std::optional<double>> after(spec.requirements.size());
  for (std::size_t k = 0; k < spec.requirements.size(); ++k)
    if (spec.requirements[k].kind == RequirementKind::tracking) after[k] = spec.requirements[k].after;

  if (!invalid.empty()) {
    for (std::size_t k = 0; k < out.runs.size(); ++k) {
      out.runs[k].corner = k / ns;
      out.runs[k].seed = seeds[k % ns];
      out.runs[k].status = invalid;
      out.runs[k].windows.resize(spec.requirements.size());
    }
  } else {
    static const std::atomic<bool> never{false};  // a candidate always completes; the search stops between them
    const std::function<RunOutcome(long)> work = [&](long k) {
      const std::size_t c = static_cast<std::size_t>(k) / ns;
      scenario::Instance mine = instances[c];
      mine.seed = seeds[static_cast<std::size_t>(k) % ns];
      RunOutcome r;
      r.corner = c;
      r.seed = mine.seed;
      const systems::Layout L = problems[c].plant->layout();
      WindowSink sink(L.n, L.p(), after);
      const simulation::RunResult run = scenario::run(problems[c], mine, windows_ ? &sink : nullptr);
      r.metrics = run.metrics;
      r.ok = run.ok();
      r.status = run.status;
      r.windows = windows_ ? sink.result() : std::vector<std::optional<WindowMetrics>>(after.size());
      return r;
    };
    const std::function<void(long, RunOutcome&)> emit = [&](long k, RunOutcome& r) {
      out.runs[static_cast<std::size_t>(k)] = std::move(r);
    };
    campaign::ordered_parallel<RunOutcome>(static_cast<long>(out.runs.size()), std::max(1, options.jobs), never, work, emit);
  }
  for (const RunOutcome& r : out.runs) out.failed += !r.ok;

  // The linearised delay margin of every corner, when a requirement asks for it.
  std::optional<double> delay_margin;
  std::string delay_method;
  for (const Requirement& r : spec.requirements) {
    if (r.kind != RequirementKind::delay_margin || !invalid.empty() || delay_method.size()) continue;
    for (std::size_t c = 0; c < nc; ++c) {
      scenario::Scenario sc = corner_with(c, p);
      if (!sc.actuator.given) scenario::Knob::compile("actuator.delay", sc).apply(sc, 0.0);  // a block with no effect
      std::optional<double> m;
      try {
        scenario::Setup setup = scenario::build_setup(sc);
        const stability::Linearisation lin = stability::linearise(setup);
        if (!lin.stable_without_delay || lin.spectral_radius >= 1.0) {
          m = 0.0;
        } else {
          m = (lin.delay_limit ? *lin.delay_limit : lin.delay_limit_bound) - lin.delay;
          if (!lin.delay_limit) delay_method = "linearised, at least (stable over the whole grid searched)";
        }
      } catch (const std::exception&) {
        m = 0.0;  // no equilibrium or a failed integration: no margin can be claimed
      }
      delay_margin = delay_margin ? std::min(*delay_margin, *m) : *m;
    }
    if (delay_method.empty()) delay_method = "linearised sampled loop, exact (spectral radius 1)";
  }

  // disk_margin and certificate: ofc loop's and ofc certify's analyses of every corner, the worst.
  std::vector<LinearValue> linear(spec.requirements.size());
  for (std::size_t k = 0; k < spec.requirements.size() && invalid.empty(); ++k) {
    const Requirement& r = spec.requirements[k];
    if (r.kind != RequirementKind::disk_margin && r.kind != RequirementKind::certificate) continue;
    for (std::size_t c = 0; c < nc; ++c) {
      const scenario::Scenario sc = corner_with(c, p);
      LinearValue v = r.kind == RequirementKind::disk_margin ? disk_margin_value(r, sc) : certificate_value(r, sc);
      if (!v.reason.empty()) v.reason = corners_[c].label + ": " + v.reason;
      const bool worse = !v.value || (c == 0) ||
                         (linear[k].value &&
                          (r.kind == RequirementKind::disk_margin ? *v.value < *linear[k].value : *v.value > *linear[k].value));
      if (worse) linear[k] = v;
      if (!linear[k].value) break;  // no number at one corner: none for the requirement
    }
  }

  // Each requirement's worst value over the runs.
  out.values.resize(spec.requirements.size());
  for (std::size_t k = 0; k < spec.requirements.size(); ++k) {
    const Requirement& r = spec.requirements[k];
    RequirementValue& v = out.values[k];
    auto worst_over_runs = [&](const std::function<std::optional<double>(const RunOutcome&)>& f) {
      std::optional<double> w;
      for (const RunOutcome& run : out.runs) {
        if (!run.ok) continue;
        const std::optional<double> x = f(run);
        if (x) w = w ? std::max(*w, *x) : *x;
      }
      return w;
    };
    const std::string over = std::to_string(out.runs.size()) + " runs (" + std::to_string(nc) + " model corner" +
                             (nc > 1 ? "s" : "") + " x " + std::to_string(ns) + " seeds)";
    switch (r.kind) {
      case RequirementKind::tracking:
        v.value = worst_over_runs([&](const RunOutcome& run) { return metric_value(r, run, k); });
        v.bound = r.max;
        v.method = "simulated, worst of " + over;
        break;
      case RequirementKind::chatter:
        v.value = worst_over_runs([](const RunOutcome& run) { return std::optional<double>(run.metrics.chatter); });
        v.bound = r.max;
        v.method = "simulated, worst of " + over;
        break;
      case RequirementKind::torque_limit:
        v.value = worst_over_runs([](const RunOutcome& run) { return std::optional<double>(run.metrics.saturated); });
        v.bound = r.saturated_max;
        v.method = "saturated fraction, worst of " + over;
        break;
      case RequirementKind::delay:
      case RequirementKind::model_error:
        // Conditions of every run: met when every run under them ends ok.
        v.value = static_cast<double>(out.failed);
        v.bound = 0.0;
        v.method = r.kind == RequirementKind::delay ? "applied to every run; failed runs" : "corners and nominal; failed runs";
        break;
      case RequirementKind::delay_margin:
        v.value = delay_margin;
        v.bound = r.min;
        v.method = delay_method;
        break;
      case RequirementKind::disk_margin:
      case RequirementKind::certificate:
        v.value = linear[k].value;
        v.bound = r.kind == RequirementKind::disk_margin ? r.min_alpha : (r.certificate_block ? r.max : 1.0);
        v.method = linear_method(r, nc, corners_[0].scenario.actuator.given && !corners_[0].scenario.actuator.limit.empty());
        if (!linear[k].reason.empty()) v.method += " (" + linear[k].reason + ")";
        break;
    }
    const bool lower = r.kind == RequirementKind::delay_margin || r.kind == RequirementKind::disk_margin;
    const bool count = r.kind == RequirementKind::delay || r.kind == RequirementKind::model_error;
    if (!v.value) {
      v.g = kFailureG;
    } else if (count) {
      v.g = *v.value;  // 0 failed runs: g = 0
    } else if (lower) {
      v.g = *v.value > 0 ? v.bound / *v.value : kFailureG;
    } else {
      v.g = v.bound > 0 ? *v.value / v.bound : (*v.value > 0 ? kFailureG : 0.0);
    }
    v.pass = v.value.has_value() && v.g <= 1.0 && out.failed == 0 && (!count || *v.value == 0.0);
    if (r.kind == RequirementKind::certificate && !r.certificate_block) v.pass = v.pass && v.g < 1.0;  // radius < 1 strictly
  }
  out.worst_g = 0.0;
  for (const RequirementValue& v : out.values) out.worst_g = std::max(out.worst_g, v.g);
  if (out.failed > 0) out.worst_g = std::max(out.worst_g, kFailureG + static_cast<double>(out.failed));
  out.pass = out.failed == 0;
  for (const RequirementValue& v : out.values) out.pass = out.pass && v.pass;
  return out;
}

}  // namespace ofc::design
