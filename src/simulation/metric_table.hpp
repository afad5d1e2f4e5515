#pragma once
/// The one table of run metrics (docs/reference/outputs.md): the columns of the sweep CSV and of
/// its summary, the metrics a tuning objective may weigh, and their units, in one order; and the
/// one aggregate over seeds (mean, p95, max) that the summary and the objective share.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "simulation/metrics.hpp"

namespace ofc::simulation {

/// Which part of the loop a metric measures.
enum class MetricPart { position, attitude, command, actuator };

struct MetricInfo {
  const char* name;  ///< column and objective key
  const char* unit;  ///< of the value
  MetricPart part;
  const char* meaning;
  double (*value)(const Metrics&);
  /// Position metrics exist only for systems with position coordinates (n > 0).
  bool position_only() const { return part == MetricPart::position; }
  /// Actuator metrics exist only for runs with an `actuator` block.
  bool actuator_only() const { return part == MetricPart::actuator; }
};

/// rms_pos, max_pos, rms_att, max_att, final_pos, final_att, chatter.
const std::vector<MetricInfo>& metric_table();
/// The table with the actuator rows (saturated, chatter_applied) after the others when
/// `with_actuator` (a scenario or campaign with an `actuator` block); metric_table() otherwise.
const std::vector<MetricInfo>& metric_table(bool with_actuator);
/// The index of `name` in metric_table(with_actuator), or nullopt.
std::optional<std::size_t> metric_index(const std::string& name, bool with_actuator = false);

/// How the runs of one parameter set (its seeds) reduce to one number; every metric of the
/// table aggregates by any of them.
enum class Aggregate { mean, p95, max };
/// mean; p95 = the ceil(0.95 N)-th smallest (nearest rank); max. `v` non-empty.
double aggregate(std::vector<double> v, Aggregate how);

}  // namespace ofc::simulation
