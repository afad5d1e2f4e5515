#include "io/loop_json.hpp"

#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace ofc::io {

namespace {

json value_or_null(const stability::MarginValue& m) { return m.value ? json(*m.value) : json(nullptr); }
json frequency_or_null(const stability::MarginValue& m) { return m.value ? json(m.frequency) : json(nullptr); }
json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

std::string loop_json_text(const std::string& scenario_name, const stability::LoopAnalysis& a, const std::string& version) {
  json j;
  j["scenario"] = scenario_name;
  j["ofc_version"] = version;
  j["period"] = a.period;
  j["delay"] = a.delay;
  j["spectral_radius"] = a.spectral_radius;
  j["stable"] = a.stable;
  j["skew"] = a.skew;
  json channels = json::array();
  for (const auto& c : a.per_channel) {
    channels.push_back({{"gain_margin", {value_or_null(c.gain_low), value_or_null(c.gain_high)}},
                        {"gain_margin_frequency", {frequency_or_null(c.gain_low), frequency_or_null(c.gain_high)}},
                        {"phase_margin", value_or_null(c.phase)},
                        {"phase_margin_frequency", frequency_or_null(c.phase)},
                        {"delay_margin", value_or_null(c.delay)},
                        {"delay_margin_frequency", frequency_or_null(c.delay)},
                        {"disk",
                         {{"alpha", c.disk_alpha},
                          {"gain", {c.disk.gain_min, optional_json(c.disk.gain_max)}},
                          {"phase", c.disk.phase},
                          {"frequency", c.disk_frequency}}}});
  }
  j["channels"] = channels;
  if (a.all) {
    const auto& d = *a.all;
    json delta = json::array(), factor = json::array();
    for (Eigen::Index i = 0; i < d.delta.size(); ++i) {
      delta.push_back({d.delta(i).real(), d.delta(i).imag()});
      factor.push_back({d.factor(i).real(), d.factor(i).imag()});
    }
    j["all"] = {{"disk",
                 {{"alpha_upper", d.alpha_upper},
                  {"alpha_lower", d.alpha_lower},
                  {"gain", {d.disk.gain_min, optional_json(d.disk.gain_max)}},
                  {"phase", d.disk.phase},
                  {"frequency", d.frequency},
                  {"perturbation", delta},
                  {"perturbation_factor", factor},
                  {"perturbation_check", d.check_distance}}}};
  } else {
    j["all"] = nullptr;
  }
  j["delay_margin_exact"] = optional_json(a.delay_exact.extra);
  return j.dump(2) + "\n";
}

void write_loop_json(const std::string& path, const std::string& scenario_name, const stability::LoopAnalysis& a,
                     const std::string& version) {
  const std::string text = loop_json_text(scenario_name, a, version);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

void write_loop_csv(const std::string& path, const stability::LoopAnalysis& a) {
  std::vector<double> data;
  for (const auto& r : stability::loop_csv_rows(a)) data.insert(data.end(), r.begin(), r.end());
  write_csv(path, stability::loop_csv_columns(a.channels), data);
}

}  // namespace ofc::io
