#include "io/design_file.hpp"

#include <algorithm>
#include <filesystem>

#include "io/scenario.hpp"
#include "io/sweep_file.hpp"
#include "io/tune_file.hpp"
#include "io/urdf_file.hpp"
#include "simulation/metric_table.hpp"

namespace ofc::io {

namespace fs = std::filesystem;
using design::Requirement;
using design::RequirementKind;

namespace {

/// A design parameter: [min, max] (log scale when min > 0: gains are scale parameters), or a
/// tune file's parameter object.
tuning::TuneParameter design_parameter(const std::string& path, const JsonNode& node, const json& base) {
  if (!node.is_array()) return tune_parameter(path, node, base);
  if (node.size() != 2) node.fail("[min, max], or an object {\"min\", \"max\", \"log\", \"start\", \"tie\"}");
  const double lo = node[0].number(), hi = node[1].number();
  json as_object = {{"min", lo}, {"max", hi}, {"log", lo > 0}};
  if (!(lo < hi)) node[1].fail("a number greater than min = " + node[0].raw().dump() + " (bounds reversed or empty)");
  return tune_parameter(path, JsonNode(as_object, node.file(), node.path()), base);
}

Requirement requirement(const JsonNode& node, const scenario::Scenario& base) {
  const bool has_position = base.has_position();
  Requirement r;
  r.key = node.path();
  if (!node.is_object()) node.fail("a requirement object {\"kind\": ..., ...}");
  const std::string kind = node["kind"].one_of(
      {"tracking", "torque_limit", "delay", "delay_margin", "disk_margin", "model_error", "chatter", "certificate"});
  if (kind == "tracking") {
    r.kind = RequirementKind::tracking;
    node.only_keys({"kind", "metric", "after", "max"});
    r.metric = node["metric"].string();
    const std::optional<std::size_t> k = simulation::metric_index(r.metric, true);
    if (!k)
      node["metric"].fail(
          "a metric: rms_pos, max_pos, rms_att, max_att, final_pos, final_att, chatter, saturated, chatter_applied");
    if (!has_position && simulation::metric_table(true)[*k].position_only())
      node["metric"].fail("an attitude metric: the base scenario has no position coordinates");
    if (const auto a = node.get("after")) {
      r.after = a->non_negative();
      if (r.metric.rfind("rms_", 0) != 0 && r.metric.rfind("max_", 0) != 0)
        (*a).fail("no `after` for " + r.metric + " (`after` applies to rms_pos, max_pos, rms_att and max_att)");
    }
    r.max = node["max"].positive();
  } else if (kind == "torque_limit") {
    r.kind = RequirementKind::torque_limit;
    node.only_keys({"kind", "limit", "saturated_max"});
    const JsonNode L = node["limit"];
    if (L.is_string()) {
      // "model": the plant model file's own limits, a URDF's <limit effort> per chain joint (a DH
      // robot file holds none).
      if (L.string() != "model") L.fail("a positive number, one per command channel, or \"model\" (the URDF's <limit effort>)");
      const std::string& model = base.system.model_path;
      if (!base.manipulator() || !is_urdf_path(model))
        L.fail(std::string("numbers: \"model\" reads a URDF's <limit effort>, and the base's ") +
               (base.manipulator() ? "robot file " + model + " is not a URDF (a DH robot file holds no torque limits)"
                                   : "system is not an arm with a model file"));
      r.limit = load_urdf(model).effort;
      r.limit_from_model = model;
      for (std::size_t i = 0; i < r.limit.size(); ++i)
        if (!(r.limit[i] > 0))
          L.fail("numbers: " + model + " gives joint " + std::to_string(i + 1) + " no positive <limit effort>");
    } else {
      r.limit = L.is_array() ? L.numbers() : std::vector<double>{L.number()};
    }
    if (r.limit.empty()) L.fail("a positive number, or one per command channel");
    for (std::size_t i = 0; i < r.limit.size(); ++i)
      if (!(r.limit[i] > 0)) (L.is_array() ? L[i] : L).fail("a positive limit");
    if (const auto s = node.get("saturated_max")) {
      r.saturated_max = s->non_negative();
      if (r.saturated_max > 1) s->fail("a fraction of samples in [0, 1]");
    }
  } else if (kind == "delay") {
    r.kind = RequirementKind::delay;
    node.only_keys({"kind", "delay"});
    r.delay = node["delay"].non_negative();
  } else if (kind == "delay_margin") {
    r.kind = RequirementKind::delay_margin;
    node.only_keys({"kind", "min"});
    r.min = node["min"].positive();
  } else if (kind == "model_error") {
    r.kind = RequirementKind::model_error;
    node.only_keys({"kind", "inertia_scale"});
    const std::vector<double> s = node["inertia_scale"].numbers(2);
    if (!(s[0] > 0 && s[0] <= 1 && s[1] >= 1)) node["inertia_scale"].fail("[low, high] with 0 < low <= 1 <= high");
    r.scale_low = s[0];
    r.scale_high = s[1];
  } else if (kind == "chatter") {
    r.kind = RequirementKind::chatter;
    node.only_keys({"kind", "max"});
    r.max = node["max"].positive();
  } else if (kind == "disk_margin") {
    r.kind = RequirementKind::disk_margin;
    node.only_keys({"kind", "min_alpha", "channels", "skew"});
    r.min_alpha = node["min_alpha"].positive();
    if (const auto c = node.get("channels")) r.disk_all_channels = c->one_of({"all", "each"}) == "all";
    if (const auto k = node.get("skew")) {
      r.skew = k->number();
      if (!(r.skew >= -1.0 && r.skew <= 1.0)) k->fail("a skew sigma in [-1, 1]");
    }
  } else {
    r.kind = RequirementKind::certificate;
    node.only_keys({"kind", "coordinates", "max", "noise_sigmas"});
    if (node.has("coordinates") != node.has("max"))
      node[node.has("max") ? "coordinates" : "max"].fail(
          "both `coordinates` and `max` (a bound on their l1 ultimate bound), or neither (the certificate exists)");
    if (const auto c = node.get("coordinates")) {
      const std::string b = c->one_of({"position", "attitude", "estimate"});
      r.certificate_block = b == "position"   ? design::CertificateBlock::position
                            : b == "attitude" ? design::CertificateBlock::attitude
                                              : design::CertificateBlock::estimate;
      if (b == "position" && !has_position) c->fail("attitude or estimate: the base scenario has no position coordinates");
      r.max = node["max"].positive();
    }
    if (const auto k = node.get("noise_sigmas")) r.noise_sigmas = k->positive();
  }
  return r;
}

}  // namespace

DesignFile load_design(const std::string& path) { return parse_design(read_text_file(path), path); }

DesignFile parse_design(const std::string& text, const std::string& path) {
  const json doc = parse_json_text(text, path);
  DesignFile file;
  design::DesignSpec& s = file.spec;
  s.file = path;
  const JsonNode root(doc, path);
  if (!root.is_object()) root.fail("a design object");
  root.only_keys({"name", "description", "base", "parameters", "requirements", "seeds", "budget", "seed"});
  s.name = root.has("name") ? root["name"].string() : fs::path(path).stem().string();
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos) root["name"].fail("a non-empty name without slashes");
  if (const auto d = root.get("description")) s.description = d->string();
  const auto [base_file, base_document] = read_base_scenario(path, root["base"].string());
  file.base_document = base_document;

