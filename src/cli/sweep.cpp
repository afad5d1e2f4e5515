// `ofc sweep`: every run of a sweep file on all cores (or one shard of them), rows streamed in
// run-index order into FILE.partial and renamed to FILE when complete, plus a summary per
// parameter set; `--resume` continues an interrupted sweep. `ofc merge` joins shards.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "campaign/ordered_pool.hpp"
#include "campaign/sweep.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/version.hpp"
#include "io/output_file.hpp"
#include "io/sweep_csv.hpp"
#include "io/sweep_file.hpp"
#include "io/sweep_summary.hpp"

namespace ofc::cli {

void add_sweep(CLI::App& app, SweepOptions& opt) {
  auto* sub = app.add_subcommand(
      "sweep", "Run every point of a sweep file (grid, list or Monte Carlo, times seeds) (docs/reference/sweep.md)");
  sub->add_option("sweep", opt.sweep, "Sweep JSON file")->required();
  sub->add_option("--csv", opt.csv, "One row per run (default: results/<name>.csv, shards results/<name>.shardKofN.csv)");
  sub->add_option("--summary", opt.summary, "Per parameter set over its seeds: mean, p95, max (default: <csv stem>.summary.csv)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_option("--shard", opt.shard,
                  "Run only the K-th of N round-robin slices, K in 1..N (for a cluster; join with ofc merge)");
  sub->add_flag("--resume", opt.resume, "Continue an interrupted sweep: run only the rows missing from FILE.partial");
  sub->add_flag("--check", opt.check, "Also linearise each run (sampled spectral radius column; costly)");
  sub->add_flag("--predict", opt.predict,
                "Also predict each run's noise response at the end of the motion (predicted_chatter, predicted_rms_* columns; "
                "one linearisation per run, docs/reference/sweep.md)");
  sub->add_flag("-q,--quiet", opt.quiet, "No progress line and no summary line");
}

void add_merge(CLI::App& app, MergeOptions& opt) {
  auto* sub = app.add_subcommand("merge", "Join the shard files of one sweep into the file one process writes");
  sub->add_option("shards", opt.shards, "Shard CSV files (ofc sweep --shard K/N)")->required();
  sub->add_option("--csv", opt.csv, "Merged file")->required();
  sub->add_option("--summary", opt.summary, "Summary file (default: <csv stem>.summary.csv)");
}

namespace {

std::string summary_path(const std::string& csv) {
  const std::string ext = ".csv";
  const bool has = csv.size() > ext.size() && csv.compare(csv.size() - ext.size(), ext.size(), ext) == 0;
  return (has ? csv.substr(0, csv.size() - ext.size()) : csv) + ".summary.csv";
}

void parse_shard(const std::string& s, int& k, int& n) {
  const std::size_t slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    k = std::stoi(s.substr(0, slash));
    n = std::stoi(s.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("command line", "--shard", "expected K/N with 1 <= K <= N, got \"" + s + "\"");
  }
  if (n < 1 || k < 1 || k > n) throw InputError("command line", "--shard", "expected K/N with 1 <= K <= N, got \"" + s + "\"");
}

class Progress {
 public:
  Progress(long total, long already, bool enabled) : total_(total), done_(already), start_(already), on_(enabled) {}
  void tick(bool failed) {
    ++done_;
    failed_ += failed;
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200) && done_ < total_) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    const double rate = s > 0 ? static_cast<double>(done_ - start_) / s : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::fprintf(stderr, "\rsweep: %ld/%ld runs, %.1f runs/s, ETA %.0f s, %ld failed   ", done_, total_, rate, eta, failed_);
    if (done_ == total_) std::fprintf(stderr, "\n");
  }
  long failed() const { return failed_; }

 private:
  long total_, done_, start_, failed_ = 0;
  bool on_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_{};
};

}  // namespace

