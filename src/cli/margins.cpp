// `ofc margins`: each stress alone from the nominal scenario to the value at which the run stops
// meeting the tracking bound, and the linearisation's sampling-period limit beside the simulated
// one. The work is campaign::margins.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "api/margins_study.hpp"
#include "campaign/margins.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "io/campaign_results.hpp"
#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"
#include "io/scenario.hpp"

namespace ofc::cli {

void add_margins(CLI::App& app, MarginsOptions& opt) {
  auto* sub = app.add_subcommand("margins",
                                 "For each stress alone (model error, noise, quantisation, sampling period, arm "
                                 "friction) the limit at which the run stops meeting a tracking bound");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file")->required();
  sub->add_option("--csv", opt.csv, "Table CSV (default results/<name>_margins.csv; every run in <stem>_curves.csv)");
  sub->add_option("--json", opt.json, "Summary JSON (default results/<name>_margins.json)");
  sub->add_option("--rms-factor", opt.rms_factor,
                  "Bound: status ok and rms_pos, rms_att at most this times the nominal run's (default 2)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--seeds", opt.seeds,
                  "Sensor seeds for the noise-dependent stresses: the scenario's seed and the next ones (default 3)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--resolution", opt.resolution, "Relative resolution of each limit (default 0.05)")->check(CLI::PositiveNumber);
  sub->add_option("--max-factor", opt.max_factor,
                  "Far end of the model/friction scale and gain stresses (1/F .. F), of T (x F), of the delay (+ F T) and of the "
                  "limit (1/F) (default 64)")
      ->check(CLI::Range(1.0 + 1e-9, 1e6));
  sub->add_option_function<double>(
      "--t-final", [&opt](double v) { opt.t_final = v; }, "Override simulation.t_final [s] of every run");
  sub->add_option("-j,--jobs", opt.jobs, "Threads: stresses run at once (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_option("--stress", opt.stresses,
                  "Only these stresses (repeatable): model_scale, noise_power, bits, period, friction, delay, limit, gain "
                  "(gain[i]: channel i alone, 0-based), each optionally /up or /down (default: every one that applies)")
      ->check([](const std::string& s) {
        try {
          campaign::parse_stress_choice(s);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  add_progress_flag(sub, opt.progress);
}

namespace {

std::string num(double v) { return io::significant(v, 5); }

std::string curves_path(const std::string& csv) {
  std::filesystem::path p(csv);
  return (p.parent_path() / (p.stem().string() + "_curves.csv")).string();
}

void print_table(const io::MarginsReport& r, double period, const io::MarginsFiles& files) {
  std::cout << "  stress        dir   nominal      limit        bound hit  binding   reason\n";
  for (const auto& m : r.rows)
    std::cout << "  " << std::left << std::setw(13) << campaign::stress_name(m.stress) << " " << std::setw(5)
              << campaign::name(m.stress.direction) << " " << std::setw(12) << num(m.stress.nominal) << " " << std::setw(12)
              << num(m.limit) << " " << std::setw(10) << (m.bound_hit ? "yes" : "no") << " " << std::setw(9) << m.binding_metric
              << " " << m.reason << "\n"
              << std::right;
  if (r.lin)
    std::cout << "linearised sampled spectral radius " << num(r.lin->spectral_radius_nominal) << " at T = " << num(period)
              << " s; crosses 1 between T = " << num(r.lin->lo) << " and " << num(r.lin->hi) << " s\n";
  else if (!r.lin_error.empty())
    std::cout << "linearised spectral-radius limit: not available (" << r.lin_error << ")\n";
  if (const auto& d = r.lin_delay) {
    std::cout << "linearised delay limit (spectral radius with the commands in flight): ";
    if (d->limit) std::cout << num(*d->limit) << " s (" << num(*d->limit / period) << " T)\n";
    else if (!d->stable_without_delay)
      std::cout << "none (not locally stable without a delay)\n";
    else
      std::cout << "beyond the " << num(d->searched_to) << " s searched\n";
  } else if (!r.lin_delay_error.empty()) {
    std::cout << "linearised delay limit: not available (" << r.lin_delay_error << ")\n";
  }
  std::cout << "wrote " << files.csv << ", " << files.curves << ", " << files.json << "\n";
}

}  // namespace

int run_margins(const MarginsOptions& opt) {
  scenario::Scenario sc = io::load_scenario(opt.scenario);
  if (opt.t_final && !(*opt.t_final > 0)) throw InputError("--t-final", num(*opt.t_final), "expected a positive time");
  const std::string csv = opt.csv.empty() ? "results/" + sc.name + "_margins.csv" : opt.csv;
  const io::MarginsFiles files{csv, curves_path(csv), opt.json.empty() ? "results/" + sc.name + "_margins.json" : opt.json};
  io::check_writable(files.csv);
  io::check_writable(files.curves);
  io::check_writable(files.json);

  api::MarginsRequest q;
  q.rms_factor = opt.rms_factor;
  q.seeds = opt.seeds;
  q.resolution = opt.resolution;
  q.max_factor = opt.max_factor;
  q.t_final = opt.t_final;
  q.stresses = opt.stresses;
  q.jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  api::MarginsStudy study(std::move(sc), opt.scenario, q);
  const scenario::Scenario& s = study.scenario();
  const campaign::NominalRun& nominal = study.report().nominal;
  const campaign::MarginsOptions& mo = study.report().options;
  std::cout << "ofc margins: " << s.name << " (" << s.file << ")\n  nominal run: " << nominal.status << ", rms_pos "
            << (nominal.metrics.has_position ? num(nominal.metrics.rms_pos) : "-") << ", rms_att " << num(nominal.metrics.rms_att)
            << ", chatter " << num(nominal.metrics.chatter) << "\n  bound: status ok and rms within " << num(mo.rms_factor)
            << "x the nominal's; noise-dependent stresses over " << mo.seeds.size() << " seeds from " << s.sensor.seed
            << "; relative resolution " << num(mo.resolution) << "\n";
  if (!study.nominal_ok()) {
    std::cout << "the nominal run fails: no margins\n";
    return 1;
  }
  const std::atomic<bool>& stop = install_interrupt_handlers();
  ProgressLine line("margins", false, opt.progress);
  Counter progress(line, "", 0, "steps over " + std::to_string(study.stress_count()) + " stresses");
  const bool complete = study.run(stop, [&](const std::string& stress, double v) { progress.run(stress + " at " + num(v)); });
  line.finish();
  if (!complete) {
    std::cout << "interrupted: nothing written\n";
    return interrupt_status();
  }
  io::write_margins_files(files, study.report());
  print_table(study.report(), s.period, files);
  return 0;
}

}  // namespace ofc::cli
