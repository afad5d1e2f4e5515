#pragma once
/// Design files (docs/reference/design.md) into design::DesignSpec. Unknown keys and kinds are
/// errors; every message names the design file and the key path (`requirements[2].limit`). The
/// parameter paths are checked by compiling their knobs against the base (design::Evaluator).
#include <string>

#include "design/design_spec.hpp"
#include "io/json_reader.hpp"

namespace ofc::io {

/// A design file: its typed spec, and the base scenario's document (from which design.json is
/// written: the base as its author wrote it, with the designed values and the requirements'
/// actuator block).
struct DesignFile {
  design::DesignSpec spec;
  json base_document;
};

/// Read and check a design file and its base scenario. Throws InputError.
DesignFile load_design(const std::string& path);
/// The same from the file's text (`path` names it in messages; `base` resolves against its folder).
DesignFile parse_design(const std::string& text, const std::string& path);

}  // namespace ofc::io
