#include "io/certificate_json.hpp"

#include "io/output_file.hpp"

namespace ofc::io {

namespace {

using json = nlohmann::json;
using Block = stability::CoordinateBound::Block;

/// {"pos": [..], "att": [[..] per body], "est": [..]} of value(bound).
template <class Value>
json blocks(const stability::Certificate& c, Value value) {
  json pos = json::array(), att = json::array(), est = json::array();
  for (const auto& b : c.bounds) {
    if (b.block == Block::position) pos.push_back(value(b));
    if (b.block == Block::attitude) {
      while (static_cast<int>(att.size()) <= b.body) att.push_back(json::array());
      att[b.body].push_back(value(b));
    }
    if (b.block == Block::estimate) est.push_back(value(b));
  }
  json j;
  if (c.model.n_pos > 0) j["pos"] = pos;
  if (c.model.n_att > 0) j["att"] = att;
  if (c.model.n_est > 0) j["est"] = est;
  return j;
}

}  // namespace

json certificate_json(const stability::Certificate& c, std::optional<double> omega) {
  json j;
  const auto& M = c.model;
  json off;
  if (M.n_pos > 0) off["pos"] = M.offset_pos();
  if (M.n_att > 0) off["att"] = M.offset_att();
  if (M.n_est > 0) off["est"] = M.offset_est();
  j["fixed_point_offset"] = off;
  // e_j* per coordinate, in the bounds' layout (the bounds are on |e_j - e_j*|).
  j["fixed_point_errors"] = blocks(c, [&](const auto& b) {
    const int index = b.block == Block::position   ? b.component
                      : b.block == Block::attitude ? M.n_pos + 3 * b.body + b.component
                                                   : M.n_pos + M.n_att + b.component;
    return M.e(index);
  });
  j["fixed_point_residual"] = M.residual;
  j["spectral_radius"] = M.spectral_radius;
  j["dimension"] = M.A.rows();
  j["period"] = c.period;
  j["rest_time"] = c.rest_time;
  j["delay"] = c.delay;
  j["commands_in_flight"] = c.commands_in_flight;
  j["wbar"] = std::vector<double>(c.wbar.data(), c.wbar.data() + c.wbar.size());
  j["quantiser_step"] = std::vector<double>(c.q.data(), c.q.data() + c.q.size());
  j["noise_std"] = std::vector<double>(c.sigma.data(), c.sigma.data() + c.sigma.size());
  j["noise_sigmas"] = c.noise_sigmas;
  j["noise_probability"] = c.has_noise ? json(c.noise_probability) : json(nullptr);
  json l1 = blocks(c, [](const auto& b) { return b.l1.bound; });
  l1["tail"] = blocks(c, [](const auto& b) { return b.l1.tail; });
  l1["terms"] = blocks(c, [](const auto& b) { return b.l1.terms; });
  json el = blocks(c, [](const auto& b) { return b.ellipsoid; });
  el["gamma"] = c.ellipsoid.gamma;
  el["alpha"] = c.ellipsoid.alpha;
  el["exact_vertices"] = c.ellipsoid.exact_vertices;
  j["ultimate_bound"] = {{"l1", l1}, {"ellipsoid", el}};
  const auto& w = c.bounds[c.worst];
  j["adversarial"] = {{"block", w.block == Block::position   ? "pos"
                                : w.block == Block::attitude ? "att"
                                                             : "est"},
                      {"body", w.body},
                      {"component", w.component},
                      {"bound", w.l1.bound}};
  if (c.region) {
    const auto& r = *c.region;
    if (r.exists) {
      j["region"] = {{"level", r.level},         {"radius", r.radius}, {"radius_level_one", r.radius_at_one},
                     {"method", r.method},       {"points", r.points}, {"evaluations", r.evaluations},
                     {"lipschitz", r.lipschitz}, {"margin", r.margin}, {"remainder", r.remainder}};
      j["lambda"] = r.lambda;
      j["mu"] = r.mu;
    } else {
      j["region"] = {{"error", r.reason}, {"method", r.method}, {"radius_level_one", r.radius_at_one}};
    }
    j["region"]["omega_rho_radius"] = omega ? json(*omega) : json(nullptr);
  }
  json outside = json::array();
  if (c.saturation_outside) outside.push_back("actuator limit / rate limit (saturation)");
  if (c.has_noise) outside.push_back("noise beyond K sigma (probability per sample and channel 1 - noise_probability)");
  outside.push_back("the motion before rest_time (the certificate is for the loop at rest)");
  j["outside"] = outside;
  return j;
}

std::string certificate_json_text(const std::string& name, const stability::Certificate& c, std::optional<double> omega,
                                  const std::string& version) {
  json j = certificate_json(c, omega);
  j["scenario"] = name;
  j["ofc_version"] = version;
  return j.dump(2) + "\n";
}

void write_certificate_json(const std::string& path, const std::string& name, const stability::Certificate& c,
                            std::optional<double> omega, const std::string& version) {
  const std::string text = certificate_json_text(name, c, omega, version);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace ofc::io
