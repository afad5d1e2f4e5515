// `ofc tune`: NLopt over J(p) of a tune file (SPEC 6), then the tuned scenario, a CSV of every
// evaluation, and a report of the best feasible point against the base gains on the search and
// the held-out seeds, with Theorem 1's verdict for the tuned gains.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "io/scenario_edit.hpp"
#include "cli/interrupt.hpp"
#include "cli/version.hpp"
#include "io/output_file.hpp"
#include "io/sweep_csv.hpp"
#include "tuning/tuner.hpp"

namespace ofc::cli {


void add_tune(CLI::App& app, TuneOptions& opt) {
  auto* sub = app.add_subcommand("tune", "Tune parameters of a scenario with NLopt over J(p) on search seeds (SPEC 6)");
  sub->add_option("tune", opt.tune, "Tune JSON file")->required();
  sub->add_option("--out", opt.out, "Tuned scenario (default: results/<name>_tuned.json)");
  sub->add_option("--evaluations", opt.evaluations, "Every evaluation of J (default: results/<name>.evaluations.csv)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads per evaluation (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", opt.quiet, "No progress line");
}

namespace {

std::string num(double x) { return io::format_double(x); }

std::string short_num(double x) {
  std::ostringstream o;
  o << std::setprecision(4) << x;
  return o.str();
}

std::vector<std::string> csv_columns(const tuning::Objective& J) {
  std::vector<std::string> c{"eval"};
  for (const auto& p : J.spec().parameters) c.push_back(p.path);
  for (const auto& m : io::tune_metric_names()) c.push_back(m);
  c.push_back("J");
  for (const auto& g : J.constraint_names()) c.push_back("g_" + g);
  c.insert(c.end(), {"feasible", "failed", "rho_max", "max_command"});
  return c;
}

std::vector<std::string> csv_fields(std::size_t k, const tuning::Evaluation& e) {
  std::vector<std::string> f{std::to_string(k)};
  for (double v : e.p) f.push_back(num(v));
  for (const auto& m : e.metrics) f.push_back(m ? num(*m) : "");
  f.push_back(num(e.J));
  for (double g : e.constraints) f.push_back(num(g));
  f.push_back(e.feasible ? "1" : "0");
  f.push_back(std::to_string(e.failed));
  f.push_back(e.rho_max ? num(*e.rho_max) : "");
  double mc = 0.0;  // max over the ok runs of max_k ||c_k||_inf
  for (const auto& r : e.runs)
    if (r.outcome == simulation::Outcome::ok) mc = std::max(mc, r.metrics.max_command);
  f.push_back(num(mc));
  return f;
}

io::json tuned_document(const tuning::Objective& J, const tuning::Evaluation& best, const tuning::TuneResult& r, const std::string& out) {
  io::json doc = J.document(best.p);
  doc["name"] = J.base().name + "_tuned";
  std::ostringstream d;
  d << "ofc tune " << J.spec().file << ": " << J.spec().algorithm << (J.spec().local_algorithm.empty() ? "" : " + " + J.spec().local_algorithm)
    << ", best feasible of " << r.evaluations.size() << " evaluations, J = " << num(best.J) << " on " << J.spec().seeds.size()
    << " search seeds (ofc " << version_string() << ")";  // provenance in the one free-text key the scenario reader accepts
  doc["description"] = d.str();
  // Robot files are named relative to the scenario file: re-anchor them at the output folder.
  const io::Scenario sc = io::parse_scenario(doc, J.spec().base_file);
  io::rebase_model_paths(doc, out, sc.system.model_path, sc.controller_model ? sc.controller_model->model_path : "");
  return doc;
}

void print_metrics_row(std::ostream& o, const char* label, const tuning::Evaluation& e, const std::vector<std::string>& shown) {
  const auto& names = io::tune_metric_names();
  o << "  " << std::left << std::setw(22) << label << std::right;
  for (const auto& m : shown) {
    const std::size_t k = static_cast<std::size_t>(std::find(names.begin(), names.end(), m) - names.begin());
    o << std::setw(12) << (e.metrics[k] ? short_num(*e.metrics[k]) : "-");
  }
  o << std::setw(12) << short_num(e.J) << std::setw(8) << e.failed << "\n";
}

}  // namespace

int run_tune(const TuneOptions& opt) {
  const io::TuneSpec spec = io::load_tune(opt.tune);
  tuning::check_algorithms(spec);
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const tuning::Objective J(spec, jobs);
  for (const auto& w : J.warnings()) std::cerr << "warning: " << w << "\n";
  const std::string out = opt.out.empty() ? "results/" + spec.name + "_tuned.json" : opt.out;
  const std::string evals = opt.evaluations.empty() ? "results/" + spec.name + ".evaluations.csv" : opt.evaluations;
  io::check_writable(out);
  io::check_writable(evals);

  std::cout << spec.name << ": " << spec.parameters.size() << " parameters, " << spec.algorithm
            << (spec.local_algorithm.empty() ? "" : " then " + spec.local_algorithm) << ", max_evals " << spec.max_evals << ", "
            << spec.seeds.size() << " search seeds, " << spec.holdout_seeds.size() << " held-out seeds\n"
            << "constraints: " << tuning::constraint_handling(spec, spec.algorithm)
            << (spec.local_algorithm.empty() ? "" : " (polish " + tuning::constraint_handling(spec, spec.local_algorithm) + ")");
  for (const auto& g : J.constraint_names()) std::cout << (&g == &J.constraint_names().front() ? ": " : ", ") << g;
  std::cout << (J.constraint_names().empty() ? "" : ", every run ok") << "\n";

  const std::atomic<bool>& stop = install_interrupt_handlers();
  const bool progress = !opt.quiet && ::isatty(STDERR_FILENO);
  tuning::TunerOptions topt;
  topt.stop = &stop;
  const auto t0 = std::chrono::steady_clock::now();
  double best_J = HUGE_VAL;
  topt.on_evaluation = [&](std::size_t k, const tuning::Evaluation& e, bool improved) {
    if (improved) best_J = e.J;
    if (!progress) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\rtune: %zu/%ld evaluations, %.1f s, J %.4g%s, best feasible J %.4g   ", k + 1, spec.max_evals, s, e.J,
                 e.feasible ? "" : " (infeasible)", best_J);
  };
  const tuning::TuneResult r = tuning::tune(J, topt);
  if (progress) std::fprintf(stderr, "\n");

