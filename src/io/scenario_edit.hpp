#pragma once
/// Edits of scenario documents that commands write back as new scenario files (io/ is the one
/// layer that reads and writes JSON): gains scaled for `check --synthesize`, tuned values for `tune`.
#include <array>
#include <string>

#include "io/json_reader.hpp"
#include "io/tune_file.hpp"
#include "scenario/spec.hpp"

namespace ofc::io {

/// A scenario document with its `controller` gains Kp, Kv, Lp, Lv scaled by `factor` as
/// written (a number, or the numbers of `position` / `attitude`), everything else unchanged.
json scaled_gains_document(const json& document, const std::array<double, 4>& factor);

/// Rewrites the robot model paths (`system.model`, `controller_model.model`) of a scenario
/// document that will be written to `out`, relative to the folder of `out`; `system_model` and
/// `controller_model` are those paths as resolved when the document was read (empty: none).
void rebase_model_paths(json& doc, const std::string& out, const std::string& system_model, const std::string& controller_model);

/// `check --synthesize`: the scenario file `source` (read again, as its author wrote it) with its
/// gains scaled by `factor`, named <name>_synthesized, its provenance in `description`, and robot
/// paths rewritten relative to the folder of `out`; written atomically.
void write_synthesized_scenario(const std::string& out, const std::string& source, const scenario::Scenario& sc,
                                const std::array<double, 4>& factor, double rho, const std::string& version);

/// `tune`: the base document of `file` with `p` at the parameter paths of `spec` (and ties),
/// named <base name><suffix>, `description` as given, robot paths rewritten relative to `out`;
/// written atomically.
void write_tuned_scenario(const std::string& out, const TuneFile& file, const tuning::TuneSpec& spec,
                          const std::vector<double>& p, const std::string& suffix, const std::string& description);
/// The text write_tuned_scenario writes (the Python module's ofc.tune parses it).
std::string tuned_scenario_text(const std::string& out, const TuneFile& file, const tuning::TuneSpec& spec,
                                const std::vector<double>& p, const std::string& suffix, const std::string& description);

}  // namespace ofc::io
