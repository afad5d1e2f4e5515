#pragma once
/// `ofc export`: a scenario's sampled-data controller as dependency-free C99 (docs/reference/export.md).
///
/// The generated source computes what controllers::OutputFeedback::sample (the law (22) and one
/// forward-Euler step of the observer (24)) or controllers::Passivity::sample (the baseline
/// (37)/(42) with its velocity estimate) computes, with the scenario's gains, the controller's
/// model and the desired motion baked in as constants, performing the same floating-point
/// operations in the same order wherever ofc's own order is known (docs/reference/export.md says
/// where it is not). The C lives in src/export/templates/ (embedded at build time, templates.hpp);
/// the model part comes from model_tables.hpp. Pure text: the caller writes the files.
#include <string>

#include "export/c_writer.hpp"
#include "scenario/assembly.hpp"

namespace ofc::exporter {

struct ExportOptions {
  Precision precision = Precision::double_precision;
  std::string prefix = "ofc_";  ///< of every public name; macros use it in upper case (OFC_NY)
};

struct ExportedCode {
  std::string header_name, source_name;  ///< <prefix>controller.h / .c
  std::string header, source;
};

/// True for a prefix that makes valid, reserved-free C identifiers: [A-Za-z][A-Za-z0-9_]*, at most 32 characters.
bool valid_prefix(const std::string& prefix);

/// The C text of the scenario's controller. Throws InputError (file, key path, why) for what
/// cannot be exported: a continuous-time scenario, the `true` velocity of the baseline (no target
/// measures it), an initial estimate other than the first measurement, a model the C does not
/// implement (an arm in operational space with other than 6 joints, a system whose C(X, a) is not
/// the free bodies' one).
ExportedCode export_controller(const scenario::Scenario& scenario, const scenario::Problem& problem,
                               const scenario::Instance& instance, const ExportOptions& options);

}  // namespace ofc::exporter
