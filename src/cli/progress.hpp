#pragma once
/// The progress of the long commands (tune, region, margins) on stderr, while their reports go to
/// stdout and files. On a terminal: one line rewritten in place. Elsewhere (a pipe or a log file,
/// with --progress): a whole line at most every few seconds, and at the end. Off: nothing.
/// Thread-safe: the library's callbacks may call update() from worker threads.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include <CLI/CLI.hpp>

namespace ofc::cli {

/// `--progress` on a subcommand: progress lines on stderr even when it is not a terminal.
void add_progress_flag(CLI::App* sub, bool& flag);

class ProgressLine {
 public:
  /// `command` prefixes every line ("region: ..."); on when stderr is a terminal and not `quiet`,
  /// or when `forced` (--progress).
  ProgressLine(std::string command, bool quiet, bool forced);
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Shows "<command>: <text>, <elapsed> s"; `now` shows it even if the last one is recent.
  void update(const std::string& text, bool now = false);
  double seconds() const;
  /// Shows the last state if it was held back, and ends an in-place line (before a report on stdout).
  void finish();

 private:
  std::string command_, text_;
  bool on_ = false, tty_ = false, pending_ = false, shown_ = false;
  std::chrono::steady_clock::time_point t0_, last_;
  std::mutex mutex_;
};

/// Counts a campaign's runs and finished items from the library's callbacks (any thread) onto a
/// ProgressLine: "3/64 directions, 41 runs" or, without items, "14 steps (last: period/up at 0.02)".
class Counter {
 public:
  Counter(ProgressLine& line, std::string items, long total, std::string runs = "runs")
      : line_(line), items_(std::move(items)), runs_name_(std::move(runs)), total_(total) {}
  /// A new phase with its own items (the runs go on counting).
  void next(std::string items, long total);
  void run(const std::string& detail = "");
  void item();

 private:
  void show(const std::string& detail, bool now);
  ProgressLine& line_;
  std::string items_, runs_name_;
  long total_;
  std::atomic<long> done_{0}, runs_{0};
};

}  // namespace ofc::cli
