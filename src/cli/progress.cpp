#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace ofc::cli {

namespace {
// In place on a terminal: often enough to look alive, rarely enough to cost nothing. In a log:
// one line per interval, so that nothing is silent for long and a long run stays readable.
constexpr double terminal_interval = 0.1;  // [s]
constexpr double log_interval = 5.0;       // [s]
}  // namespace

void add_progress_flag(CLI::App* sub, bool& flag) {
  sub->add_flag("--progress", flag, "Progress lines on stderr even when it is not a terminal (a pipe, a log file)");
}

ProgressLine::ProgressLine(std::string command, bool quiet, bool forced)
    : command_(std::move(command)), t0_(std::chrono::steady_clock::now()), last_(t0_) {
  tty_ = ::isatty(STDERR_FILENO) == 1;
  on_ = forced || (tty_ && !quiet);
}

double ProgressLine::seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

void ProgressLine::update(const std::string& text, bool now) {
  if (!on_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto t = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(t - last_).count();
  text_ = text;
  if (!now && since < (tty_ ? terminal_interval : log_interval)) {
    pending_ = true;
    return;
  }
  last_ = t;
  pending_ = false;
  shown_ = true;
  const double s = std::chrono::duration<double>(t - t0_).count();
  if (tty_) std::fprintf(stderr, "\r%s: %s, %.0f s\033[K", command_.c_str(), text.c_str(), s);
  else
    std::fprintf(stderr, "%s: %s, %.0f s\n", command_.c_str(), text.c_str(), s);
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!on_) return;
  if (pending_) update(text_, true);  // the last state, whatever the interval
  if (tty_ && shown_) std::fprintf(stderr, "\n");
  on_ = false;
}

void Counter::next(std::string items, long total) {
  items_ = std::move(items);
  total_ = total;
  done_ = 0;
  show("", true);
}

void Counter::run(const std::string& detail) {
  ++runs_;
  show(detail, false);
}

void Counter::item() {
  ++done_;
  show("", done_ == total_);
}

void Counter::show(const std::string& detail, bool now) {
  std::string text = total_ > 0 ? std::to_string(done_.load()) + "/" + std::to_string(total_) + " " + items_ + ", " : "";
  text += std::to_string(runs_.load()) + " " + runs_name_;
  if (!detail.empty()) text += " (last: " + detail + ")";
  line_.update(text, now);
}

}  // namespace ofc::cli