  const auto cols = csv_columns(J);
  io::write_atomically(evals, [&](std::ostream& o) {
    o << "# ofc " << version_string() << " tune " << spec.file << "\n" << io::csv_line(cols);
    for (std::size_t k = 0; k < r.evaluations.size(); ++k) o << io::csv_line(csv_fields(k, r.evaluations[k]));
  });
  std::cout << "stopped: " << r.stop_reason << " after " << r.evaluations.size() << " evaluations in " << short_num(r.seconds)
            << " s -> " << evals << "\n";
  long failed_candidates = 0;
  for (const auto& e : r.evaluations) failed_candidates += e.failed > 0;
  if (failed_candidates) std::cout << failed_candidates << " candidate(s) had failed runs (penalised J = 1e6 + count)\n";
  if (!r.best) {
    std::cout << "no feasible point found; nothing written to " << out << "\n";
    return r.interrupted ? interrupt_status() : 1;
  }
  const tuning::Evaluation& best = r.evaluations[*r.best];
  io::json doc = tuned_document(J, best, r, out);
  io::write_atomically(out, [&](std::ostream& o) { o << doc.dump(2) << "\n"; });

  std::cout << "\nbest feasible point (evaluation " << *r.best << ") -> " << out << ":\n";
  const std::vector<double> base = J.base_values();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    std::cout << "  " << std::left << std::setw(24) << spec.parameters[i].path << std::right << std::setw(12) << short_num(best.p[i])
              << "   (base " << short_num(base[i]) << ", x" << short_num(best.p[i] / base[i]) << ")\n";

  const tuning::Evaluation base_search = J.evaluate_base(spec.seeds);
  const tuning::Evaluation base_hold = J.evaluate_base(spec.holdout_seeds);
  const tuning::Evaluation best_hold = J.evaluate(best.p, spec.holdout_seeds);
  std::vector<std::string> shown;
  for (const auto& [m, w] : spec.objective.weights) shown.push_back(m);
  for (const char* m : {"rms_att", "chatter"})
    if (std::find(shown.begin(), shown.end(), m) == shown.end()) shown.push_back(m);
  const char* agg = spec.objective.aggregate == io::Aggregate::mean ? "mean" : spec.objective.aggregate == io::Aggregate::p95 ? "p95" : "max";
  std::cout << "\nmetrics (" << agg << " over seeds):\n  " << std::setw(22) << "";
  for (const auto& m : shown) std::cout << std::setw(12) << m;
  std::cout << std::setw(12) << "J" << std::setw(8) << "failed" << "\n";
  const std::string ns = std::to_string(spec.seeds.size()), nh = std::to_string(spec.holdout_seeds.size());
  print_metrics_row(std::cout, ("base, " + ns + " search").c_str(), base_search, shown);
  print_metrics_row(std::cout, ("tuned, " + ns + " search").c_str(), best, shown);
  print_metrics_row(std::cout, ("base, " + nh + " held-out").c_str(), base_hold, shown);
  print_metrics_row(std::cout, ("tuned, " + nh + " held-out").c_str(), best_hold, shown);
  auto verdict = [](const tuning::Evaluation& e) {
    return e.rho_max ? "rho_max " + short_num(*e.rho_max) + " (binding " + e.binding + ")" : "(B11)-(B14) hold for no rho (" + e.binding + " fails)";
  };
  if (!best.binding.empty())
    std::cout << "\nTheorem 1: tuned " << verdict(best) << "; base " << verdict(base_search) << "\n";
  if (r.interrupted) {
    std::cout << "interrupted: the best feasible point so far is written\n";
    return interrupt_status();
  }
  return 0;
}

}  // namespace ofc::cli
