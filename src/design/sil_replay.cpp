#include "design/sil_replay.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "export/templates.hpp"

namespace ofc::design {

namespace {

/// A path in single quotes for the shell.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Shell {
  int status = -1;
  std::string output;
};

/// The command's stdout and stderr and its exit status (-1 when it did not exit normally).
Shell shell(const std::string& command) {
  Shell s;
  FILE* f = popen((command + " 2>&1").c_str(), "r");
  if (!f) return s;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) s.output.append(buf.data(), n);
  const int raw = pclose(f);
  s.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return s;
}

std::string last_line(std::string s) {
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const std::size_t k = s.rfind('\n');
  return k == std::string::npos ? s : s.substr(k + 1);
}

}  // namespace

std::string replay_harness() { return std::string(exporter::template_text("replay.c")); }

SilReplay run_sil_replay(const std::string& dir, const std::string& trace, double abs_tolerance) {
  SilReplay r;
  r.abs_tolerance = abs_tolerance;
  const char* env = std::getenv("CC");
  const std::string cc = env && *env ? env : "cc";
  const std::string exe = dir + "/replay.tmp." + std::to_string(::getpid());
  const Shell build = shell(cc + " -std=c99 -O2 -I " + quoted(dir) + " " + quoted(dir + "/replay.c") + " " +
                            quoted(dir + "/ofc_controller.c") + " -lm -o " + quoted(exe));
  if (build.status != 0) {
    r.summary = "not run: `" + cc + "` did not build the harness (" + last_line(build.output) + ")";
    return r;
  }
  std::ostringstream tol;
  tol << " 1e-12 " << abs_tolerance;
  const Shell run = shell(quoted(exe) + " " + quoted(trace) + tol.str());
  std::remove(exe.c_str());  // a build product, not a result: DIR keeps only what ofc wrote atomically
  r.ran = true;
  r.passed = run.status == 0;
  r.summary = last_line(run.output);
  // The harness's host time per step is the machine's, not the design's: left out, so that the
  // report is the same bytes on every run.
  if (const std::size_t k = r.summary.find(" ns_per_step"); k != std::string::npos) {
    const std::size_t next = r.summary.find(" sizeof_real");
    r.summary = r.summary.substr(0, k) + (next == std::string::npos ? "" : r.summary.substr(next));
  }
  return r;
}

}  // namespace ofc::design
