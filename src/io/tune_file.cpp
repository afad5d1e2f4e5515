#include "io/tune_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "io/scenario.hpp"
#include "io/sweep_file.hpp"

namespace ofc::io {

namespace fs = std::filesystem;
using tuning::TuneParameter;
using tuning::TuneSpec;

std::vector<std::uint64_t> seed_list(const JsonNode& sd) {
  if (!sd.is_array() || sd.size() == 0) sd.fail("a non-empty array of non-negative integers");
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < sd.size(); ++i) {
    const long v = sd[i].integer();
    if (v < 0) sd[i].fail("a non-negative integer");
    out.push_back(static_cast<std::uint64_t>(v));
  }
  return out;
}

TuneParameter tune_parameter(const std::string& path, const JsonNode& node, const json& base) {
  TuneParameter p;
  p.path = path;
  if (!node.is_object()) node.fail("an object {\"min\": a, \"max\": b, \"log\": true, \"start\": x0, \"tie\": [paths]}");
  node.only_keys({"min", "max", "log", "start", "tie"});
  p.min = node["min"].number();
  p.max = node["max"].number();
  if (!(p.min < p.max))
    node["max"].fail("a number greater than min = " + node["min"].raw().dump() + " (bounds reversed or empty)");
  if (const auto l = node.get("log")) p.log = l->boolean();
  if (p.log && !(p.min > 0)) node["min"].fail("a positive number (log-scale parameter)");
  if (const auto s = node.get("start")) {
    p.start = s->number();
  } else {
    const std::optional<double> v = number_at_path(base, path);
    if (!v) node.fail("a `start`: the base scenario holds no single number at " + path);
    p.start = *v;
  }
  if (p.start < p.min || p.start > p.max) {
    JsonNode at = node.has("start") ? node["start"] : node;
    at.fail("a start value within [min, max] = [" + node["min"].raw().dump() + ", " + node["max"].raw().dump() + "], got " +
            json(p.start).dump() + (node.has("start") ? "" : " (the base scenario's value)"));
  }
  if (const auto t = node.get("tie")) {
    if (!t->is_array()) t->fail("an array of dotted paths");
    for (std::size_t i = 0; i < t->size(); ++i) p.tie.push_back((*t)[i].string());
  }
  return p;
}

std::optional<double> number_at_path(const json& doc, const std::string& path) {
  const json* node = &doc;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) return std::nullopt;
      std::size_t idx = 0;
      try {
        idx = std::stoul(path.substr(i + 1, close - i - 1));
      } catch (const std::exception&) {
        return std::nullopt;
      }
      if (!node->is_array() || idx >= node->size()) return std::nullopt;
      node = &(*node)[idx];
      i = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    i = end == std::string::npos ? path.size() : end;
    if (node->is_number() && (key == "position" || key == "attitude")) continue;  // a gain as one number
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

TuneFile load_tune(const std::string& path) { return parse_tune(read_text_file(path), path); }

