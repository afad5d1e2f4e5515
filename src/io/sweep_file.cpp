#include "io/sweep_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace ofc::io {

namespace fs = std::filesystem;

namespace {


/// Splits `a.b[2].c` into keys and indices; an index is kept as "[2]".
std::vector<std::string> split_path(const std::string& path, const std::string& file, const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) throw InputError(file, key, "expected a dotted path like controller.Kp or controller_model.inertia[1], got \"" + path + "\"");
    parts.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (!cur.empty() || parts.empty() || parts.back().front() != '[') flush();
    } else if (c == '[') {
      if (!cur.empty()) flush();
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) flush();
      const std::string idx = path.substr(i + 1, close - i - 1);
      if (idx.find_first_not_of("0123456789") != std::string::npos) flush();
      if (idx.size() > 9) throw InputError(file, key, "expected an array index below 10^9 in \"" + path + "\"");
      parts.push_back("[" + idx + "]");
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (parts.empty()) flush();
  return parts;
}

Distribution distribution(const JsonNode& node) {
  if (!node.is_object() || node.raw().size() != 1)
    node.fail("one of {\"uniform\": [a, b]}, {\"log_uniform\": [a, b]}, {\"normal\": [mean, std]}");
  Distribution d;
  const std::string kind = node.raw().begin().key();
  node.only_keys({"uniform", "log_uniform", "normal"});
  const JsonNode args = node[kind];
  const std::vector<double> v = args.numbers(2);
  d.a = v[0];
  d.b = v[1];
  if (kind == "uniform") {
    d.kind = Distribution::Kind::uniform;
    if (!(d.a < d.b)) args.fail("[a, b] with a < b");
  } else if (kind == "log_uniform") {
    d.kind = Distribution::Kind::log_uniform;
    if (!(d.a > 0 && d.a < d.b)) args.fail("[a, b] with 0 < a < b");
  } else {
    d.kind = Distribution::Kind::normal;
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
    throw InputError(campaign_file, "base", "expected an existing scenario file, got \"" + base + "\" (" + file + " " +
                                                (fs::exists(file, ec) ? "is not a regular file" : "does not exist") + ")");
  json doc = read_json_file(file);
  if (!doc.is_object()) throw InputError(file, "", "expected a scenario object");
  return {file, std::move(doc)};
}

bool has_position_coordinates(const json& sc) {
  const auto sys = sc.find("system");
  if (sys == sc.end() || !sys->is_object()) return false;
  const std::string type = sys->value("type", "");
  if (type == "manipulator") return true;
  return type == "rigid_bodies" && sys->value("translation", false);
}

void apply_override(json& doc, const std::string& path, const json& value, bool has_position, const std::string& file,
                    const std::string& key) {
  const std::vector<std::string> parts = split_path(path, file, key);
  json* node = &doc;
  std::string at;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (p.front() == '[') {
      const std::size_t idx = std::stoul(p.substr(1, p.size() - 2));
      if (!node->is_array() || idx >= node->size())
        throw InputError(file, key, "cannot apply \"" + path + "\": " + (at.empty() ? "the scenario" : at) +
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

SweepSpec load_sweep(const std::string& path) {
  const std::string text = read_text_file(path);
  const json doc = parse_json_text(text, path);
  SweepSpec s;
  s.file = path;
  const JsonNode root(doc, path);
  root.only_keys({"name", "description", "base", "grid", "list", "monte_carlo", "seeds"});
  s.name = root.has("name") ? root["name"].string() : fs::path(path).stem().string();
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos) root["name"].fail("a non-empty name without slashes");
  if (const auto d = root.get("description")) s.description = d->string();
  std::tie(s.base_file, s.base_document) = read_base_scenario(path, root["base"].string());

  const int modes = root.has("grid") + root.has("list") + root.has("monte_carlo");
  if (modes != 1) root.fail("exactly one of `grid`, `list` or `monte_carlo`");
  if (const auto g = root.get("grid")) {
    s.mode = SweepSpec::Mode::grid;
    if (!g->is_object() || g->raw().empty()) g->fail("an object {path: [values...]}");
    for (const std::string& k : ordered_keys(text, {"grid"})) {
      const JsonNode values = (*g)[k];
      if (!values.is_array() || values.size() == 0) values.fail("a non-empty array of values");
      split_path(k, path, values.path());
      s.grid.emplace_back(k, std::vector<json>(values.raw().begin(), values.raw().end()));
    }
  } else if (const auto l = root.get("list")) {
    s.mode = SweepSpec::Mode::list;
    if (!l->is_array() || l->size() == 0) l->fail("a non-empty array of {path: value} objects");
    const nlohmann::ordered_json ordered = parse_ordered_json_text(text, path);
    for (std::size_t i = 0; i < l->size(); ++i) {
      const JsonNode item = (*l)[i];
      if (!item.is_object()) item.fail("an object {path: value}");
      std::vector<Override> point;
      for (const auto& kv : ordered["list"][i].items()) {
        split_path(kv.key(), path, item.path() + "." + kv.key());
        point.push_back({kv.key(), item.raw()[kv.key()]});
      }
      s.list.push_back(std::move(point));
    }
  } else {
    const JsonNode mc = root["monte_carlo"];
    s.mode = SweepSpec::Mode::monte_carlo;
    mc.only_keys({"runs", "seed", "parameters"});
    s.mc_runs = mc["runs"].integer();
    if (s.mc_runs < 1 || s.mc_runs > kMaxMonteCarloRuns)
      mc["runs"].fail("a positive integer up to " + std::to_string(kMaxMonteCarloRuns));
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
  // points x seeds within kMaxSweepRuns, multiplied without overflow
  long runs = s.mode == SweepSpec::Mode::monte_carlo ? s.mc_runs
              : s.mode == SweepSpec::Mode::list      ? static_cast<long>(s.list.size())
                                                     : 1;
  for (const auto& [key, values] : s.grid) {
    if (static_cast<long>(values.size()) > kMaxSweepRuns / runs)
      throw InputError(path, "grid", "expected at most " + std::to_string(kMaxSweepRuns) + " runs in one sweep (the grid's product is larger)");
    runs *= static_cast<long>(values.size());
  }
  if (!s.seeds.empty() && static_cast<long>(s.seeds.size()) > kMaxSweepRuns / runs)
    throw InputError(path, "seeds", "expected at most " + std::to_string(kMaxSweepRuns) + " runs in one sweep (parameter sets x seeds)");
  s.fingerprint = fingerprint(doc.dump() + "\n" + s.base_document.dump());
  return s;
}

}  // namespace ofc::io
