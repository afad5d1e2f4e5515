#include "io/sweep_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "io/output_file.hpp"
#include "io/robot_library.hpp"
#include "io/scenario.hpp"
#include "scenario/dotted_path.hpp"

namespace ofc::io {

namespace fs = std::filesystem;

namespace {

/// The path's parts (scenario/dotted_path.hpp), or InputError(file, key).
std::vector<scenario::PathPart> split_path(const std::string& path, const std::string& file, const std::string& key) {
  try {
    return scenario::parse_dotted_path(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, key, e.what());
  }
}

std::string text_of(const json& v) {
  if (v.is_number_float()) return format_double(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

campaign::Distribution distribution(const JsonNode& node) {
  if (!node.is_object() || node.raw().size() != 1)
    node.fail("one of {\"uniform\": [a, b]}, {\"log_uniform\": [a, b]}, {\"normal\": [mean, std]}");
  campaign::Distribution d;
  const std::string kind = node.raw().begin().key();
  node.only_keys({"uniform", "log_uniform", "normal"});
  const JsonNode args = node[kind];
  const std::vector<double> v = args.numbers(2);
  d.a = v[0];
  d.b = v[1];
  if (kind == "uniform") {
    d.kind = campaign::Distribution::Kind::uniform;
    if (!(d.a < d.b)) args.fail("[a, b] with a < b");
  } else if (kind == "log_uniform") {
    d.kind = campaign::Distribution::Kind::log_uniform;
    if (!(d.a > 0 && d.a < d.b)) args.fail("[a, b] with 0 < a < b");
  } else {
    d.kind = campaign::Distribution::Kind::normal;
    if (!(d.b > 0)) args.fail("[mean, std] with std > 0");
  }
  return d;
}

}  // namespace

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> ordered_keys(const std::string& text, const std::vector<std::string>& keys) {
  const nlohmann::ordered_json j = parse_ordered_json_text(text, "(a file read before)");
  const nlohmann::ordered_json* node = &j;
  for (const auto& k : keys) {
    if (!node->is_object() || !node->contains(k)) return {};
    node = &(*node)[k];
  }
  std::vector<std::string> out;
  if (node->is_object())
    for (const auto& item : node->items()) out.push_back(item.key());
  return out;
}

std::pair<std::string, json> read_base_scenario(const std::string& campaign_file, const std::string& base) {
  const fs::path bp(base);
  const std::string file = bp.is_absolute() ? base : (fs::path(campaign_file).parent_path() / bp).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(campaign_file, "base",
                     "expected an existing scenario file, got \"" + base + "\" (" + file + " " +
                         (fs::exists(file, ec) ? "is not a regular file" : "does not exist") + ")");
  json doc = read_json_file(file);
  if (!doc.is_object()) throw InputError(file, "", "expected a scenario object");
  return {file, std::move(doc)};
}

campaign::SweepValue sweep_value(const json& v, const std::string& file, const std::string& key) {
  auto numbers = [&](const json& a) {
    std::vector<double> out;
    for (const auto& x : a) {
      if (!x.is_number())
        throw InputError(file, key,
                         "expected a number, an array of numbers, an array of such arrays or a string, got " + v.dump());
      out.push_back(x.get<double>());
    }
    return out;
  };
  campaign::SweepValue out;
  out.text = text_of(v);
  if (v.is_number()) {
    out.value = scenario::KnobValue(v.get<double>());
  } else if (v.is_string()) {
    out.value = scenario::KnobValue::of_word(v.get<std::string>());
  } else if (v.is_array() && !v.empty() && v[0].is_array()) {
    std::vector<std::vector<double>> rows;
    for (const auto& r : v) {
      if (!r.is_array()) throw InputError(file, key, "expected an array of arrays of numbers, got " + v.dump());
      rows.push_back(numbers(r));
    }
    out.value = scenario::KnobValue::of_rows(std::move(rows));
  } else if (v.is_array()) {
    out.value = scenario::KnobValue::of_numbers(numbers(v));
  } else {
    throw InputError(file, key, "expected a number, an array of numbers, an array of such arrays or a string, got " + v.dump());
  }
  return out;
}

void apply_override(json& doc, const std::string& path, const json& value, bool has_position, const std::string& file,
                    const std::string& key) {
  const std::vector<scenario::PathPart> parts = split_path(path, file, key);
  json* node = &doc;
  std::string at;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string p = parts[i].element() ? "[" + std::to_string(parts[i].index) + "]" : parts[i].key;
    const bool last = i + 1 == parts.size();
    if (parts[i].element()) {
      const std::size_t idx = static_cast<std::size_t>(parts[i].index);
      if (!node->is_array() || idx >= node->size())
        throw InputError(file, key,
                         "cannot apply \"" + path + "\": " + (at.empty() ? "the scenario" : at) +
                             " is not an array with an element " + std::to_string(idx) + " in the base scenario");
      node = &(*node)[idx];
    } else {
      if (node->is_number() && (p == "position" || p == "attitude")) {
        const json g = *node;  // a gain as a number: expand into its blocks first
        *node = json::object();
        (*node)["attitude"] = g;
        if (has_position) (*node)["position"] = g;
      }
      if (node->is_null()) *node = json::object();
      if (!node->is_object())
        throw InputError(file, key, "cannot apply \"" + path + "\": " + at + " is not an object in the base scenario");
      node = &(*node)[p];
    }
    at += (p.front() == '[' || at.empty() ? "" : ".") + p;
    if (last) *node = value;
  }
}

campaign::SweepSpec load_sweep(const std::string& path) { return parse_sweep(read_text_file(path), path); }

campaign::SweepSpec parse_sweep(const std::string& text, const std::string& path) {
  using campaign::SweepSpec;
  const json doc = parse_json_text(text, path);
  SweepSpec s;
  s.file = path;
  const JsonNode root(doc, path);
  root.only_keys({"name", "description", "base", "grid", "list", "monte_carlo", "seeds"});
  s.name = root.has("name") ? root["name"].string() : fs::path(path).stem().string();
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos) root["name"].fail("a non-empty name without slashes");
  if (const auto d = root.get("description")) s.description = d->string();
  const auto [base_file, base_document] = read_base_scenario(path, root["base"].string());