TuneFile parse_tune(const std::string& text, const std::string& path) {
  const json doc = parse_json_text(text, path);
  TuneFile file;
  TuneSpec& s = file.spec;
  s.file = path;
  const JsonNode root(doc, path);
  if (!root.is_object()) root.fail("a tune object");
  root.only_keys({"name", "description", "base", "parameters", "algorithm", "local_algorithm", "max_evals", "max_seconds",
                  "xtol_rel", "ftol_rel", "seed", "objective", "seeds", "holdout_seeds", "constraints", "constraint_method",
                  "fidelity"});
  s.name = root.has("name") ? root["name"].string() : fs::path(path).stem().string();
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos) root["name"].fail("a non-empty name without slashes");
  if (const auto d = root.get("description")) s.description = d->string();
  const auto [base_file, base_document] = read_base_scenario(path, root["base"].string());
  file.base_document = base_document;

  const JsonNode params = root["parameters"];
  if (!params.is_object() || params.raw().empty()) params.fail("an object {path: {\"min\": a, \"max\": b, ...}}");
  for (const std::string& k : ordered_keys(text, {"parameters"}))
    s.parameters.push_back(tune_parameter(k, params[k], base_document));

  s.algorithm = root["algorithm"].string();
  if (const auto l = root.get("local_algorithm")) s.local_algorithm = l->string();
  s.max_evals = root["max_evals"].integer();
  if (s.max_evals < 1) root["max_evals"].fail("a positive integer");
  if (const auto m = root.get("max_seconds")) s.max_seconds = m->positive();
  if (const auto x = root.get("xtol_rel")) s.xtol_rel = x->non_negative();
  if (const auto f = root.get("ftol_rel")) s.ftol_rel = f->non_negative();
  if (const auto sd = root.get("seed")) {
    const long v = sd->integer();
    if (v < 0) sd->fail("a non-negative integer");
    s.seed = static_cast<std::uint64_t>(v);
  }

  const JsonNode obj = root["objective"];
  if (!obj.is_object()) obj.fail("an object {\"weights\": {metric: weight}, \"aggregate\": \"mean\"}");
  obj.only_keys({"weights", "aggregate"});
  const JsonNode w = obj["weights"];
  if (!w.is_object() || w.raw().empty()) w.fail("an object {metric: weight} with at least one metric");
  for (const std::string& k : ordered_keys(text, {"objective", "weights"})) {
    if (!simulation::metric_index(k, true))
      throw InputError(path, w.path() + "." + k,
                       "unknown metric; expected one of rms_pos, max_pos, rms_att, max_att, final_pos, final_att, chatter, "
                       "and with an `actuator` block saturated, chatter_applied");
    s.objective.weights.emplace_back(k, w[k].non_negative());
  }
  if (const auto a = obj.get("aggregate")) {
    const std::string v = a->one_of({"mean", "p95", "max"});
    s.objective.aggregate = v == "mean"  ? simulation::Aggregate::mean
                            : v == "p95" ? simulation::Aggregate::p95
                                         : simulation::Aggregate::max;
  }

  if (const auto sd = root.get("seeds")) {
    s.seeds = seed_list(*sd);
  } else {
    const std::optional<double> base_seed = number_at_path(base_document, "sensor.seed");
    s.seeds.push_back(base_seed ? static_cast<std::uint64_t>(*base_seed) : 0);
  }
  if (const auto h = root.get("holdout_seeds")) {
    s.holdout_seeds = seed_list(*h);
  } else {
    const std::uint64_t last = *std::max_element(s.seeds.begin(), s.seeds.end());
    for (std::uint64_t k = 1; k <= 20; ++k) s.holdout_seeds.push_back(last + k);
  }

  if (const auto c = root.get("constraints")) {
    if (!c->is_object())
      c->fail("an object {\"stability_rho\": r, \"rho_max\": r, \"spectral_radius\": b, \"max_command\": b, \"saturated\": s}");
    c->only_keys({"stability_rho", "rho_max", "spectral_radius", "max_command", "saturated"});
    auto rho = [&](const char* key) -> std::optional<double> {
      if (!c->has(key)) return std::nullopt;
      const double r = (*c)[key].number();
      if (!(r > 0 && r < 1)) (*c)[key].fail("a number in (0, 1)");
      return r;
    };
    s.constraints.stability_rho = rho("stability_rho");
    s.constraints.rho_max = rho("rho_max");
    if (c->has("spectral_radius")) s.constraints.spectral_radius = (*c)["spectral_radius"].positive();
    if (c->has("max_command")) s.constraints.max_command = (*c)["max_command"].positive();
    if (c->has("saturated")) {
      const double v = (*c)["saturated"].non_negative();
      if (v > 1) (*c)["saturated"].fail("a fraction of samples in [0, 1]");
      s.constraints.saturated = v;
    }
  }
  if (const auto m = root.get("constraint_method")) {
    const std::string v = m->one_of({"auto", "native", "auglag", "penalty"});
    s.constraint_method = v == "native"    ? tuning::ConstraintMethod::native
                          : v == "auglag"  ? tuning::ConstraintMethod::auglag
                          : v == "penalty" ? tuning::ConstraintMethod::penalty
                                           : tuning::ConstraintMethod::automatic;
  }
  if (const auto f = root.get("fidelity")) {
    const std::string v = f->one_of({"simulated", "predicted", "two_stage"});
    s.fidelity = v == "predicted"   ? tuning::Fidelity::predicted
                 : v == "two_stage" ? tuning::Fidelity::two_stage
                                    : tuning::Fidelity::simulated;
  }
  for (const auto& p : s.parameters) s.base_values.push_back(number_at_path(base_document, p.path).value_or(p.start));
  s.base = parse_scenario(base_document, base_file);  // after the tune file's own keys, so theirs are reported first
  return file;
}

json with_tuned_values(const json& base_document, const TuneSpec& spec, const std::vector<double>& p) {
  json doc = base_document;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& par = spec.parameters[i];
    const std::string key = "parameters." + par.path;
    apply_override(doc, par.path, p[i], spec.base.has_position(), spec.file, key);
    for (const auto& t : par.tie) apply_override(doc, t, p[i], spec.base.has_position(), spec.file, key + ".tie");
  }
  return doc;
}

}  // namespace ofc::io
