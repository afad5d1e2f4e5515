#pragma once
/// The verification of a design's final candidate (docs/reference/design.md): its runs on the
/// `verify` seeds with the integrator's tolerances 10x tighter (the table's PASS/FAIL), and on the
/// designed scenario (the nominal corner: the base with the parameters and the run requirements
/// set) the analyses a designer reads next: `ofc loop`'s margins, `ofc certify`'s certificate,
/// `ofc export`'s C, and the trace of one verify run that the exported C must replay (`ofc
/// simulate --trace`'s columns). Each analysis that cannot be made says why instead (a loop that
/// is not stable has no margins, a scenario without a sensor no certificate, an operational-space
/// arm with other than 6 joints no export).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "design/evaluation.hpp"
#include "export/controller_export.hpp"
#include "stability/certificate.hpp"
#include "stability/loop_analysis.hpp"

namespace ofc::design {

struct Verification {
  CandidateResult result;       ///< every corner x verify seed, tolerances x0.1
  scenario::Scenario scenario;  ///< the designed scenario the analyses below are of
  std::optional<stability::LoopAnalysis> loop;
  std::string loop_error;
  std::optional<stability::Certificate> certificate;
  std::optional<double> omega;  ///< Theorem 1's Omega_rho radius, as `ofc certify` prints it
  std::string certificate_error;
  std::optional<exporter::ExportedCode> code;  ///< double precision, prefix ofc_
  std::string export_error;
  std::vector<std::string> trace_columns;  ///< t, y_1..y_NY, u_1..u_NU
  std::vector<double> trace;               ///< row-major: every control sample of the trace run
  std::uint64_t trace_seed = 0;            ///< the first verify seed
  std::string trace_status;                ///< the trace run's status
};

/// Verifies candidate `p` of `evaluator`'s design with `jobs` threads (the analyses are serial).
Verification verify(const Evaluator& evaluator, const std::vector<double>& p, int jobs);

}  // namespace ofc::design
