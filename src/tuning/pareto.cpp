#include "tuning/pareto.hpp"

#include <algorithm>
#include <cmath>

#include "simulation/metric_table.hpp"

namespace ofc::tuning {

namespace {

/// Position of `name` in simulation::metric_table(true), the order of Evaluation::metrics (the
/// actuator's metrics come last, present only with an actuator).
std::size_t metric_index(const std::string& name) { return *simulation::metric_index(name, true); }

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
      if (j != i && p[j].first <= p[i].first && p[j].second <= p[i].second &&
          (p[j].first < p[i].first || p[j].second < p[i].second))
        on[i] = false;
  return on;
}

std::deque<FrontPoint> tune_front(const TuneSpec& spec, const std::vector<double>& weights, const FrontOptions& options) {
  bool weighs_chatter = false;
  for (const auto& [m, w] : spec.objective.weights) weighs_chatter |= m == "chatter";
  if (!weighs_chatter)
    throw InputError(spec.file, "objective.weights.chatter",
                     "a chatter weight: --pareto varies it to trace the error-vs-chatter front");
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

FrontAnalysis analyse_front(const TuneSpec& spec, const Evaluation& base_search, const Evaluation& base_holdout,
                            const std::deque<FrontPoint>& front) {
  FrontAnalysis a;
  a.rows.push_back({"base", 0.0, spec.base_values, base_search, base_holdout, 0, 0, 0, false});
  for (std::size_t k = 0; k < front.size(); ++k) {
    const FrontPoint& pt = front[k];
    if (!pt.result.best) {
      a.without_feasible.push_back(k);
      continue;
    }
    const Evaluation& best = pt.result.evaluations[*pt.result.best];
    a.rows.push_back({std::to_string(k), pt.chatter_weight, best.p, best, *pt.holdout,
                      static_cast<long>(pt.result.evaluations.size()), 0, 0, false});
  }
  // Front membership on the held-out seeds, the base included.
  std::vector<std::pair<double, double>> pts;
  for (FrontRow& r : a.rows) {
    const auto E = error_part(spec, r.holdout), c = chatter_of(r.holdout);
    r.E = E ? *E : HUGE_VAL;
    r.chatter = c ? *c : HUGE_VAL;
    pts.emplace_back(r.E, r.chatter);
  }
  const std::vector<bool> on = non_dominated(pts);
  for (std::size_t i = 0; i < a.rows.size(); ++i) a.rows[i].on_front = on[i];
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].first <= pts[0].first && pts[i].second <= pts[0].second && pts[i] != pts[0])
      a.dominating_base.push_back(a.rows[i].label);
  // The tuned points' own front, sorted by E, read at the base's E.
  const std::vector<std::pair<double, double>> tuned(pts.begin() + 1, pts.end());
  const std::vector<bool> tuned_on = non_dominated(tuned);
  std::vector<std::pair<double, double>> tuned_front;
  for (std::size_t i = 0; i < tuned.size(); ++i)
    if (tuned_on[i]) tuned_front.push_back(tuned[i]);
  std::sort(tuned_front.begin(), tuned_front.end());
  for (std::size_t i = 1; i < tuned_front.size(); ++i) {
    const auto [E0, c0] = tuned_front[i - 1];
    const auto [E1, c1] = tuned_front[i];
    if (E0 <= pts[0].first && pts[0].first <= E1 && E1 > E0) {
      a.chatter_at_base_error = c0 + (c1 - c0) * (pts[0].first - E0) / (E1 - E0);
      break;
    }
  }
  return a;
}

}  // namespace ofc::tuning
