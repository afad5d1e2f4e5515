#include "io/result_files.hpp"

#include "io/json_reader.hpp"
#include "io/output_file.hpp"
#include "io/prediction_json.hpp"

namespace ofc::io {

namespace {

json metrics_json(const simulation::RunResult& r, const std::string& version) {
  const auto& m = r.metrics;
  json j;
  if (m.has_position) {
    j["rms_pos"] = m.rms_pos;
    j["max_pos"] = m.max_pos;
    j["final_pos"] = m.final_pos;
  }
  j["rms_att"] = m.rms_att;
  j["max_att"] = m.max_att;
  j["final_att"] = m.final_att;
  j["chatter"] = m.chatter;
  if (m.has_actuator) {  // docs/reference/outputs.md: only with an `actuator` block
    j["saturated"] = m.saturated;
    j["chatter_applied"] = m.chatter_applied;
  }
  j["status"] = r.status;
  j["ofc_version"] = version;  // provenance: which ofc wrote these numbers
  return j;
}

}  // namespace

std::string metrics_json_text(const simulation::RunResult& r, const std::string& version, int indent) {
  return metrics_json(r, version).dump(indent);
}

void write_metrics_json(const std::string& path, const simulation::RunResult& r, const std::string& version) {
  write_atomically(path, [&](std::ostream& o) { o << metrics_json(r, version).dump(2) << "\n"; });
}

std::string check_json_text(const std::string& scenario_name, const stability::Analysis& r, const std::string& version) {
  json j;
  j["scenario"] = scenario_name;
  j["ofc_version"] = version;
  j["rho"] = r.conditions.rho;
  j["rho_max"] = r.rho_max.exists ? json(r.rho_max.rho) : json(nullptr);
  j["binding"] = stability::condition_name(r.rho_max.binding);
  for (int i = 0; i < 4; ++i) {
    const auto& B = r.conditions.B[i];
    j["B1" + std::to_string(i + 1)] = {{"lhs", B.lhs}, {"rhs", B.rhs}, {"margin", B.margin()}, {"holds", B.holds()}};
  }
  j["conditions_hold"] = r.conditions.all_hold();
  j["c_m"] = r.region.c_m;
  j["c_M"] = r.region.c_M;
  j["omega_radius"] = r.region.radius;
  j["initial_norm"] = r.initial_norm;
  j["initial_inside"] = r.inside();
  j["departures"] = json::array();
  for (const auto& d : r.departures) j["departures"].push_back({{"what", d.what}, {"certify", d.certify}});
  const auto& b = r.bounds;
  j["bounds"] = {{"M_m", b.M_m}, {"M_M", b.M_M}, {"C_M", b.C_M}, {"v_dM", b.v_dM}, {"poses", b.poses}, {"method", b.method}};
  const auto& g = r.eig;
  j["gain_eigenvalues"] = {{"lambda_dM", g.lambda_dM}, {"k_pm", g.k_pm}, {"k_pM", g.k_pM}, {"k_vm", g.k_vm},
                           {"k_vM", g.k_vM},           {"l_pm", g.l_pm}, {"l_vm", g.l_vm}};
  if (r.lin) {
    const auto& L = *r.lin;
    j["linearisation"] = {{"t_eq", L.t_eq},
                          {"dimension", L.dimension},
                          {"equilibrium_residual", L.residual},
                          {"max_real_part", L.max_real_part},
                          {"continuous_stable", L.max_real_part < 0}};
    if (L.sampled)
      j["linearisation"]["sampled"] = {
          {"period", L.period}, {"spectral_radius", L.spectral_radius}, {"stable", L.spectral_radius < 1}};
    if (L.has_actuator)
      j["linearisation"]["actuator"] = {{"delay", L.delay},
                                        {"commands_in_flight", L.delayed_commands},
                                        {"delay_limit", L.delay_limit ? json(*L.delay_limit) : json(nullptr)},
                                        {"delay_limit_searched_to", L.delay_limit_bound}};
  } else {
    j["linearisation"] = {{"error", r.lin_error}};
  }
  add_prediction(j, r);
  return j.dump(2) + "\n";
}

void write_check_json(const std::string& path, const std::string& scenario_name, const stability::Analysis& r,
                      const std::string& version) {
  const std::string text = check_json_text(scenario_name, r, version);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace ofc::io