int run_sweep(const SweepOptions& opt) {
  const campaign::SweepSpec spec = io::load_sweep(opt.sweep);
  int shard = 0, shards = 0;
  if (!opt.shard.empty()) parse_shard(opt.shard, shard, shards);
  const campaign::Sweep sweep(spec, {opt.check, opt.predict});
  for (const auto& w : sweep.warnings()) std::cerr << "warning: " << w << "\n";
  sweep.validate();  // every run's scenario, before any run starts

  io::SweepFileHeader header;
  header.version = version_number();
  header.revision = version_revision();
  header.fingerprint = spec.fingerprint + (opt.check ? "c" : "") + (opt.predict ? "p" : "");
  header.runs = sweep.plan().run_count();
  header.per_point = sweep.plan().seed_count();
  header.shard = shard;
  header.shards = shards;
  header.columns = sweep.columns();
  const std::string csv = !opt.csv.empty() ? opt.csv
                          : shards
                              ? "results/" + spec.name + ".shard" + std::to_string(shard) + "of" + std::to_string(shards) + ".csv"
                              : "results/" + spec.name + ".csv";
  const std::string summary = opt.summary.empty() ? summary_path(csv) : opt.summary;
  const long mine = io::shard_run_count(header.runs, shard, shards);

  if (opt.resume && io::sweep_file_complete(csv, header)) {
    // A sweep killed between its CSV's rename and its summary's: write the summary again (it
    // is a function of the CSV, so an existing one gets the same bytes).
    if (!shards) io::write_sweep_summary(csv, summary, sweep.plan().seed_count());
    if (!opt.quiet) std::cout << csv << ": already complete (" << mine << " runs)\n";
    return 0;
  }
  const std::atomic<bool>& stop = install_interrupt_handlers();
  io::SweepJournal journal(csv, header, opt.resume);
  const long kept = journal.kept();
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Progress progress(mine, kept, !opt.quiet && ::isatty(STDERR_FILENO));
  const std::function<campaign::SweepRow(long)> work = [&](long k) {
    return sweep.run(io::shard_run_index(kept + k, shard, shards));
  };
  const std::function<void(long, campaign::SweepRow&)> emit = [&](long, campaign::SweepRow& row) {
    journal.append(io::csv_line(io::sweep_row_fields(row, sweep.options(), sweep.has_actuator())));
    progress.tick(row.outcome != simulation::Outcome::ok);
  };
  const long emitted = campaign::ordered_parallel<campaign::SweepRow>(mine - kept, jobs, stop, work, emit);
  if (kept + emitted < mine) {
    std::cerr << "\nofc: sweep interrupted: " << kept + emitted << " of " << mine << " runs are in " << journal.partial_path()
              << "; continue with: ofc sweep " << opt.sweep << " --csv " << csv
              << (opt.shard.empty() ? "" : " --shard " + opt.shard) << (opt.check ? " --check" : "")
              << (opt.predict ? " --predict" : "") << " --resume\n";
    return interrupt_status() ? interrupt_status() : 1;
  }
  journal.commit();
  if (!shards) io::write_sweep_summary(csv, summary, sweep.plan().seed_count());
  if (!opt.quiet) {
    std::cout << spec.name << ": " << mine << " runs" << (kept ? " (" + std::to_string(kept) + " resumed)" : "") << ", "
              << progress.failed() << " failed this session -> " << csv << (shards ? "" : " (summary " + summary + ")") << "\n";
  }
  return 0;
}

int run_merge(const MergeOptions& opt) {
  const io::SweepFileHeader h = io::merge_sweep_shards(opt.shards, opt.csv);
  const long per_point = h.per_point;
  io::write_sweep_summary(opt.csv, opt.summary.empty() ? summary_path(opt.csv) : opt.summary, per_point);
  std::cout << "merged " << opt.shards.size() << " shards, " << h.runs << " runs -> " << opt.csv << "\n";
  return 0;
}

}  // namespace ofc::cli
