#include "io/sweep_summary.hpp"

#include <algorithm>
#include <cmath>

#include "io/output_file.hpp"
#include "io/sweep_csv.hpp"
#include "simulation/metric_table.hpp"

namespace ofc::io {

SummaryBuilder::SummaryBuilder(const std::vector<std::string>& columns, long seeds_per_point, Emit emit)
    : in_columns_(columns), per_point_(std::max(1L, seeds_per_point)), emit_(std::move(emit)) {
  for (std::size_t j = 1; j < columns.size(); ++j) {
    if (simulation::metric_index(columns[j], true)) metrics_.push_back(j);
    else if (columns[j] == "status") {
      status_ = j;
      break;
    } else if (columns[j] != "sensor.seed" || per_point_ == 1)
      varied_.push_back(j);
  }
  values_.resize(metrics_.size());
}

std::vector<std::string> SummaryBuilder::columns() const {
  std::vector<std::string> c{"point"};
  for (std::size_t j : varied_) c.push_back(in_columns_[j]);
  c.insert(c.end(), {"runs", "failed"});
  for (std::size_t j : metrics_)
    for (const char* s : {"_mean", "_p95", "_max"}) c.push_back(in_columns_[j] + s);
  return c;
}

void SummaryBuilder::add(const std::vector<std::string>& f) {
  const long point = std::stol(f[0]) / per_point_;
  if (point != group_) {
    close_group();
    group_ = point;
    group_values_.clear();
    for (std::size_t j : varied_) group_values_.push_back(f[j]);
  }
  ++runs_;
  if (f[status_] != "ok") {
    ++failed_;
    return;
  }
  for (std::size_t k = 0; k < metrics_.size(); ++k)
    if (!f[metrics_[k]].empty()) values_[k].push_back(std::stod(f[metrics_[k]]));
}

void SummaryBuilder::close_group() {
  if (group_ < 0) return;
  std::vector<std::string> row{std::to_string(group_)};
  row.insert(row.end(), group_values_.begin(), group_values_.end());
  row.push_back(std::to_string(runs_));
  row.push_back(std::to_string(failed_));
  for (auto& v : values_) {
    if (v.empty()) {
      row.insert(row.end(), 3, "");
      continue;
    }
    for (const auto how : {simulation::Aggregate::mean, simulation::Aggregate::p95, simulation::Aggregate::max})
      row.push_back(format_double(simulation::aggregate(v, how)));
    v.clear();
  }
  runs_ = failed_ = 0;
  if (emit_) emit_(row);
  else
    rows_.push_back(std::move(row));
}

std::vector<std::vector<std::string>> SummaryBuilder::finish() {
  close_group();
  group_ = -1;
  return std::move(rows_);
}

void write_sweep_summary(const std::string& csv, const std::string& out, long seeds_per_point) {
  const SweepFileHeader h = read_sweep_file(csv, [](const std::vector<std::string>&, const std::string&) {});
  // Streamed: each parameter set's row is written when its last seed has been read.
  write_atomically(out, [&](std::ostream& o) {
    SummaryBuilder builder(h.columns, seeds_per_point, [&](const std::vector<std::string>& r) { o << csv_line(r); });
    o << "# ofc " << h.version << " sweep summary " << h.fingerprint << " runs " << h.runs << " per_point " << seeds_per_point
      << "\n"
      << csv_line(builder.columns());
    read_sweep_file(csv, [&](const std::vector<std::string>& f, const std::string&) { builder.add(f); });
    builder.finish();
  });
}

}  // namespace ofc::io
