#pragma once
/// The JSON result files of `simulate --metrics` and `check --json` (docs/reference/outputs.md),
/// written atomically: the previous file or the complete new one.
#include <string>

#include "simulation/closed_loop.hpp"
#include "stability/analysis.hpp"

namespace ofc::io {

/// The metrics of a run with its status and the version that computed them; `indent` < 0: one line.
std::string metrics_json_text(const simulation::RunResult& r, const std::string& version, int indent);
void write_metrics_json(const std::string& path, const simulation::RunResult& r, const std::string& version);

/// `check --json`: (B11)-(B14) at rho, rho_max, the region estimate, zeta(0), the bounds, the
/// gain eigenvalues and the linearisation (or why there is none). The text is what the file
/// holds (the Python module's ofc.check parses the same text).
std::string check_json_text(const std::string& scenario_name, const stability::Analysis& a, const std::string& version);
void write_check_json(const std::string& path, const std::string& scenario_name, const stability::Analysis& a,
                      const std::string& version);

}  // namespace ofc::io
