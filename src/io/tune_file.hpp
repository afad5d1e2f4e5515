#pragma once
/// Tune files (docs/reference/tune.md) into tuning::TuneSpec. Unknown keys are errors; every
/// message names the tune file and the key path. The algorithm names are checked by the tuner
/// (this layer knows no NLopt); the parameter paths and values by compiling their knobs against
/// the base scenario (tuning::Objective).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/json_reader.hpp"
#include "tuning/tune_spec.hpp"

namespace ofc::io {

/// A tune file: its typed spec, and the base scenario's document, from which the tuned scenario
/// files are written (the base as its author wrote it, with the tuned values at their paths).
struct TuneFile {
  tuning::TuneSpec spec;
  json base_document;
};

/// A list of seeds: a non-empty array of non-negative integers (InputError at `sd` otherwise).
std::vector<std::uint64_t> seed_list(const JsonNode& sd);

/// One entry of `parameters` ({"min", "max", "log", "start", "tie"}; docs/reference/tune.md),
/// its start defaulting to the base document's number at `path`. Tune and design files share it.
tuning::TuneParameter tune_parameter(const std::string& path, const JsonNode& node, const json& base);

/// Read and check a tune file and its base scenario. Throws InputError.
TuneFile load_tune(const std::string& path);
/// The same from the text of a tune document that came from `file` (`base` resolves against the
/// folder of `file`). Throws InputError.
TuneFile parse_tune(const std::string& text, const std::string& file);

/// The number at a dotted path of a scenario document (a gain written as one number counts for
/// its `position` and `attitude` blocks); nullopt when the path holds no number.
std::optional<double> number_at_path(const json& doc, const std::string& path);

/// The base document with p at every parameter path of `spec` and its ties.
json with_tuned_values(const json& base_document, const tuning::TuneSpec& spec, const std::vector<double>& p);

}  // namespace ofc::io
