#include "io/scenario_edit.hpp"

#include <filesystem>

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

}  // namespace ofc::io
