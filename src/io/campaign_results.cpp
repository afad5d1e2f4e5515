#include "io/campaign_results.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace ofc::io {

namespace {

/// A CSV field without its separators (reasons are free text).
std::string csv_text(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n') c = ';';
  return s;
}

/// JSON has no NaN or infinity: those are written as null.
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

json metrics_json(const simulation::Metrics& m) {
  json j;
  j["rms_pos"] = m.has_position ? json(m.rms_pos) : json(nullptr);
  j["rms_att"] = m.rms_att;
  j["chatter"] = m.chatter;
  j["final_pos"] = m.has_position ? json(m.final_pos) : json(nullptr);
  j["final_att"] = m.final_att;
  return j;
}

}  // namespace

RegionTexts region_texts(const RegionFiles& files, const RegionReport& r) {
  RegionTexts t;
  const std::size_t K = r.labels.size();
  {
    std::ostringstream o;
    o << "direction,radius,capped,reason";
    for (std::size_t k = 1; k <= K; ++k) o << ",d_" << k;
    o << "\n";
    for (std::size_t k = 0; k < r.radii.size(); ++k) {
      o << k + 1 << "," << format_double(r.radii[k].radius) << "," << (r.radii[k].capped ? 1 : 0) << ","
        << csv_text(r.radii[k].reason);
      for (double x : r.direction_vectors[k]) o << "," << format_double(x);
      o << "\n";
    }
    t.csv = o.str();
  }
  const int n = static_cast<int>(r.slice.size());
  if (n > 0) {
    std::ostringstream o;
    o << "angle,radius,x,y\n";
    for (int k = 0; k < n; ++k) {
      const double ang = 2.0 * M_PI * k / n, rad = r.slice[k].radius;
      o << format_double(ang) << "," << format_double(rad) << "," << format_double(rad * std::cos(ang)) << ","
        << format_double(rad * std::sin(ang)) << "\n";
    }
    t.slice_csv = o.str();
  }
  const campaign::RadiusSummary s = campaign::summarise(r.radii);
  json j;
  j["ofc_version"] = r.version;
  j["scenario"] = r.scenario_file;
  j["name"] = r.name;
  j["directions"] = r.directions;
  j["seed"] = r.seed;
  j["tolerance"] = r.options.tolerance;
  j["resolution"] = r.options.resolution;
  j["min_scale"] = r.options.min_scale;
  j["max_scale"] = r.options.max_scale;
  j["t_final"] = r.t_final;
  j["theorem_radius"] = number_or_null(r.theorem_radius);
  j["rho"] = r.rho ? json(*r.rho) : json(nullptr);
  j["initial_norm"] = r.initial_norm;
  j["min"] = s.min;
  j["median"] = s.median;
  j["max"] = s.max;
  j["capped"] = std::count_if(r.radii.begin(), r.radii.end(), [](const auto& x) { return x.capped; });
  j["labels"] = r.labels;
  if (!files.csv.empty()) j["csv"] = file_name(files.csv);
  if (n > 0) {
    j["slice"] = {{"components", {r.slice_i + 1, r.slice_j + 1}}, {"labels", {r.labels[r.slice_i], r.labels[r.slice_j]}}};
    if (!files.slice_csv.empty()) j["slice"]["csv"] = file_name(files.slice_csv);
  } else {
    j["slice"] = nullptr;
  }
  t.json = j.dump(2) + "\n";
  return t;
}

void write_region_files(const RegionFiles& files, const RegionReport& r) {
  const RegionTexts t = region_texts(files, r);
  write_atomically(files.csv, [&](std::ostream& o) { o << t.csv; });
  if (!r.slice.empty()) write_atomically(files.slice_csv, [&](std::ostream& o) { o << t.slice_csv; });
  write_atomically(files.json, [&](std::ostream& o) { o << t.json; });
}

MarginsTexts margins_texts(const MarginsFiles& files, const MarginsReport& r) {
  MarginsTexts t;
  {
    std::ostringstream o;
    o << "stress,direction,nominal,limit,bound_hit,binding_metric,reason,resolution\n";
    for (const auto& m : r.rows)
      o << campaign::stress_name(m.stress) << "," << campaign::name(m.stress.direction) << "," << format_double(m.stress.nominal)
        << "," << format_double(m.limit) << "," << (m.bound_hit ? 1 : 0) << "," << m.binding_metric << "," << csv_text(m.reason)
        << "," << format_double(m.resolution) << "\n";
    t.csv = o.str();
  }
  {
    std::ostringstream o;
    o << "stress,value,seed,status,rms_pos,rms_att,chatter,meets_bound\n";
    for (const auto& m : r.rows)
      for (const auto& p : m.points)
        o << campaign::stress_name(m.stress) << "," << format_double(p.value) << "," << p.seed << "," << csv_text(p.status) << ","
          << (p.metrics.has_position ? format_double(p.metrics.rms_pos) : "") << "," << format_double(p.metrics.rms_att) << ","
          << format_double(p.metrics.chatter) << "," << (p.meets ? 1 : 0) << "\n";
    t.curves = o.str();
  }
  json j;
  j["ofc_version"] = r.version;
  j["scenario"] = r.scenario_file;
  j["name"] = r.name;
  j["rms_factor"] = r.options.rms_factor;
  j["seeds"] = r.options.seeds;
  j["resolution"] = r.options.resolution;
  j["t_final"] = r.t_final;
  j["nominal"] = metrics_json(r.nominal.metrics);
  j["nominal"]["status"] = r.nominal.status;
  if (!files.csv.empty()) j["csv"] = file_name(files.csv);
  if (!files.curves.empty()) j["curves_csv"] = file_name(files.curves);
  json table = json::array();
  for (const auto& m : r.rows)
    table.push_back({{"stress", campaign::stress_name(m.stress)},
                     {"direction", campaign::name(m.stress.direction)},
                     {"nominal", m.stress.nominal},
                     {"limit", number_or_null(m.limit)},
                     {"bound_hit", m.bound_hit},
                     {"binding_metric", m.binding_metric},
                     {"reason", m.reason},
                     {"resolution", m.resolution}});
  j["table"] = table;
  if (r.lin)
    j["spectral_radius_period_limit"] = {{"lo", r.lin->lo},
                                         {"hi", r.lin->hi},
                                         {"period", 0.5 * (r.lin->lo + r.lin->hi)},
                                         {"spectral_radius_at_nominal", r.lin->spectral_radius_nominal}};
  else
    j["spectral_radius_period_limit"] = nullptr;
  if (!r.lin_error.empty()) j["spectral_radius_error"] = r.lin_error;
  if (r.lin_delay)
    j["spectral_radius_delay_limit"] = {{"delay", r.lin_delay->limit ? json(*r.lin_delay->limit) : json(nullptr)},
                                        {"searched_to", r.lin_delay->searched_to},
                                        {"stable_without_delay", r.lin_delay->stable_without_delay}};
  if (!r.lin_delay_error.empty()) j["spectral_radius_delay_error"] = r.lin_delay_error;
  t.json = j.dump(2) + "\n";
  return t;
}

void write_margins_files(const MarginsFiles& files, const MarginsReport& r) {
  const MarginsTexts t = margins_texts(files, r);
  write_atomically(files.csv, [&](std::ostream& o) { o << t.csv; });
  write_atomically(files.curves, [&](std::ostream& o) { o << t.curves; });
  write_atomically(files.json, [&](std::ostream& o) { o << t.json; });
}

}  // namespace ofc::io
