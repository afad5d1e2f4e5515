#include "simulation/metric_table.hpp"

#include <algorithm>
#include <cmath>

namespace ofc::simulation {

const std::vector<MetricInfo>& metric_table() {
  static const std::vector<MetricInfo> table{
      {"rms_pos", "m", MetricPart::position, "RMS over logged instants of ||x~_d||", [](const Metrics& m) { return m.rms_pos; }},
      {"max_pos", "m", MetricPart::position, "maximum of ||x~_d||", [](const Metrics& m) { return m.max_pos; }},
      {"rms_att", "1", MetricPart::attitude, "RMS of the stacked eps~_d (sin of half the attitude error)",
       [](const Metrics& m) { return m.rms_att; }},
      {"max_att", "1", MetricPart::attitude, "maximum of ||eps~_d||", [](const Metrics& m) { return m.max_att; }},
      {"final_pos", "m", MetricPart::position, "||x~_d|| at the last logged instant",
       [](const Metrics& m) { return m.final_pos; }},
      {"final_att", "1", MetricPart::attitude, "||eps~_d|| at the last logged instant",
       [](const Metrics& m) { return m.final_att; }},
      {"chatter", "N m (N)", MetricPart::command, "sqrt of the mean of ||c_k - c_k-1||^2 over successive command samples",
       [](const Metrics& m) { return m.chatter; }},
  };
  return table;
}

const std::vector<MetricInfo>& metric_table(bool with_actuator) {
  static const std::vector<MetricInfo> table = [] {
    std::vector<MetricInfo> t = metric_table();
    t.push_back({"saturated", "1", MetricPart::actuator,
                 "fraction of control samples whose command the actuator clamped (limit or rate limit) in any channel",
                 [](const Metrics& m) { return m.saturated; }});
    t.push_back({"chatter_applied", "N m (N)", MetricPart::actuator,
                 "`chatter` of the applied commands c_0, c_1, .. in the order they act",
                 [](const Metrics& m) { return m.chatter_applied; }});
    return t;
  }();
  return with_actuator ? table : metric_table();
}

std::optional<std::size_t> metric_index(const std::string& name, bool with_actuator) {
  const auto& t = metric_table(with_actuator);
  for (std::size_t k = 0; k < t.size(); ++k)
    if (name == t[k].name) return k;
  return std::nullopt;
}

double aggregate(std::vector<double> v, Aggregate how) {
  std::sort(v.begin(), v.end());
  if (how == Aggregate::max) return v.back();
  if (how == Aggregate::p95) {
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
    return v[std::max<std::size_t>(rank, 1) - 1];
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace ofc::simulation
