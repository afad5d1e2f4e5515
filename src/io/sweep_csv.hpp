#pragma once
/// The sweep CSV (one row per run, in run-index order) and its in-progress journal.
///
/// File layout: a first line `# ofc VERSION sweep FINGERPRINT runs M per_point S` (shards add
/// ` shard K/N`; a build from a git checkout ends it with ` git REVISION`), then the header row, then one row per run. While a
/// sweep runs, its rows stream into FILE.partial (flushed row by row); only a complete sweep is renamed to FILE, so FILE is
/// either the previous file or the complete new one. A partial file whose last line was cut by a kill is resumed from its last
/// complete row. The fingerprint says which sweep (sweep and base documents) a file is of: resume and merge refuse a file of
/// another sweep. The revision is provenance only: a file started by another build of the same VERSION resumes and merges (and
/// keeps the first line, so the revision that started it), another VERSION does not.
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "campaign/sweep.hpp"

namespace ofc::io {

struct SweepFileHeader {
  std::string version;
  std::string revision;  ///< git revision of the ofc that wrote the first line; empty: none
  std::string fingerprint;
  long runs = 0;
  long per_point = 1;         ///< runs per parameter set (the seeds)
  int shard = 0, shards = 0;  ///< 1-based K of N; 0: the whole sweep
  std::vector<std::string> columns;
  std::string first_line() const;
  /// first_line() without the revision: what resume compares.
  std::string identity_line() const;
  std::string header_row() const;
};

/// The CSV fields of a sweep row, in campaign::Sweep::columns() order: the varied values as the
/// sweep file wrote them (a Monte Carlo draw as its shortest round-trip text), the metrics (empty
/// where the system has no such part), status, rho_max, binding [, spectral_radius]; with
/// `actuator` (campaign::Sweep::has_actuator) the metrics include saturated and chatter_applied.
std::vector<std::string> sweep_row_fields(const campaign::SweepRow& row, const campaign::SweepOptions& options,
                                          bool actuator = false);

/// Joins fields into one CSV line (with '\n'); a field with a comma, a quote or a newline is
/// quoted, quotes doubled (RFC 4180).
std::string csv_line(const std::vector<std::string>& fields);
/// Splits one CSV line (without its '\n') into fields (RFC 4180 quoting).
std::vector<std::string> split_csv_line(const std::string& line);

/// The runs a shard owns: index i with i % N == K - 1 (round robin, so that a grid over a costly
/// parameter spreads evenly), all runs for shards = 0.
long shard_run_count(long runs, int shard, int shards);
long shard_run_index(long k, int shard, int shards);  ///< the k-th run of the shard

class SweepJournal {
 public:
  /// Opens `final_path`.partial. With `resume`, keeps the complete rows of an existing partial
  /// file whose first two lines match `header` (and refuses one of another sweep: InputError);
  /// otherwise starts it afresh.
  SweepJournal(const std::string& final_path, const SweepFileHeader& header, bool resume);
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  long kept() const { return kept_; }  ///< rows already there (resume)
  const std::string& partial_path() const { return partial_; }
  /// Appends one row (a csv_line) and flushes it to the file.
  void append(const std::string& line);
  /// Flushes, syncs and renames the partial file to the final name (atomic).
  void commit();

 private:
  std::string final_, partial_;
  std::FILE* f_ = nullptr;
  long kept_ = 0;
};

/// True when `path` is a complete sweep file of `header` (same first two lines, all rows).
bool sweep_file_complete(const std::string& path, const SweepFileHeader& header);

/// Reads a sweep file: its header and each row's fields in order. Throws InputError naming the
/// file for anything that is not a sweep file.
SweepFileHeader read_sweep_file(const std::string& path,
                                const std::function<void(const std::vector<std::string>& fields, const std::string& line)>& row);

/// Joins the shard files of one sweep into exactly the file one process writes. Refuses (with
/// InputError naming the file) shards of different sweeps, different shard counts, a shard given
/// twice or missing, and rows outside a shard's slice or missing from it.
SweepFileHeader merge_sweep_shards(const std::vector<std::string>& shards, const std::string& out);

}  // namespace ofc::io