  const JsonNode params = root["parameters"];
  if (!params.is_object() || params.raw().empty()) params.fail("an object {path: [min, max]}");
  for (const std::string& k : ordered_keys(text, {"parameters"}))
    s.parameters.push_back(design_parameter(k, params[k], base_document));

  s.base = parse_scenario(base_document, base_file);
  const JsonNode reqs = root["requirements"];
  if (!reqs.is_array() || reqs.size() == 0) reqs.fail("a non-empty array of requirements");
  bool limit = false, delay = false, model = false;
  for (std::size_t i = 0; i < reqs.size(); ++i) {
    Requirement r = requirement(reqs[i], s.base);
    auto once = [&](bool& seen, const char* what) {
      if (seen) reqs[i]["kind"].fail(std::string("at most one `") + what + "` requirement");
      seen = true;
    };
    if (r.kind == RequirementKind::torque_limit) once(limit, "torque_limit");
    if (r.kind == RequirementKind::delay) once(delay, "delay");
    if (r.kind == RequirementKind::model_error) once(model, "model_error");
    if ((r.kind == RequirementKind::torque_limit || r.kind == RequirementKind::delay || r.kind == RequirementKind::delay_margin ||
         r.kind == RequirementKind::disk_margin || r.kind == RequirementKind::certificate) &&
        !(s.base.period > 0))
      reqs[i]["kind"].fail(std::string("a kind for a continuous-time base: `") + design::name(r.kind) +
                           "` needs a sampled-data base scenario (sampling.period > 0)");
    if (r.kind == RequirementKind::certificate && !s.base.sensor.given)
      reqs[i]["kind"].fail(
          "a kind for this base: `certificate` bounds the error of the sensor's quantiser and noise, and the base "
          "scenario has no `sensor` block");
    s.requirements.push_back(std::move(r));
  }

  const std::optional<double> base_seed = number_at_path(base_document, "sensor.seed");
  if (const auto sd = root.get("seeds")) {
    if (!sd->is_object()) sd->fail("an object {\"search\": [seeds], \"verify\": [seeds]}");
    sd->only_keys({"search", "verify"});
    if (const auto a = sd->get("search")) s.search_seeds = seed_list(*a);
    if (const auto v = sd->get("verify")) s.verify_seeds = seed_list(*v);
  }
  if (s.search_seeds.empty()) s.search_seeds.push_back(base_seed ? static_cast<std::uint64_t>(*base_seed) : 0);
  if (s.verify_seeds.empty()) {
    const std::uint64_t last = *std::max_element(s.search_seeds.begin(), s.search_seeds.end());
    for (std::uint64_t k = 1; k <= 8; ++k) s.verify_seeds.push_back(last + 100 + k);
  }
  if (const auto b = root.get("budget")) {
    if (!b->is_object()) b->fail("an object {\"evaluations\": N, \"seconds\": S}");
    b->only_keys({"evaluations", "seconds"});
    if (const auto e = b->get("evaluations")) {
      s.budget.evaluations = e->integer();
      if (s.budget.evaluations < 1) e->fail("a positive integer");
    }
    if (const auto t = b->get("seconds")) s.budget.seconds = t->positive();
  }
  if (const auto sd = root.get("seed")) {
    const long v = sd->integer();
    if (v < 0) sd->fail("a non-negative integer");
    s.seed = static_cast<std::uint64_t>(v);
  }
  for (const auto& p : s.parameters) s.base_values.push_back(number_at_path(base_document, p.path).value_or(p.start));
  return file;
}

}  // namespace ofc::io
