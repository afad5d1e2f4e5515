#pragma once
/// The result files of `ofc loop` (docs/reference/loop.md): the margins as JSON, the frequency
/// responses as CSV. Both written atomically.
#include <string>

#include "stability/loop_analysis.hpp"

namespace ofc::io {

/// The text `write_loop_json` writes (the module's ofc.loop returns it parsed).
std::string loop_json_text(const std::string& scenario_name, const stability::LoopAnalysis& analysis, const std::string& version);
void write_loop_json(const std::string& path, const std::string& scenario_name, const stability::LoopAnalysis& analysis,
                     const std::string& version);

void write_loop_csv(const std::string& path, const stability::LoopAnalysis& analysis);

}  // namespace ofc::io
