#pragma once
/// One function per subcommand; `main` wires them to CLI11 and is the one place that prints an
/// error and chooses the exit status (0 success, 1 negative answer or failed run, 2 bad input).
#include <string>

#include <CLI/CLI.hpp>

namespace ofc::cli {

struct SimulateOptions {
  std::string scenario;
  std::string csv;      ///< default results/<name>.csv
  std::string metrics;  ///< optional JSON file
  bool stats = false;   ///< print integrator counters and in-process time
  bool quiet = false;
};

void add_simulate(CLI::App& app, SimulateOptions& opt);
int run_simulate(const SimulateOptions& opt);

}  // namespace ofc::cli