  const int modes = root.has("grid") + root.has("list") + root.has("monte_carlo");
  if (modes != 1) root.fail("exactly one of `grid`, `list` or `monte_carlo`");
  if (const auto g = root.get("grid")) {
    s.mode = SweepSpec::Mode::grid;
    if (!g->is_object() || g->raw().empty()) g->fail("an object {path: [values...]}");
    for (const std::string& k : ordered_keys(text, {"grid"})) {
      const JsonNode values = (*g)[k];
      if (!values.is_array() || values.size() == 0) values.fail("a non-empty array of values");
      split_path(k, path, values.path());
      std::vector<campaign::SweepValue> typed;
      for (std::size_t i = 0; i < values.size(); ++i) typed.push_back(sweep_value(values.raw()[i], path, values[i].path()));
      s.grid.emplace_back(k, std::move(typed));
    }
  } else if (const auto l = root.get("list")) {
    s.mode = SweepSpec::Mode::list;
    if (!l->is_array() || l->size() == 0) l->fail("a non-empty array of {path: value} objects");
    const nlohmann::ordered_json ordered = parse_ordered_json_text(text, path);
    for (std::size_t i = 0; i < l->size(); ++i) {
      const JsonNode item = (*l)[i];
      if (!item.is_object()) item.fail("an object {path: value}");
      std::vector<campaign::Override> point;
      for (const auto& kv : ordered["list"][i].items()) {
        split_path(kv.key(), path, item.path() + "." + kv.key());
        point.push_back({kv.key(), sweep_value(item.raw()[kv.key()], path, item.path() + "." + kv.key()), true});
      }
      s.list.push_back(std::move(point));
    }
  } else {
    const JsonNode mc = root["monte_carlo"];
    s.mode = SweepSpec::Mode::monte_carlo;
    mc.only_keys({"runs", "seed", "parameters"});
    s.mc_runs = mc["runs"].integer();
    if (s.mc_runs < 1 || s.mc_runs > campaign::kMaxMonteCarloRuns)
      mc["runs"].fail("a positive integer up to " + std::to_string(campaign::kMaxMonteCarloRuns));
    const long seed = mc.has("seed") ? mc["seed"].integer() : 0;
    if (seed < 0) mc["seed"].fail("a non-negative integer");
    s.mc_seed = static_cast<std::uint64_t>(seed);
    const JsonNode params = mc["parameters"];
    if (!params.is_object() || params.raw().empty()) params.fail("an object {path: distribution}");
    for (const std::string& k : ordered_keys(text, {"monte_carlo", "parameters"})) {
      split_path(k, path, params.path() + "." + k);
      s.mc_parameters.emplace_back(k, distribution(params[k]));
    }
  }
  if (const auto sd = root.get("seeds")) {
    if (!sd->is_array() || sd->size() == 0) sd->fail("a non-empty array of non-negative integers");
    for (std::size_t i = 0; i < sd->size(); ++i) {
      const long v = (*sd)[i].integer();
      if (v < 0) (*sd)[i].fail("a non-negative integer");
      s.seeds.push_back(static_cast<std::uint64_t>(v));
    }
  }
  // points x seeds within campaign::kMaxSweepRuns, multiplied without overflow
  long runs = s.mode == SweepSpec::Mode::monte_carlo ? s.mc_runs
              : s.mode == SweepSpec::Mode::list      ? static_cast<long>(s.list.size())
                                                     : 1;
  for (const auto& [key, values] : s.grid) {
    if (static_cast<long>(values.size()) > campaign::kMaxSweepRuns / runs)
      throw InputError(
          path, "grid",
          "expected at most " + std::to_string(campaign::kMaxSweepRuns) + " runs in one sweep (the grid's product is larger)");
    runs *= static_cast<long>(values.size());
  }
  if (!s.seeds.empty() && static_cast<long>(s.seeds.size()) > campaign::kMaxSweepRuns / runs)
    throw InputError(
        path, "seeds",
        "expected at most " + std::to_string(campaign::kMaxSweepRuns) + " runs in one sweep (parameter sets x seeds)");
  s.fingerprint = fingerprint(doc.dump() + "\n" + base_document.dump());
  s.base = parse_scenario(base_document, base_file);  // after the sweep's own keys, so theirs are reported first
  return s;
}

}  // namespace ofc::io
