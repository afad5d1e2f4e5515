// `ofc tune`: NLopt over J(p) of a tune file (docs/reference/tune.md), then the tuned scenario, a CSV of every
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
#include "cli/progress.hpp"
#include "cli/version.hpp"
#include "io/output_file.hpp"
#include "io/sweep_csv.hpp"
#include "io/csv_stream.hpp"
#include "tuning/pareto.hpp"
#include "tuning/tuner.hpp"

namespace ofc::cli {


void add_tune(CLI::App& app, TuneOptions& opt) {
  auto* sub = app.add_subcommand("tune", "Tune parameters of a scenario with NLopt over J(p) on search seeds (docs/reference/tune.md)");
  sub->add_option("tune", opt.tune, "Tune JSON file")->required();
  sub->add_option("--out", opt.out, "Tuned scenario (default: results/<name>_tuned.json)");
  sub->add_option("--evaluations", opt.evaluations, "Every evaluation of J (default: results/<name>.evaluations.csv)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads per evaluation (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_option("--pareto", opt.pareto, "K tunings over chatter weights: the error-vs-chatter front")->check(CLI::Range(1, 1000));
  sub->add_option("--pareto-weights", opt.pareto_weights,
                  "LO,HI: the chatter weights of the front, log-spaced (default: the file's weight /8 and x8)")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--front", opt.front, "The front's CSV (default: results/<name>.front.csv)");
  sub->add_flag("-q,--quiet", opt.quiet, "No progress line");
  add_progress_flag(sub, opt.progress);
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

io::json tuned_document(const tuning::Objective& J, const tuning::Evaluation& best, const tuning::TuneResult& r, const std::string& out,
                        const std::string& suffix = "_tuned") {
  io::json doc = J.document(best.p);
  doc["name"] = J.base().name + suffix;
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

/// What a tuning prints before it starts: the problem and how its constraints reach NLopt.
void print_plan(const io::TuneSpec& spec, const tuning::Objective& J) {
  std::cout << spec.name << ": " << spec.parameters.size() << " parameters, " << spec.algorithm
            << (spec.local_algorithm.empty() ? "" : " then " + spec.local_algorithm) << ", max_evals " << spec.max_evals << ", "
            << spec.seeds.size() << " search seeds, " << spec.holdout_seeds.size() << " held-out seeds\n"
            << "constraints: " << tuning::constraint_handling(spec, spec.algorithm)
            << (spec.local_algorithm.empty() ? "" : " (polish " + tuning::constraint_handling(spec, spec.local_algorithm) + ")");
  for (const auto& g : J.constraint_names()) std::cout << (&g == &J.constraint_names().front() ? ": " : ", ") << g;
  std::cout << (J.constraint_names().empty() ? "" : ", every run ok") << "\n";
}

std::string verdict(const tuning::Evaluation& e) {
  return e.rho_max ? "rho_max " + short_num(*e.rho_max) + " (binding " + e.binding + ")" : "(B11)-(B14) hold for no rho (" + e.binding + " fails)";
}

const char* aggregate_name(io::Aggregate a) { return a == io::Aggregate::mean ? "mean" : a == io::Aggregate::p95 ? "p95" : "max"; }

/// `path` with "_<k>" before its extension: results/x_tuned.json -> results/x_tuned_3.json.
std::string numbered(const std::string& path, std::size_t k) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.find_last_of('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (ext ? path.substr(0, dot) : path) + "_" + std::to_string(k) + (ext ? path.substr(dot) : "");
}

/// The progress line (cli/progress.hpp).
class Progress {
 public:
  Progress(bool quiet, bool forced, long max_evals) : line_("tune", quiet, forced), max_evals_(max_evals) {}
  void evaluation(std::size_t k, const tuning::Evaluation& e, bool improved, const std::string& prefix = "") {
    if (improved) best_J_ = e.J;
    char text[160];
    std::snprintf(text, sizeof text, "%s%zu/%ld evaluations, J %.4g%s, best feasible J %.4g", prefix.c_str(), k + 1, max_evals_, e.J,
                  e.feasible ? "" : " (infeasible)", best_J_);
    line_.update(text);
  }
  void restart() { best_J_ = HUGE_VAL; }
  void end() { line_.finish(); }

 private:
  ProgressLine line_;
  long max_evals_;
  double best_J_ = HUGE_VAL;
};

int tune_once(const TuneOptions& opt, const io::TuneSpec& spec, int jobs) {
  const tuning::Objective J(spec, jobs);
  for (const auto& w : J.warnings()) std::cerr << "warning: " << w << "\n";
  const std::string out = opt.out.empty() ? "results/" + spec.name + "_tuned.json" : opt.out;
  const std::string evals = opt.evaluations.empty() ? "results/" + spec.name + ".evaluations.csv" : opt.evaluations;
  io::check_writable(out);
  print_plan(spec, J);

  // Every evaluation is a line of the CSV as soon as it is made (in the temporary file, renamed
  // into place at the end: a killed tuning leaves the previous CSV, never a partial one).
  io::CsvStreamWriter csv(evals, csv_columns(J), "ofc " + version_string() + " tune " + spec.file);
  const std::atomic<bool>& stop = install_interrupt_handlers();
  Progress progress(opt.quiet, opt.progress, spec.max_evals);
  tuning::TunerOptions topt;
  topt.stop = &stop;
  topt.on_evaluation = [&](std::size_t k, const tuning::Evaluation& e, bool improved) {
    csv.line(io::csv_line(csv_fields(k, e)));
    progress.evaluation(k, e, improved);
  };
  const tuning::TuneResult r = tuning::tune(J, topt);
  progress.end();
  csv.commit();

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
  std::cout << "\nmetrics (" << aggregate_name(spec.objective.aggregate) << " over seeds):\n  " << std::setw(22) << "";
  for (const auto& m : shown) std::cout << std::setw(12) << m;
  std::cout << std::setw(12) << "J" << std::setw(8) << "failed" << "\n";
  const std::string ns = std::to_string(spec.seeds.size()), nh = std::to_string(spec.holdout_seeds.size());
  print_metrics_row(std::cout, ("base, " + ns + " search").c_str(), base_search, shown);
  print_metrics_row(std::cout, ("tuned, " + ns + " search").c_str(), best, shown);
  print_metrics_row(std::cout, ("base, " + nh + " held-out").c_str(), base_hold, shown);
  print_metrics_row(std::cout, ("tuned, " + nh + " held-out").c_str(), best_hold, shown);
  if (!best.binding.empty()) std::cout << "\nTheorem 1: tuned " << verdict(best) << "; base " << verdict(base_search) << "\n";
  if (r.interrupted) {
    std::cout << "interrupted: the best feasible point so far is written\n";
    return interrupt_status();
  }
  return 0;
}

/// `--pareto K`: K tunings over chatter weights, the front's CSV and one tuned scenario per point.
int tune_front(const TuneOptions& opt, const io::TuneSpec& spec, int jobs) {
  double w_file = 0.0;
  for (const auto& [m, w] : spec.objective.weights)
    if (m == "chatter") w_file = w;
  if (!opt.pareto_weights.empty() && !(opt.pareto_weights[0] > 0 && opt.pareto_weights[0] <= opt.pareto_weights[1]))
    throw io::InputError("command line", "--pareto-weights", "LO,HI with 0 < LO <= HI");
  if (opt.pareto_weights.empty() && !(w_file > 0))
    throw io::InputError(spec.file, "objective.weights.chatter", "a positive chatter weight (the front spans it /8 .. x8), or --pareto-weights LO,HI");
  const double lo = opt.pareto_weights.empty() ? w_file / 8 : opt.pareto_weights[0];
  const double hi = opt.pareto_weights.empty() ? w_file * 8 : opt.pareto_weights[1];
  const std::vector<double> weights = tuning::front_weights(lo, hi, opt.pareto);

  const tuning::Objective J(spec, jobs);  // the base gains' runs, and the column names
  for (const auto& w : J.warnings()) std::cerr << "warning: " << w << "\n";
  const std::string out = opt.out.empty() ? "results/" + spec.name + "_tuned.json" : opt.out;
  const std::string evals = opt.evaluations.empty() ? "results/" + spec.name + ".evaluations.csv" : opt.evaluations;
  const std::string front_csv = opt.front.empty() ? "results/" + spec.name + ".front.csv" : opt.front;
  io::check_writable(front_csv);
  for (std::size_t k = 0; k < weights.size(); ++k) io::check_writable(numbered(out, k));
  print_plan(spec, J);
  std::cout << "front: " << weights.size() << " tunings, chatter weight " << short_num(lo) << " .. " << short_num(hi) << " (log-spaced)\n";

  std::vector<std::string> cols = csv_columns(J);
  cols.insert(cols.begin(), "point");
  io::CsvStreamWriter csv(evals, cols, "ofc " + version_string() + " tune " + spec.file + " --pareto " + std::to_string(opt.pareto));
  const std::atomic<bool>& stop = install_interrupt_handlers();
  Progress progress(opt.quiet, opt.progress, spec.max_evals);
  tuning::FrontOptions fopt;
  fopt.jobs = jobs;
  fopt.stop = &stop;
  fopt.on_point = [&](std::size_t) { progress.restart(); };
  fopt.on_evaluation = [&](std::size_t k, std::size_t i, const tuning::Evaluation& e, bool improved) {
    std::vector<std::string> f = csv_fields(i, e);
    f.insert(f.begin(), std::to_string(k));
    csv.line(io::csv_line(f));
    progress.evaluation(i, e, improved, "point " + std::to_string(k + 1) + "/" + std::to_string(weights.size()) + ", ");
  };
  const std::deque<tuning::FrontPoint> front = tuning::tune_front(spec, weights, fopt);
  progress.end();
  csv.commit();

  // The base gains beside the tuned points, on the same seeds.
  const tuning::Evaluation base_search = J.evaluate_base(spec.seeds);
  const tuning::Evaluation base_hold = J.evaluate_base(spec.holdout_seeds);
  struct Row {
    std::string label;
    double weight;
    const std::vector<double>* p;
    const tuning::Evaluation* search;
    const tuning::Evaluation* hold;
    long evaluations;
  };
  std::vector<Row> rows{{"base", 0.0, nullptr, &base_search, &base_hold, 0}};
  for (std::size_t k = 0; k < front.size(); ++k) {
    const auto& pt = front[k];
    if (!pt.result.best) {
      std::cout << "point " << k << " (chatter weight " << short_num(pt.chatter_weight) << "): no feasible point\n";
      continue;
    }
    const tuning::Evaluation& best = pt.result.evaluations[*pt.result.best];
    rows.push_back({std::to_string(k), pt.chatter_weight, &best.p, &best, &*pt.holdout, static_cast<long>(pt.result.evaluations.size())});
    const tuning::Objective Jk(pt.spec, 1);
    io::json doc = tuned_document(Jk, best, pt.result, numbered(out, k), "_tuned_" + std::to_string(k));
    io::write_atomically(numbered(out, k), [&](std::ostream& o) { o << doc.dump(2) << "\n"; });
  }
  // Front membership on the held-out seeds, the base included.
  std::vector<std::pair<double, double>> pts;
  for (const Row& r : rows) {
    const auto E = tuning::error_part(spec, *r.hold), c = tuning::chatter_of(*r.hold);
    pts.emplace_back(E ? *E : HUGE_VAL, c ? *c : HUGE_VAL);
  }
  const std::vector<bool> on = tuning::non_dominated(pts);

  std::vector<std::string> fc{"point", "chatter_weight"};
  for (const auto& p : spec.parameters) fc.push_back(p.path);
  fc.insert(fc.end(), {"evaluations", "J_search", "error_search", "chatter_search", "error_holdout", "chatter_holdout"});
  for (const auto& m : io::tune_metric_names()) fc.push_back(m + "_holdout");
  fc.insert(fc.end(), {"rho_max", "binding", "feasible", "non_dominated"});
  const std::vector<double> base_p = J.base_values();
  io::write_atomically(front_csv, [&](std::ostream& o) {
    o << "# ofc " << version_string() << " tune " << spec.file << " --pareto " << opt.pareto << " front\n" << io::csv_line(fc);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::vector<std::string> f{r.label, r.p ? num(r.weight) : ""};
      for (double v : r.p ? *r.p : base_p) f.push_back(num(v));
      auto opt_num = [](std::optional<double> v) { return v ? num(*v) : std::string(); };
      f.insert(f.end(), {std::to_string(r.evaluations), num(r.search->J), opt_num(tuning::error_part(spec, *r.search)),
                         opt_num(tuning::chatter_of(*r.search)), opt_num(tuning::error_part(spec, *r.hold)), opt_num(tuning::chatter_of(*r.hold))});
      for (const auto& m : r.hold->metrics) f.push_back(opt_num(m));
      f.insert(f.end(), {opt_num(r.search->rho_max), r.search->binding, r.search->feasible ? "1" : "0", on[i] ? "1" : "0"});
      o << io::csv_line(f);
    }
  });

  std::cout << "\nfront on the " << spec.holdout_seeds.size() << " held-out seeds (" << aggregate_name(spec.objective.aggregate)
            << "; error E = the objective without its chatter term) -> " << front_csv << "\n"
            << "  point  chatter_w           E     chatter    rho_max  on front\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::cout << "  " << std::left << std::setw(5) << r.label << std::right << std::setw(11) << (r.p ? short_num(r.weight) : "-")
              << std::setw(12) << short_num(pts[i].first) << std::setw(12) << short_num(pts[i].second) << std::setw(11)
              << (r.search->rho_max ? short_num(*r.search->rho_max) : "none") << std::setw(10) << (on[i] ? "yes" : "no") << "\n";
  }
  // Where the base gains sit: which tuned points dominate them, and the front's chatter at the
  // base's error (linear between the two front points whose E bracket it).
  std::string by;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (pts[i].first <= pts[0].first && pts[i].second <= pts[0].second && pts[i] != pts[0]) by += (by.empty() ? "" : ", ") + rows[i].label;
  std::cout << "base gains: " << (by.empty() ? "on the front (no tuned point dominates them)" : "dominated by point(s) " + by);
  const std::vector<std::pair<double, double>> tuned(pts.begin() + 1, pts.end());
  const std::vector<bool> tuned_on = tuning::non_dominated(tuned);
  std::vector<std::pair<double, double>> tuned_front;
  for (std::size_t i = 0; i < tuned.size(); ++i)
    if (tuned_on[i]) tuned_front.push_back(tuned[i]);
  std::sort(tuned_front.begin(), tuned_front.end());
  for (std::size_t i = 1; i < tuned_front.size(); ++i) {
    const auto [E0, c0] = tuned_front[i - 1];
    const auto [E1, c1] = tuned_front[i];
    if (E0 <= pts[0].first && pts[0].first <= E1 && E1 > E0) {
      const double c = c0 + (c1 - c0) * (pts[0].first - E0) / (E1 - E0);
      std::cout << "; at the base's error the tuned points' chatter is " << short_num(c) << " (x" << short_num(c / pts[0].second) << ")";
      break;
    }
  }
  std::cout << "\n";
  const bool interrupted = stop.load();
  if (interrupted) {
    std::cout << "interrupted: " << front.size() << " of " << weights.size() << " tunings done, written\n";
    return interrupt_status();
  }
  return rows.size() > 1 ? 0 : 1;
}

}  // namespace

int run_tune(const TuneOptions& opt) {
  const io::TuneSpec spec = io::load_tune(opt.tune);
  tuning::check_algorithms(spec);
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return opt.pareto > 0 ? tune_front(opt, spec, jobs) : tune_once(opt, spec, jobs);
}

}  // namespace ofc::cli
