#pragma once
/// The verification files of `ofc design` (docs/reference/design.md#outputs), each written
/// atomically (io/output_file): loop.json (`ofc loop --json` of the designed scenario),
/// certificate.json (`ofc certify --json`), export/ofc_controller.{h,c} (`ofc export`, double),
/// export/trace.csv (`ofc simulate --trace` of the first verify seed) and export/replay.c (the SIL
/// harness), and report.md: the requirement table first, then the design, the verification, the
/// margins, the certificate, the export and its replay.
#include <string>
#include <vector>

#include "design/sil_replay.hpp"
#include "design/verification.hpp"
#include "io/design_results.hpp"

namespace ofc::io {

/// The files of the verification that exist for `v`, under `dir` (ending in '/'), named as
/// verification_files returns them. `version`: ofc's, for the JSON files.
void write_verification_files(const std::string& dir, const std::string& name, const design::Verification& v,
                              const std::string& version);

/// What write_verification_files may write (relative to DIR), for checking before a long run.
std::vector<std::string> verification_files();

struct DesignReport {
  std::string title;
  std::vector<RequirementRow> rows;
  std::vector<std::string> notes;
  std::vector<double> p;
  long candidates = 0;
  std::string stop_reason;
  design::SilReplay replay;
};

void write_design_report(const std::string& path, const design::Evaluator& ev, const design::Verification& v,
                         const DesignReport& r);

}  // namespace ofc::io
