#include "io/design_results.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/number_text.hpp"
#include "io/output_file.hpp"
#include "io/scenario_edit.hpp"
#include "io/tune_file.hpp"
#include "simulation/metric_table.hpp"

namespace ofc::io {

using design::RequirementKind;

namespace {

std::string num(double x) { return io::significant(x, 4); }

std::string limits(const std::vector<double>& L) {
  if (L.size() == 1) return num(L[0]);
  std::string s = "[";
  for (std::size_t i = 0; i < L.size(); ++i) s += (i ? ", " : "") + num(L[i]);
  return s + "]";
}

/// A CSV field: quoted when it holds a comma or a quote.
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string requirement_text(const design::Requirement& r) {
  switch (r.kind) {
    case RequirementKind::tracking:
      return r.metric + (r.after ? " after " + num(*r.after) + " s" : "") + " <= " + num(r.max);
    case RequirementKind::torque_limit:
      return "|command_i| <= " + limits(r.limit) +
             (r.limit_from_model.empty()
                  ? ""
                  : " (<limit effort> of " + std::filesystem::path(r.limit_from_model).filename().string() + ")") +
             ", saturated <= " + num(r.saturated_max);
    case RequirementKind::delay:
      return "actuator delay " + num(r.delay) + " s in every run";
    case RequirementKind::delay_margin:
      return "extra input delay tolerated >= " + num(r.min) + " s";
    case RequirementKind::disk_margin:
      return std::string(r.disk_all_channels ? "disk margin, all channels at once" : "disk margin, each channel") +
             " alpha >= " + num(r.min_alpha) + (r.skew != 0.0 ? " (skew " + num(r.skew) + ")" : "");
    case RequirementKind::model_error:
      return "controller model x" + num(r.scale_low) + " .. x" + num(r.scale_high);
    case RequirementKind::chatter:
      return "chatter <= " + num(r.max);
    case RequirementKind::certificate:
      if (!r.certificate_block) return "certificate exists (spectral radius < 1)";
      return std::string("certified l1 ultimate bound of ") +
             (*r.certificate_block == design::CertificateBlock::position   ? "position"
              : *r.certificate_block == design::CertificateBlock::attitude ? "attitude"
                                                                           : "estimate") +
             " <= " + num(r.max) + (r.noise_sigmas != 4.0 ? " (K = " + num(r.noise_sigmas) + ")" : "");
  }
  return "";
}

json designed_document(const DesignFile& file, const std::vector<double>& p, const std::string& description) {
  const design::DesignSpec& spec = file.spec;
  tuning::TuneSpec as_tune;  // with_tuned_values reads the parameters, the base's shape and the file
  as_tune.file = spec.file;
  as_tune.parameters = spec.parameters;
  as_tune.base = spec.base;
  json doc = with_tuned_values(file.base_document, as_tune, p);
  for (const design::Requirement& r : spec.requirements) {
    if (r.kind == RequirementKind::torque_limit)
      doc["actuator"]["limit"] = r.limit.size() == 1 ? json(r.limit[0]) : json(r.limit);
    if (r.kind == RequirementKind::delay) doc["actuator"]["delay"] = r.delay;
  }
  doc["name"] = spec.name;
  doc["description"] = description;
  return doc;
}

void write_design_json(const std::string& path, const DesignFile& file, const std::vector<double>& p,
                       const std::string& description) {
  const std::string text = design_json_text(path, file, p, description);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

std::string design_json_text(const std::string& path, const DesignFile& file, const std::vector<double>& p,
                             const std::string& description) {
  json doc = designed_document(file, p, description);
  // Robot files are named relative to the scenario file: re-anchor them at DIR (knobs vary no
  // model path, so the base's resolved paths are the design's).
  const scenario::Scenario& sc = file.spec.base;
  rebase_model_paths(doc, path, sc.system.model_path, sc.controller_model ? sc.controller_model->model_path : "");
  return doc.dump(2) + "\n";
}

std::vector<RequirementRow> requirement_rows(const design::DesignSpec& spec, const design::CandidateResult* v,
                                             const design::FeasibilityReport& feasibility) {
  std::vector<RequirementRow> rows;
  for (std::size_t k = 0; k < spec.requirements.size(); ++k) {
    const design::Requirement& r = spec.requirements[k];
    RequirementRow row;
    row.kind = design::name(r.kind);
    row.requirement = requirement_text(r);
    std::string infeasible;
    for (const auto& f : feasibility.infeasible)
      if (f.requirement == k) infeasible = f.reason;
    if (!infeasible.empty()) {
      row.verdict = "INFEASIBLE";
      row.method = infeasible;
    } else if (!v) {
      row.verdict = "not verified";
    } else {
      const design::RequirementValue& x = v->values[k];
      row.value = x.value ? num(*x.value) : "-";
      row.bound = num(x.bound);
      // The margin: how much of the requirement is left, 1 - g (g = value / bound, or bound / value).
      const bool count = r.kind == RequirementKind::delay || r.kind == RequirementKind::model_error;  // failed runs: no margin
      row.margin = x.value && x.g < 1e3 && !count ? num(1.0 - x.g) : "-";
      row.method = x.method;
      row.verdict = x.pass ? "PASS" : "FAIL";
    }
    rows.push_back(row);
  }
  return rows;
}

void write_requirements_csv(const std::string& path, const std::vector<RequirementRow>& rows) {
  const std::string text = requirements_csv_text(rows);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

std::string requirements_csv_text(const std::vector<RequirementRow>& rows) {
  std::ostringstream o;
  o << "kind,requirement,value,bound,margin,method,verdict\n";
  for (const auto& r : rows)
    o << field(r.kind) << "," << field(r.requirement) << "," << field(r.value) << "," << field(r.bound) << "," << field(r.margin)
      << "," << field(r.method) << "," << field(r.verdict) << "\n";
  return o.str();
}

void write_requirements_md(const std::string& path, const std::string& title, const std::vector<RequirementRow>& rows,
                           const std::vector<std::string>& notes) {
  auto cell = [](const std::string& s) {  // a '|' of the text would end the table's cell
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  write_atomically(path, [&](std::ostream& o) {
    o << "# " << title
      << "\n\n| requirement | kind | value | bound | margin | method | verdict |\n|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
      o << "| " << cell(r.requirement) << " | " << r.kind << " | " << r.value << " | " << r.bound << " | " << r.margin << " | "
        << cell(r.method) << " | **" << r.verdict << "** |\n";
    if (!notes.empty()) {
      o << "\n";
      for (const auto& n : notes) o << "- " << n << "\n";
    }
  });
}

void write_search_csv(const std::string& path, const design::DesignSpec& spec, const design::SearchResult& r) {
  const std::string text = search_csv_text(spec, r);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

std::string search_csv_text(const design::DesignSpec& spec, const design::SearchResult& r) {
  std::ostringstream o;
  o << "candidate";
  for (const auto& p : spec.parameters) o << "," << field(p.path);
  o << ",worst_g";
  for (std::size_t k = 0; k < spec.requirements.size(); ++k)
    o << ",g_" << k + 1 << "_" << design::name(spec.requirements[k].kind);
  o << ",failed,pass\n";
  for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
    const design::CandidateResult& c = r.evaluations[i];
    o << i;
    for (double x : c.p) o << "," << format_double(x);
    o << "," << format_double(c.worst_g);
    for (const auto& v : c.values) o << "," << format_double(v.g);
    o << "," << c.failed << "," << (c.pass ? 1 : 0) << "\n";
  }
  return o.str();
}

void write_verify_csv(const std::string& path, const design::Evaluator& ev, const design::CandidateResult& v) {
  const std::string text = verify_csv_text(ev, v);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

std::string verify_csv_text(const design::Evaluator& ev, const design::CandidateResult& v) {
  const auto& table = simulation::metric_table(true);
  std::ostringstream o;
  o << "corner,model_scale,seed,status";
  for (const auto& m : table) o << "," << m.name;
  o << "\n";
  for (const design::RunOutcome& run : v.runs) {
    const design::Corner& c = ev.corners()[run.corner];
    o << field(c.label) << "," << format_double(c.model_scale) << "," << run.seed << "," << field(run.status);
    for (const auto& m : table) {
      const bool absent = (m.position_only() && !run.metrics.has_position) || (m.actuator_only() && !run.metrics.has_actuator);
      o << "," << (absent ? std::string() : format_double(m.value(run.metrics)));
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace ofc::io
