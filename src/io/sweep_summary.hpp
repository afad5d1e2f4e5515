#pragma once
/// The summary of a sweep: one row per parameter set (the runs that differ only in their
/// seed), with the number of runs and of failed ones, and for each metric of
/// simulation/metric_table.hpp its mean, 95th percentile (nearest rank: the ceil(0.95 n)-th
/// smallest) and maximum over that set's runs (simulation::aggregate). It reads the sweep CSV
/// fields, so `merge` summarises the files of shards exactly as `sweep` does its own.
/// Failed runs count in `failed` and their metrics (up to the failure) are left out.
#include <functional>
#include <string>
#include <vector>

namespace ofc::io {

class SummaryBuilder {
 public:
  using Emit = std::function<void(const std::vector<std::string>& row)>;
  /// `columns`: the sweep CSV's; `seeds_per_point`: runs per parameter set. With `emit`, each
  /// summary row is handed over as soon as its parameter set is complete (memory stays
  /// constant however long the sweep); without it, finish() returns them all.
  SummaryBuilder(const std::vector<std::string>& columns, long seeds_per_point, Emit emit = nullptr);
  /// One sweep row's fields, rows in index order.
  void add(const std::vector<std::string>& fields);
  std::vector<std::string> columns() const;
  /// The summary rows (after the last add).
  std::vector<std::vector<std::string>> finish();

 private:
  void close_group();

  std::vector<std::string> in_columns_;
  long per_point_;
  std::vector<std::size_t> varied_;   ///< sweep columns of the varied values (sensor.seed excluded)
  std::vector<std::size_t> metrics_;  ///< sweep columns of the metrics
  std::size_t status_ = 0;
  long group_ = -1;
  std::vector<std::string> group_values_;
  long runs_ = 0, failed_ = 0;
  std::vector<std::vector<double>> values_;  ///< per metric, this group's ok runs
  std::vector<std::vector<std::string>> rows_;
  Emit emit_;
};

/// Writes the summary of the complete sweep file `csv` to `out` (atomically, streamed: memory
/// stays constant): a first line `# ofc VERSION sweep summary FINGERPRINT runs M per_point S`,
/// the header and one row per parameter set.
void write_sweep_summary(const std::string& csv, const std::string& out, long seeds_per_point);

}  // namespace ofc::io
