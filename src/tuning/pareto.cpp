#include "tuning/pareto.hpp"

#include <cmath>

#include "simulation/metric_table.hpp"

namespace ofc::tuning {

namespace {

/// Position of `name` in simulation::metric_table(), the order of Evaluation::metrics.
std::size_t metric_index(const std::string& name) { return *simulation::metric_index(name); }

}  // namespace

std::vector<double> front_weights(double lo, double hi, int K) {
  std::vector<double> w;
  for (int k = 0; k < K; ++k) w.push_back(K == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(k) / (K - 1)));
  return w;
}

std::optional<double> error_part(const TuneSpec& spec, const Evaluation& e) {
  double E = 0.0;
  for (const auto& [m, w] : spec.objective.weights) {
    if (m == "chatter" || w == 0.0) continue;
    const auto& v = e.metrics[metric_index(m)];
    if (!v) return std::nullopt;
    E += w * *v;
  }
  return E;
}

std::optional<double> chatter_of(const Evaluation& e) { return e.metrics[metric_index("chatter")]; }

std::vector<bool> non_dominated(const std::vector<std::pair<double, double>>& p) {
  std::vector<bool> on(p.size(), true);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size() && on[i]; ++j)
      if (j != i && p[j].first <= p[i].first && p[j].second <= p[i].second && (p[j].first < p[i].first || p[j].second < p[i].second))
        on[i] = false;
  return on;
}

std::deque<FrontPoint> tune_front(const TuneSpec& spec, const std::vector<double>& weights, const FrontOptions& options) {
  bool weighs_chatter = false;
  for (const auto& [m, w] : spec.objective.weights) weighs_chatter |= m == "chatter";
  if (!weighs_chatter)
    throw InputError(spec.file, "objective.weights.chatter", "a chatter weight: --pareto varies it to trace the error-vs-chatter front");
  std::deque<FrontPoint> front;  // a deque: each Objective points at its point's spec, which must not move
  for (std::size_t k = 0; k < weights.size(); ++k) {
    if (options.stop && options.stop->load()) break;
    if (options.on_point) options.on_point(k);
    FrontPoint& pt = front.emplace_back();
    pt.chatter_weight = weights[k];
    pt.spec = spec;
    for (auto& [m, w] : pt.spec.objective.weights)
      if (m == "chatter") w = weights[k];
    const Objective J(pt.spec, options.jobs);
    TunerOptions topt;
    topt.stop = options.stop;
    if (options.on_evaluation)
      topt.on_evaluation = [&, k](std::size_t i, const Evaluation& e, bool better) { options.on_evaluation(k, i, e, better); };
    pt.result = tune(J, topt);
    if (pt.result.best) pt.holdout = J.evaluate(pt.result.evaluations[*pt.result.best].p, spec.holdout_seeds);
    if (pt.result.interrupted) break;
  }
  return front;
}

}  // namespace ofc::tuning
