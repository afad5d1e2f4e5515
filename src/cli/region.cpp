// `ofc region`: the largest converging initial error zeta(0) (33) along seeded directions, beside
// Theorem 1's Omega_rho (B15)-(B16) from `check`. The work is campaign::radii_along.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "api/region_study.hpp"
#include "campaign/region.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "io/campaign_results.hpp"
#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"
#include "io/scenario.hpp"

namespace ofc::cli {

void add_region(CLI::App& app, RegionOptions& opt) {
  auto* sub = app.add_subcommand("region",
                                 "Largest converging initial error zeta(0) (33) along seeded directions, beside "
                                 "Theorem 1's region estimate Omega_rho (B15)-(B16)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file (output_feedback controller)")->required();
  sub->add_option("--directions", opt.directions,
                  "Number of directions of zeta(0), uniform on the unit sphere of R^{4p} (default 16)")
      ->check(CLI::PositiveNumber);
  sub->add_option_function<std::uint64_t>(
      "--seed", [&opt](std::uint64_t v) { opt.seed = v; }, "Seed of the directions (default: the scenario's sensor.seed)");
  sub->add_option("--tolerance", opt.tolerance,
                  "Converged: status ok and final ||x~_d|| [m], ||eps~_d||, ||e_e|| all below this (default 0.01)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--resolution", opt.resolution,
                  "Relative resolution of each radius: bisection stops at hi/lo <= 1 + this (default 0.05)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-scale", opt.min_scale, "Smallest ||zeta(0)|| tried (default 1e-3)")->check(CLI::PositiveNumber);
  sub->add_option("--max-scale", opt.max_scale, "Largest ||zeta(0)|| tried (default 10)")->check(CLI::PositiveNumber);
  sub->add_option_function<double>(
      "--t-final", [&opt](double v) { opt.t_final = v; }, "Override simulation.t_final [s] of every run");
  sub->add_option("--csv", opt.csv, "Per-direction CSV (default results/<name>_region.csv)");
  sub->add_option("--json", opt.json, "Summary JSON (default results/<name>_region.json)");
  sub->add_option("--slice", opt.slice, "Two 1-based components I,J of zeta for the 2-D slice (default: e_d[1], sigma_d[1])");
  sub->add_option("--slice-directions", opt.slice_directions, "Directions in the slice plane (default 16; 0: no slice)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--slice-csv", opt.slice_csv, "Slice CSV (default results/<name>_region_slice.csv)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", opt.quiet, "Print only the summary (and no progress line)");
  add_progress_flag(sub, opt.progress);
}

namespace {

std::string num(double v) { return io::significant(v, 5); }

std::pair<int, int> parse_slice(const std::string& text, int K) {
  const std::string what = "expected two component indices I,J with 1 <= I, J <= " + std::to_string(K) + " and I != J";
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw InputError("--slice", text, what);
  int i = 0, j = 0;
  try {
    std::size_t a = 0, b = 0;
    i = std::stoi(text.substr(0, comma), &a);
    j = std::stoi(text.substr(comma + 1), &b);
    if (a != comma || b != text.size() - comma - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError("--slice", text, what);
  }
  if (i < 1 || j < 1 || i > K || j > K || i == j) throw InputError("--slice", text, what);
  return {i - 1, j - 1};
}

/// The study's summary on the terminal.
void print_region(const RegionOptions& opt, const io::RegionReport& r, const io::RegionFiles& files) {
  const campaign::RadiusSummary s = campaign::summarise(r.radii);
  if (!opt.quiet)
    for (std::size_t k = 0; k < r.radii.size(); ++k)
      std::cout << "  direction " << std::setw(3) << k + 1 << ": radius " << std::setw(10) << num(r.radii[k].radius)
                << (r.radii[k].capped ? " (capped: " : " (") << r.radii[k].reason << ")\n";
  std::cout << "radius of convergence over " << r.radii.size() << " directions: min " << num(s.min) << ", median "
            << num(s.median) << ", max " << num(s.max) << "\n";
  if (std::isfinite(r.theorem_radius))
    std::cout << "Theorem 1's Omega_rho radius (rho = " << num(*r.rho) << "): " << num(r.theorem_radius)
              << "; min / theorem = " << num(s.min / r.theorem_radius)
              << ", median / theorem = " << num(s.median / r.theorem_radius) << "\n";
  else
    std::cout << "Theorem 1's Omega_rho: none ((B11)-(B14) hold at no rho)\n";
  std::cout << "wrote " << files.csv << ", " << files.json << (r.slice.empty() ? std::string() : ", " + files.slice_csv) << "\n";
}

}  // namespace

int run_region(const RegionOptions& opt) {
  scenario::Scenario sc = io::load_scenario(opt.scenario);
  if (opt.t_final && !(*opt.t_final > 0)) throw InputError("--t-final", std::to_string(*opt.t_final), "expected a positive time");
  if (!(opt.min_scale < opt.max_scale))
    throw InputError("--min-scale", num(opt.min_scale), "expected less than --max-scale (" + num(opt.max_scale) + ")");
  api::RegionRequest q;
  q.directions = opt.directions;
  q.seed = opt.seed;
  q.tolerance = opt.tolerance;
  q.resolution = opt.resolution;
  q.min_scale = opt.min_scale;
  q.max_scale = opt.max_scale;
  q.t_final = opt.t_final;
  q.slice_directions = opt.slice_directions;
  q.jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  api::RegionStudy study(std::move(sc), opt.scenario, q);
  const int K = study.dimension();
  if (!opt.slice.empty()) {
    const auto [si, sj] = parse_slice(opt.slice, K);
    study.set_slice(si, sj);
  }
  const scenario::Scenario& s = study.scenario();
  const io::RegionFiles files{opt.csv.empty() ? "results/" + s.name + "_region.csv" : opt.csv,
                              opt.json.empty() ? "results/" + s.name + "_region.json" : opt.json,
                              opt.slice_csv.empty() ? "results/" + s.name + "_region_slice.csv" : opt.slice_csv};
  io::check_writable(files.csv);
  io::check_writable(files.json);
  if (opt.slice_directions > 0) io::check_writable(files.slice_csv);
  const std::atomic<bool>& stop = install_interrupt_handlers();
  const campaign::RegionOptions& ro = study.report().options;
  std::cout << "ofc region: " << s.name << " (" << s.file << "), " << opt.directions << " directions of zeta(0) in R^" << K
            << ", seed " << study.report().seed << "\n"
            << "  converged: status ok and final ||x~_d||, ||eps~_d||, ||e_e|| < " << num(ro.tolerance)
            << " at t_final = " << num(study.t_final()) << " s; scales " << num(ro.min_scale) << " .. " << num(ro.max_scale)
            << " (and |eps~| <= 1), relative resolution " << num(ro.resolution) << "\n";
  ProgressLine line("region", opt.quiet, opt.progress);
  Counter progress(line, "directions", opt.directions);
  const bool complete = study.run(
      stop, [&] { progress.run(); }, [&](long) { progress.item(); },
      [&] { progress.next("slice directions", opt.slice_directions); });
  if (!complete) {
    std::cout << "interrupted: nothing written\n";
    return interrupt_status();
  }
  line.finish();
  io::write_region_files(files, study.report());
  print_region(opt, study.report(), files);
  return campaign::summarise(study.report().radii).max > 0 ? 0 : 1;
}

}  // namespace ofc::cli
