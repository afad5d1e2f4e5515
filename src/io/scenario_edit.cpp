#include "io/scenario_edit.hpp"

#include <filesystem>
#include <sstream>

#include "io/output_file.hpp"

namespace ofc::io {

namespace {

/// x * factor for a number, or each number of an array / object (a gain as written, docs/reference/scenario.md).
json scaled(const json& x, double factor) {
  if (x.is_number()) return x.get<double>() * factor;
  json out = x;
  if (x.is_array() || x.is_object())
    for (auto it = out.begin(); it != out.end(); ++it) *it = scaled(*it, factor);
  return out;
}

}  // namespace

json scaled_gains_document(const json& document, const std::array<double, 4>& factor) {
  static constexpr const char* kScaled[4] = {"Kp", "Kv", "Lp", "Lv"};
  json doc = document;
  for (int i = 0; i < 4; ++i) doc["controller"][kScaled[i]] = scaled(document["controller"][kScaled[i]], factor[i]);
  return doc;
}

void rebase_model_paths(json& doc, const std::string& out, const std::string& system_model, const std::string& controller_model) {
  namespace fs = std::filesystem;
  const fs::path out_dir = fs::absolute(fs::path(out)).parent_path();
  auto rebase = [&](const char* block, const std::string& resolved) {
    if (!resolved.empty() && doc.contains(block) && doc[block].is_object() && doc[block].contains("model"))
      doc[block]["model"] = fs::relative(fs::absolute(resolved), out_dir).string();
  };
  rebase("system", system_model);
  rebase("controller_model", controller_model);
}

void write_synthesized_scenario(const std::string& out, const std::string& source, const scenario::Scenario& sc,
                                const std::array<double, 4>& factor, double rho, const std::string& version) {
  json doc = scaled_gains_document(read_json_file(source), factor);
  doc["name"] = sc.name + "_synthesized";
  std::ostringstream d;
  d << "ofc check --synthesize --rho " << rho << " from " << sc.file << ": Kp, Kv, Lp, Lv scaled by " << factor[0] << ", "
    << factor[1] << ", " << factor[2] << ", " << factor[3] << " (ofc " << version << ")";
  doc["description"] = d.str();
  rebase_model_paths(doc, out, sc.system.model_path, sc.controller_model ? sc.controller_model->model_path : "");
  write_atomically(out, [&](std::ostream& o) { o << doc.dump(2) << "\n"; });
}

void write_tuned_scenario(const std::string& out, const TuneFile& file, const tuning::TuneSpec& spec,
                          const std::vector<double>& p, const std::string& suffix, const std::string& description) {
  const std::string text = tuned_scenario_text(out, file, spec, p, suffix, description);
  write_atomically(out, [&](std::ostream& o) { o << text; });
}

std::string tuned_scenario_text(const std::string& out, const TuneFile& file, const tuning::TuneSpec& spec,
                                const std::vector<double>& p, const std::string& suffix, const std::string& description) {
  json doc = with_tuned_values(file.base_document, spec, p);
  doc["name"] = spec.base.name + suffix;
  doc["description"] = description;  // provenance in the one free-text key the scenario reader accepts
  // Robot files are named relative to the scenario file: re-anchor them at the output folder
  // (knobs vary no model path, so the base's resolved paths are the tuned scenario's).
  const scenario::Scenario& sc = spec.base;
  rebase_model_paths(doc, out, sc.system.model_path, sc.controller_model ? sc.controller_model->model_path : "");
  return doc.dump(2) + "\n";
}

}  // namespace ofc::io
