#pragma once
/// The files of `ofc design` (docs/reference/design.md#outputs), each written atomically:
/// design.json (the base scenario as written, with the designed values at the parameter paths
/// and the requirements' actuator block), requirements.csv and requirements.md (one row per
/// requirement: kind, what, measured value, bound, margin, method, PASS/FAIL/INFEASIBLE),
/// search.csv (every candidate of the search) and verify.csv (every verification run).
#include <string>
#include <vector>

#include "design/evaluation.hpp"
#include "design/feasibility.hpp"
#include "design/search.hpp"
#include "io/design_file.hpp"

namespace ofc::io {

/// The requirement's own words: `max_att after 2 s <= 0.002`, `|u_i| <= 1, saturated <= 0.05`, ...
std::string requirement_text(const design::Requirement& r);

/// The designed scenario's document.
json designed_document(const DesignFile& file, const std::vector<double>& p, const std::string& description);
void write_design_json(const std::string& path, const DesignFile& file, const std::vector<double>& p,
                       const std::string& description);
/// The text write_design_json writes to `path` (its robot paths relative to `path`'s folder).
std::string design_json_text(const std::string& path, const DesignFile& file, const std::vector<double>& p,
                             const std::string& description);

/// The requirement table from the verification `v`, or (no verification) INFEASIBLE rows from
/// `feasibility` for the requirements it refuses and "not verified" for the others.
struct RequirementRow {
  std::string kind, requirement, value, bound, margin, method, verdict;
};
std::vector<RequirementRow> requirement_rows(const design::DesignSpec& spec, const design::CandidateResult* v,
                                             const design::FeasibilityReport& feasibility);
void write_requirements_csv(const std::string& path, const std::vector<RequirementRow>& rows);
std::string requirements_csv_text(const std::vector<RequirementRow>& rows);
void write_requirements_md(const std::string& path, const std::string& title, const std::vector<RequirementRow>& rows,
                           const std::vector<std::string>& notes);

/// search.csv: candidate, the parameters, worst_g, g per requirement, failed, pass.
void write_search_csv(const std::string& path, const design::DesignSpec& spec, const design::SearchResult& r);
std::string search_csv_text(const design::DesignSpec& spec, const design::SearchResult& r);
/// verify.csv: corner, model_scale, seed, status, every metric.
void write_verify_csv(const std::string& path, const design::Evaluator& ev, const design::CandidateResult& v);
std::string verify_csv_text(const design::Evaluator& ev, const design::CandidateResult& v);

}  // namespace ofc::io
