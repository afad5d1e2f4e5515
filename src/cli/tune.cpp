// `ofc tune`: NLopt over J(p) of a tune file (docs/reference/tune.md), then the tuned scenario, a CSV of every
// evaluation, and a report of the best feasible point against the base gains on the search and
// the held-out seeds, with Theorem 1's verdict for the tuned gains. `--pareto K`: K tunings over
// chatter weights and the error-vs-chatter front (tuning/pareto.hpp).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "api/tune_stages.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "cli/version.hpp"
#include "io/csv_stream.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"
#include "io/scenario_edit.hpp"
#include "io/sweep_csv.hpp"
#include "io/tune_file.hpp"
#include "io/tune_results.hpp"
#include "simulation/metric_table.hpp"
#include "tuning/pareto.hpp"
#include "tuning/tuner.hpp"

namespace ofc::cli {

void add_tune(CLI::App& app, TuneOptions& opt) {
  auto* sub =
      app.add_subcommand("tune", "Tune parameters of a scenario with NLopt over J(p) on search seeds (docs/reference/tune.md)");
  sub->add_option("tune", opt.tune, "Tune JSON file")->required();
  sub->add_option("--out", opt.out, "Tuned scenario (default: results/<name>_tuned.json)");
  sub->add_option("--evaluations", opt.evaluations, "Every evaluation of J (default: results/<name>.evaluations.csv)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads per evaluation (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_option("--pareto", opt.pareto, "K tunings over chatter weights: the error-vs-chatter front")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--pareto-weights", opt.pareto_weights,
                  "LO,HI: the chatter weights of the front, log-spaced (default: the file's weight /8 and x8)")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--front", opt.front, "The front's CSV (default: results/<name>.front.csv)");
  sub->add_flag("-q,--quiet", opt.quiet, "No progress line");
  add_progress_flag(sub, opt.progress);
}

namespace {

std::string short_num(double x) { return io::significant(x, 4); }

/// The provenance a tuned scenario carries in its description (api::tuned_description).
std::string tuned_description(const tuning::TuneSpec& spec, const tuning::Evaluation& best, const tuning::TuneResult& r) {
  return api::tuned_description(spec, best, r, version_string());
}

/// A metric's column in the printed table: 12 characters, or its name and two spaces.
int column_width(const std::string& metric) { return std::max(12, static_cast<int>(metric.size()) + 2); }

void print_metrics_row(std::ostream& o, const std::string& label, const tuning::Evaluation& e,
                       const std::vector<std::string>& shown) {
  o << "  " << std::left << std::setw(22) << label << std::right;
  for (const auto& m : shown) {
    const std::size_t k = *simulation::metric_index(m, true);  // the actuator's metrics last, only with an actuator
    const std::optional<double> v = k < e.metrics.size() ? e.metrics[k] : std::nullopt;
    o << std::setw(column_width(m)) << (v ? short_num(*v) : "-");
  }
  o << std::setw(12) << short_num(e.J) << std::setw(8) << e.failed << "\n";
}

/// What a tuning prints before it starts: the problem and how its constraints reach NLopt.
void print_plan(const tuning::TuneSpec& spec, const tuning::Objective& J) {
  std::cout << spec.name << ": " << spec.parameters.size() << " parameters, " << spec.algorithm
            << (spec.local_algorithm.empty() ? "" : " then " + spec.local_algorithm) << ", max_evals " << spec.max_evals << ", "
            << spec.seeds.size() << " search seeds, " << spec.holdout_seeds.size() << " held-out seeds\n"
            << "constraints: " << tuning::constraint_handling(spec, spec.algorithm)
            << (spec.local_algorithm.empty() ? "" : " (polish " + tuning::constraint_handling(spec, spec.local_algorithm) + ")");
  for (const auto& g : J.constraint_names()) std::cout << (&g == &J.constraint_names().front() ? ": " : ", ") << g;
  std::cout << (J.constraint_names().empty() ? "" : ", every run ok") << "\n";
}

std::string verdict(const tuning::Evaluation& e) {
  return e.rho_max ? "rho_max " + short_num(*e.rho_max) + " (binding " + e.binding + ")"
                   : "(B11)-(B14) hold for no rho (" + e.binding + " fails)";
}

const char* aggregate_name(simulation::Aggregate a) {
  return a == simulation::Aggregate::mean ? "mean" : a == simulation::Aggregate::p95 ? "p95" : "max";
}

/// `path` with "_<k>" before its extension: results/x_tuned.json -> results/x_tuned_3.json.
std::string numbered(const std::string& path, std::size_t k) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.find_last_of('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (ext ? path.substr(0, dot) : path) + "_" + std::to_string(k) + (ext ? path.substr(dot) : "");
}

/// The progress line (cli/progress.hpp): on a terminal, or forced with --progress.
class Progress {
 public:
  Progress(bool quiet, bool forced, long max_evals) : line_("tune", quiet, forced), max_evals_(max_evals) {}
  void evaluation(std::size_t k, const tuning::Evaluation& e, bool improved, const std::string& prefix = "") {
    if (improved) best_J_ = e.J;
    char text[160];
    std::snprintf(text, sizeof text, "%s%zu/%ld evaluations, J %.4g%s, best feasible J %.4g", prefix.c_str(), k + 1, max_evals_,
                  e.J, e.feasible ? "" : " (infeasible)", best_J_);
    line_.update(text);
  }
  void restart() { best_J_ = HUGE_VAL; }
  void end() { line_.finish(); }

