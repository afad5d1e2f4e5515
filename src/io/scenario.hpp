#pragma once
/// Scenario files (docs/reference/scenario.md) into typed specs (scenario/spec.hpp): every key's
/// shape and sign is checked here, unknown keys are rejected, and the robot files a scenario
/// names are loaded; scenario/assembly performs the checks that need the block structure.
#include <string>

#include "io/json_reader.hpp"
#include "scenario/spec.hpp"

namespace ofc::io {

class RobotLibrary;

/// Read and check a scenario file, and the robot files it names. Throws InputError.
scenario::Scenario load_scenario(const std::string& path);
/// Parse a scenario from a JSON document that came from `file` (relative paths resolve against
/// the folder of `file`). Robot files come from `robots` (loaded there once; a private library
/// when null). Throws InputError.
scenario::Scenario parse_scenario(const json& document, const std::string& file, RobotLibrary* robots = nullptr);

}  // namespace ofc::io
