// `ofc margins`: each stress alone from the nominal scenario to the value at which the run stops
// meeting the tracking bound, and the linearisation's sampling-period limit beside the simulated
// one. The work is campaign::margins.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "campaign/margins.hpp"
#include "cli/commands.hpp"
#include "cli/report_format.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "io/input_error.hpp"
#include "io/output_file.hpp"

namespace ofc::cli {

void add_margins(CLI::App& app, MarginsOptions& opt) {
  auto* sub = app.add_subcommand("margins", "For each stress alone (model error, noise, quantisation, sampling period, arm "
                                            "friction) the limit at which the run stops meeting a tracking bound");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file")->required();
  sub->add_option("--csv", opt.csv, "Table CSV (default results/<name>_margins.csv; every run in <stem>_curves.csv)");
  sub->add_option("--json", opt.json, "Summary JSON (default results/<name>_margins.json)");
  sub->add_option("--rms-factor", opt.rms_factor, "Bound: status ok and rms_pos, rms_att at most this times the nominal run's (default 2)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--seeds", opt.seeds, "Sensor seeds for the noise-dependent stresses: the scenario's seed and the next ones (default 3)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--resolution", opt.resolution, "Relative resolution of each limit (default 0.05)")->check(CLI::PositiveNumber);
  sub->add_option("--max-factor", opt.max_factor, "Far end of the model/friction scale stresses (1/F .. F) and of T (x F) (default 64)")
      ->check(CLI::Range(1.0 + 1e-9, 1e6));
  sub->add_option_function<double>("--t-final", [&opt](double v) { opt.t_final = v; }, "Override simulation.t_final [s] of every run");
  sub->add_option("-j,--jobs", opt.jobs, "Threads: stresses run at once (default: all cores)")->check(CLI::PositiveNumber);
  add_progress_flag(sub, opt.progress);
}

namespace {

using nlohmann::json;

std::string num(double v) { return num5(v); }

std::string csv_text(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n') c = ';';
  return s;
}

json metrics_json(const simulation::Metrics& m) {
  json j;
  j["rms_pos"] = m.has_position ? json(m.rms_pos) : json(nullptr);
  j["rms_att"] = m.rms_att;
  j["chatter"] = m.chatter;
  j["final_pos"] = m.has_position ? json(m.final_pos) : json(nullptr);
  j["final_att"] = m.final_att;
  return j;
}

std::string curves_path(const std::string& csv) {
  std::filesystem::path p(csv);
  return (p.parent_path() / (p.stem().string() + "_curves.csv")).string();
}

}  // namespace

int run_margins(const MarginsOptions& opt) {
  io::Scenario sc = io::load_scenario(opt.scenario);
  if (opt.t_final) {
    if (!(*opt.t_final > 0)) throw io::InputError("--t-final", num(*opt.t_final), "expected a positive time");
    sc.simulation.t_final = *opt.t_final;
  }
  const std::string csv = opt.csv.empty() ? "results/" + sc.name + "_margins.csv" : opt.csv;
  const std::string curves = curves_path(csv);
  const std::string json_path = opt.json.empty() ? "results/" + sc.name + "_margins.json" : opt.json;
  io::check_writable(csv);
  io::check_writable(curves);
  io::check_writable(json_path);

  campaign::MarginsOptions mo;
  mo.rms_factor = opt.rms_factor;
  mo.resolution = opt.resolution;
  mo.max_factor = opt.max_factor;
  for (int k = 0; k < opt.seeds; ++k) mo.seeds.push_back(sc.sensor.seed + static_cast<std::uint64_t>(k));
  mo.jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  const campaign::NominalRun nominal = campaign::nominal_run(sc);
  std::cout << "ofc margins: " << sc.name << " (" << sc.file << ")\n  nominal run: " << nominal.status
            << ", rms_pos " << (nominal.metrics.has_position ? num(nominal.metrics.rms_pos) : "-") << ", rms_att "
            << num(nominal.metrics.rms_att) << ", chatter " << num(nominal.metrics.chatter) << "\n  bound: status ok and rms within "
            << num(mo.rms_factor) << "x the nominal's; noise-dependent stresses over " << mo.seeds.size()
            << " seeds from " << sc.sensor.seed << "; relative resolution " << num(mo.resolution) << "\n";
  if (nominal.status != "ok") {
    std::cout << "the nominal run fails: no margins\n";
    return 1;
  }
  const std::atomic<bool>& stop = install_interrupt_handlers();
  ProgressLine line("margins", false, opt.progress);
  Counter progress(line, "", 0, "steps over " + std::to_string(campaign::stresses_for(sc, mo).size()) + " stresses");
  mo.on_step = [&](const std::string& stress, double v) { progress.run(stress + " at " + num(v)); };
  const auto rows = campaign::margins(sc, nominal, mo, stop);
  line.finish();
  const std::size_t expected = campaign::stresses_for(sc, mo).size();
  if (rows.size() < expected) {
    std::cout << "interrupted: nothing written\n";
    return interrupt_status();
  }
  std::string lin_error;
  // Initialised where declared: assigning into an empty optional made gcc 12 warn -Wmaybe-uninitialized.
  const std::optional<campaign::PeriodLimit> lin = [&]() -> std::optional<campaign::PeriodLimit> {
    try {
      return campaign::spectral_radius_period_limit(sc);
    } catch (const std::exception& e) {
      lin_error = e.what();
      return std::nullopt;
    }
  }();

  io::write_atomically(csv, [&](std::ostream& o) {
    o << "stress,direction,nominal,limit,bound_hit,binding_metric,reason,resolution\n";
    for (const auto& r : rows)
      o << r.stress.name << "," << r.stress.direction << "," << io::format_double(r.stress.nominal) << ","
        << io::format_double(r.limit) << "," << (r.bound_hit ? 1 : 0) << "," << r.binding_metric << "," << csv_text(r.reason)
        << "," << io::format_double(r.resolution) << "\n";
  });
  io::write_atomically(curves, [&](std::ostream& o) {
    o << "stress,value,seed,status,rms_pos,rms_att,chatter,meets_bound\n";
    for (const auto& r : rows)
      for (const auto& p : r.points)
        o << r.stress.name << "," << io::format_double(p.value) << "," << p.seed << "," << csv_text(p.status) << ","
          << (p.metrics.has_position ? io::format_double(p.metrics.rms_pos) : "") << "," << io::format_double(p.metrics.rms_att)
          << "," << io::format_double(p.metrics.chatter) << "," << (p.meets ? 1 : 0) << "\n";
  });
  json j;
  j["ofc_version"] = OFC_VERSION;
  j["scenario"] = opt.scenario;
  j["name"] = sc.name;
  j["rms_factor"] = mo.rms_factor;
  j["seeds"] = mo.seeds;
  j["resolution"] = mo.resolution;
  j["t_final"] = sc.simulation.t_final.value_or(sc.trajectory.duration + 1.0);
  j["nominal"] = metrics_json(nominal.metrics);
  j["nominal"]["status"] = nominal.status;
  j["csv"] = std::filesystem::path(csv).filename().string();
  j["curves_csv"] = std::filesystem::path(curves).filename().string();
  json table = json::array();
  for (const auto& r : rows)
    table.push_back({{"stress", r.stress.name}, {"direction", r.stress.direction}, {"nominal", r.stress.nominal},
                     {"limit", number_or_null(r.limit)}, {"bound_hit", r.bound_hit}, {"binding_metric", r.binding_metric},
                     {"reason", r.reason}, {"resolution", r.resolution}});
  j["table"] = table;
  if (lin)
    j["spectral_radius_period_limit"] = {{"lo", lin->lo}, {"hi", lin->hi}, {"period", 0.5 * (lin->lo + lin->hi)},
                                         {"spectral_radius_at_nominal", lin->spectral_radius_nominal}};
  else
    j["spectral_radius_period_limit"] = nullptr;
  if (!lin_error.empty()) j["spectral_radius_error"] = lin_error;
  io::write_atomically(json_path, [&](std::ostream& o) { o << j.dump(2) << "\n"; });

  std::cout << "  stress        dir   nominal      limit        bound hit  binding   reason\n";
  for (const auto& r : rows)
    std::cout << "  " << std::left << std::setw(13) << r.stress.name << " " << std::setw(5) << r.stress.direction << " "
              << std::setw(12) << num(r.stress.nominal) << " " << std::setw(12) << num(r.limit) << " " << std::setw(10)
              << (r.bound_hit ? "yes" : "no") << " " << std::setw(9) << r.binding_metric << " " << r.reason << "\n"
              << std::right;
  if (lin)
    std::cout << "linearised sampled spectral radius " << num(lin->spectral_radius_nominal) << " at T = " << num(sc.period)
              << " s; crosses 1 between T = " << num(lin->lo) << " and " << num(lin->hi) << " s\n";
  else if (!lin_error.empty())
    std::cout << "linearised spectral-radius limit: not available (" << lin_error << ")\n";
  std::cout << "wrote " << csv << ", " << curves << ", " << json_path << "\n";
  return 0;
}

}  // namespace ofc::cli