 private:
  ProgressLine line_;
  long max_evals_;
  double best_J_ = HUGE_VAL;
};

/// Output paths of a tuning, defaults under results/.
struct Outputs {
  std::string scenario, evaluations, front;
};

Outputs outputs(const TuneOptions& opt, const tuning::TuneSpec& spec) {
  return {opt.out.empty() ? "results/" + spec.name + "_tuned.json" : opt.out,
          opt.evaluations.empty() ? "results/" + spec.name + ".evaluations.csv" : opt.evaluations,
          opt.front.empty() ? "results/" + spec.name + ".front.csv" : opt.front};
}

/// The metrics table of the best point against the base gains, search and held-out seeds.
void print_comparison(const tuning::Objective& J, const tuning::Evaluation& best) {
  const tuning::TuneSpec& spec = J.spec();
  const tuning::Evaluation base_search = J.evaluate_base(spec.seeds);
  const tuning::Evaluation base_hold = J.evaluate_base(spec.holdout_seeds);
  const tuning::Evaluation best_hold = J.evaluate(best.p, spec.holdout_seeds);
  std::vector<std::string> shown;
  for (const auto& [m, w] : spec.objective.weights) shown.push_back(m);
  for (const char* m : {"rms_att", "chatter"})
    if (std::find(shown.begin(), shown.end(), m) == shown.end()) shown.push_back(m);
  if (J.has_actuator() && std::find(shown.begin(), shown.end(), "saturated") == shown.end()) shown.push_back("saturated");
  std::cout << "\nmetrics (" << aggregate_name(spec.objective.aggregate) << " over seeds):\n  " << std::setw(22) << "";
  for (const auto& m : shown) std::cout << std::setw(column_width(m)) << m;
  std::cout << std::setw(12) << "J" << std::setw(8) << "failed"
            << "\n";
  const std::string ns = std::to_string(spec.seeds.size()), nh = std::to_string(spec.holdout_seeds.size());
  print_metrics_row(std::cout, "base, " + ns + " search", base_search, shown);
  print_metrics_row(std::cout, "tuned, " + ns + " search", best, shown);
  print_metrics_row(std::cout, "base, " + nh + " held-out", base_hold, shown);
  print_metrics_row(std::cout, "tuned, " + nh + " held-out", best_hold, shown);
  if (!best.binding.empty()) std::cout << "\nTheorem 1: tuned " << verdict(best) << "; base " << verdict(base_search) << "\n";
}

int tune_once(const TuneOptions& opt, const io::TuneFile& file, int jobs) {
  const tuning::TuneSpec& spec = file.spec;
  const bool staged = spec.fidelity != tuning::Fidelity::simulated;
  const tuning::Objective J(spec, jobs, staged);  // the search's objective: stage 1 when two-stage
  for (const auto& w : J.warnings()) std::cerr << "warning: " << w << "\n";
  const Outputs out = outputs(opt, spec);
  io::check_writable(out.scenario);
  print_plan(spec, J);

  // Every evaluation is a line of the CSV as soon as it is made (in the temporary file, renamed
  // into place at the end: a killed tuning leaves the previous CSV, never a partial one).
  io::CsvStreamWriter csv(out.evaluations, io::evaluation_columns(J), "ofc " + version_string() + " tune " + spec.file);
  const std::atomic<bool>& stop = install_interrupt_handlers();
  Progress progress(opt.quiet, opt.progress, spec.max_evals);
  const api::TuneStages stages = api::tune_stages(
      file, J, jobs, &stop,
      [&](std::size_t k, const tuning::Evaluation& e, bool improved) {
        csv.line(io::csv_line(io::evaluation_fields(k, e, staged)));
        progress.evaluation(k, e, improved);
      },
      [&](const tuning::TuneResult& search) {
        std::cout << (staged ? "predicted search: " : "") << "stopped: " << search.stop_reason << " after "
                  << search.evaluations.size() << " evaluations in " << short_num(search.seconds) << " s\n";
        progress.restart();
      });
  const tuning::TuneResult& r = stages.final_result();
  const std::size_t offset = stages.offset();
  if (stages.polish)
    std::cout << "simulated polish from its best point: stopped: " << r.stop_reason << " after " << r.evaluations.size()
              << " evaluations (" << r.evaluations.size() * spec.seeds.size() << " runs) in " << short_num(r.seconds) << " s\n";
  progress.end();
  csv.commit();
  std::cout << "evaluations -> " << out.evaluations << "\n";
  long failed_candidates = 0;
  for (const auto& e : r.evaluations) failed_candidates += e.failed > 0;
  if (failed_candidates) std::cout << failed_candidates << " candidate(s) had failed runs (penalised J = 1e6 + count)\n";
  if (!r.best) {
    std::cout << "no feasible point found; nothing written to " << out.scenario << "\n";
    return r.interrupted ? interrupt_status() : 1;
  }
  const tuning::Evaluation& best = r.evaluations[*r.best];
  io::write_tuned_scenario(out.scenario, file, spec, best.p, "_tuned", tuned_description(spec, best, r));
  std::cout << "\nbest feasible point (evaluation " << offset + *r.best << (best.predicted ? ", predicted" : "") << ") -> "
            << out.scenario << ":\n";
  const std::vector<double>& base = J.base_values();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    std::cout << "  " << std::left << std::setw(24) << spec.parameters[i].path << std::right << std::setw(12)
              << short_num(best.p[i]) << "   (base " << short_num(base[i]) << ", x" << short_num(best.p[i] / base[i]) << ")\n";
  print_comparison(J, best.predicted ? J.evaluate(best.p, spec.seeds) : best);  // the table is simulated throughout
  if (r.interrupted) {
    std::cout << "interrupted: the best feasible point so far is written\n";
    return interrupt_status();
  }
  return 0;
}

/// The chatter weights of `--pareto`: --pareto-weights, or the file's weight /8 .. x8.
std::vector<double> front_weights(const TuneOptions& opt, const tuning::TuneSpec& spec, double& lo, double& hi) {
  double w_file = 0.0;
  for (const auto& [m, w] : spec.objective.weights)
    if (m == "chatter") w_file = w;
  if (!opt.pareto_weights.empty() && !(opt.pareto_weights[0] > 0 && opt.pareto_weights[0] <= opt.pareto_weights[1]))
    throw InputError("command line", "--pareto-weights", "LO,HI with 0 < LO <= HI");
  if (opt.pareto_weights.empty() && !(w_file > 0))
    throw InputError(spec.file, "objective.weights.chatter",
                     "a positive chatter weight (the front spans it /8 .. x8), or --pareto-weights LO,HI");
  lo = opt.pareto_weights.empty() ? w_file / 8 : opt.pareto_weights[0];
  hi = opt.pareto_weights.empty() ? w_file * 8 : opt.pareto_weights[1];
  return tuning::front_weights(lo, hi, opt.pareto);
}

void print_front(const tuning::TuneSpec& spec, const tuning::FrontAnalysis& a, const std::string& front_csv) {
  std::cout << "\nfront on the " << spec.holdout_seeds.size() << " held-out seeds (" << aggregate_name(spec.objective.aggregate)
            << "; error E = the objective without its chatter term) -> " << front_csv << "\n"
            << "  point  chatter_w           E     chatter    rho_max  on front\n";
  for (const tuning::FrontRow& r : a.rows) {
    const bool base = r.label == "base";
    std::cout << "  " << std::left << std::setw(5) << r.label << std::right << std::setw(11)
              << (base ? "-" : short_num(r.chatter_weight)) << std::setw(12) << short_num(r.E) << std::setw(12)
              << short_num(r.chatter) << std::setw(11) << (r.search.rho_max ? short_num(*r.search.rho_max) : "none")
              << std::setw(10) << (r.on_front ? "yes" : "no") << "\n";
  }
  std::string by;
  for (const auto& label : a.dominating_base) by += (by.empty() ? "" : ", ") + label;
  std::cout << "base gains: " << (by.empty() ? "on the front (no tuned point dominates them)" : "dominated by point(s) " + by);
  if (a.chatter_at_base_error)
    std::cout << "; at the base's error the tuned points' chatter is " << short_num(*a.chatter_at_base_error) << " (x"
              << short_num(*a.chatter_at_base_error / a.rows[0].chatter) << ")";
  std::cout << "\n";
}

/// `--pareto K`: K tunings over chatter weights, the front's CSV and one tuned scenario per point.
int tune_front(const TuneOptions& opt, const io::TuneFile& file, int jobs) {
  const tuning::TuneSpec& spec = file.spec;
  double lo = 0, hi = 0;
  const std::vector<double> weights = front_weights(opt, spec, lo, hi);
  const tuning::Objective J(spec, jobs);  // the base gains' runs, and the column names
  for (const auto& w : J.warnings()) std::cerr << "warning: " << w << "\n";
  const Outputs out = outputs(opt, spec);
  io::check_writable(out.front);
  for (std::size_t k = 0; k < weights.size(); ++k) io::check_writable(numbered(out.scenario, k));
  print_plan(spec, J);
  std::cout << "front: " << weights.size() << " tunings, chatter weight " << short_num(lo) << " .. " << short_num(hi)
            << " (log-spaced)\n";

  std::vector<std::string> cols = io::evaluation_columns(J);
  cols.insert(cols.begin(), "point");
  const std::string run = "ofc " + version_string() + " tune " + spec.file + " --pareto " + std::to_string(opt.pareto);
  io::CsvStreamWriter csv(out.evaluations, cols, run);
  const std::atomic<bool>& stop = install_interrupt_handlers();
  Progress progress(opt.quiet, opt.progress, spec.max_evals);
  tuning::FrontOptions fopt;
  fopt.jobs = jobs;
  fopt.stop = &stop;
  fopt.on_point = [&](std::size_t) { progress.restart(); };
  fopt.on_evaluation = [&](std::size_t k, std::size_t i, const tuning::Evaluation& e, bool improved) {
    std::vector<std::string> f = io::evaluation_fields(i, e);
    f.insert(f.begin(), std::to_string(k));
    csv.line(io::csv_line(f));
    progress.evaluation(i, e, improved, "point " + std::to_string(k + 1) + "/" + std::to_string(weights.size()) + ", ");
  };
  const std::deque<tuning::FrontPoint> front = tuning::tune_front(spec, weights, fopt);
  progress.end();
  csv.commit();

  // The base gains beside the tuned points, on the same seeds.
  const tuning::FrontAnalysis a =
      tuning::analyse_front(spec, J.evaluate_base(spec.seeds), J.evaluate_base(spec.holdout_seeds), front);
  for (std::size_t k : a.without_feasible)
    std::cout << "point " << k << " (chatter weight " << short_num(front[k].chatter_weight) << "): no feasible point\n";
  for (std::size_t k = 0; k < front.size(); ++k) {
    const tuning::FrontPoint& pt = front[k];
    if (!pt.result.best) continue;
    const tuning::Evaluation& best = pt.result.evaluations[*pt.result.best];
    io::write_tuned_scenario(numbered(out.scenario, k), file, pt.spec, best.p, "_tuned_" + std::to_string(k),
                             tuned_description(pt.spec, best, pt.result));
  }
  io::write_front_csv(out.front, "# " + run + " front", spec, a, J.has_actuator());
  print_front(spec, a, out.front);
  if (stop.load()) {
    std::cout << "interrupted: " << front.size() << " of " << weights.size() << " tunings done, written\n";
    return interrupt_status();
  }
  return a.rows.size() > 1 ? 0 : 1;
}

}  // namespace

int run_tune(const TuneOptions& opt) {
  const io::TuneFile file = io::load_tune(opt.tune);
  tuning::check_algorithms(file.spec);
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (opt.pareto > 0 && file.spec.fidelity != tuning::Fidelity::simulated)
    throw InputError(file.spec.file, "fidelity", "--pareto simulates every tuning: remove `fidelity` or --pareto");
  return opt.pareto > 0 ? tune_front(opt, file, jobs) : tune_once(opt, file, jobs);
}

}  // namespace ofc::cli
