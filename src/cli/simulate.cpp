#include <iostream>

#include "cli/commands.hpp"
#include "cli/version.hpp"
#include "export/loaded_controller.hpp"
#include "io/csv_stream.hpp"
#include "io/measurement_error_trace.hpp"
#include "io/output_file.hpp"
#include "io/result_files.hpp"
#include "io/scenario.hpp"
#include "scenario/assembly.hpp"
#include "systems/manipulator.hpp"

namespace ofc::cli {

void add_simulate(CLI::App& app, SimulateOptions& opt) {
  auto* sub = app.add_subcommand("simulate",
                                 "Run one closed-loop simulation of a scenario (docs/model.md §3, docs/reference/outputs.md)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file")->required();
  sub->add_option("--csv", opt.csv, "Time histories (default: results/<name>.csv)");
  sub->add_option("--metrics", opt.metrics, "Write the run's metrics as JSON to this file");
  sub->add_option(
      "--trace", opt.trace,
      "Write every control sample's t, the measurement y the controller received and its command u (docs/reference/outputs.md)");
  sub->add_option("--measurement-error", opt.measurement_error,
                  "Add this trace (CSV t,w_1..w_m, one row per control sample; `ofc certify --adversarial` writes one) to the "
                  "sensor's output after quantisation (docs/reference/certify.md)");
  sub->add_option("--controller-lib", opt.controller_lib,
                  "Run the controller of this shared object (from `ofc export`, compiled with -shared) in place of ofc's own "
                  "(docs/reference/export.md)");
  sub->add_option("--controller-prefix", opt.controller_prefix,
                  "The --prefix the shared object was exported with (default ofc_)");
  sub->add_flag("--stats", opt.stats, "Print integrator steps, RHS evaluations and in-process time");
  sub->add_flag("-q,--quiet", opt.quiet, "Print nothing but errors");
}

int run_simulate(const SimulateOptions& opt) {
  const scenario::Scenario sc = io::load_scenario(opt.scenario);
  for (const auto& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  const std::string csv = opt.csv.empty() ? "results/" + sc.name + ".csv" : opt.csv;
  // Before the run: a target that cannot be written fails now, not after a long simulation,
  // and not after the other result file has been replaced.
  io::check_writable(csv);
  if (!opt.metrics.empty()) io::check_writable(opt.metrics);
  // Rows stream to the CSV as the run produces them (nothing is held in memory); the file is
  // renamed into place only once the run has ended, whatever its status.
  const scenario::Problem problem = scenario::build_problem(sc);
  const scenario::Instance instance = scenario::build_instance(sc, problem);
  const bool custom = !opt.trace.empty() || !opt.controller_lib.empty() || !opt.measurement_error.empty();
  if (custom && !(instance.options.T > 0.0))
    throw InputError(sc.file, "sampling.period",
                     "expected a sampling period > 0: --trace, --measurement-error and --controller-lib work on sampled data");
  simulation::MeasurementErrorTrace error_trace;
  if (!opt.measurement_error.empty())
    error_trace = io::read_measurement_error(opt.measurement_error, problem.plant->coordinate_count(), instance.options.T);
  if (!opt.trace.empty()) io::check_writable(opt.trace);
  std::unique_ptr<exporter::LoadedController> lib;
  if (!opt.controller_lib.empty()) {
    try {
      lib = std::make_unique<exporter::LoadedController>(opt.controller_lib, opt.controller_prefix,
                                                         problem.plant->coordinate_count(), problem.plant->actuator_count(),
                                                         problem.plant.get());
    } catch (const exporter::LoadError& e) {
      throw CLI::ValidationError("--controller-lib", e.what());
    }
  }
  struct Sink : simulation::RowSink {
    io::CsvStreamWriter out;
    Sink(const std::string& path, const std::vector<std::string>& columns) : out(path, columns) {}
    void row(const double* v, std::size_t n) override { out.row(v, n); }
  } sink(csv, simulation::csv_columns(*problem.plant, instance.controller.output_feedback && !lib,
                                      instance.options.actuator.has_value()));
  // The trace: t, y_1..y_NY, u_1..u_NU per sample (docs/reference/outputs.md).
  struct Trace : simulation::SampleSink {
    io::CsvStreamWriter out;
    std::vector<double> row_;
    Trace(const std::string& path, const std::vector<std::string>& columns) : out(path, columns) {}
    void sample(double t, const double* y, int ny, const double* c, int nc) override {
      row_.assign(1, t);
      row_.insert(row_.end(), y, y + ny);
      row_.insert(row_.end(), c, c + nc);
      out.row(row_.data(), row_.size());
    }
  };
  std::unique_ptr<Trace> trace;
  if (!opt.trace.empty()) {
    std::vector<std::string> columns{"t"};
    for (int j = 1; j <= problem.plant->coordinate_count(); ++j) columns.push_back("y_" + std::to_string(j));
    for (int j = 1; j <= problem.plant->actuator_count(); ++j) columns.push_back("u_" + std::to_string(j));
    trace = std::make_unique<Trace>(opt.trace, columns);
  }
  simulation::RunResult r;
  if (!custom) {
    r = scenario::run(problem, instance, &sink);
  } else if (const std::string why = scenario::invalid_run_reason(problem, instance); !why.empty()) {
    r.outcome = simulation::Outcome::invalid_input;
    r.status = "invalid input: " + why;
  } else {  // scenario::run with a trace, or with the loaded controller in place of ofc's
    scenario::Setup st = scenario::make_setup(problem, instance);
    if (lib) st.controller = std::move(lib);
    simulation::ClosedLoop loop = st.loop();
    loop.sink = &sink;
    loop.trace = trace.get();
    if (!opt.measurement_error.empty()) loop.measurement_error = &error_trace;
    r = simulation::run(loop, st.options);
  }
  if (trace) trace->out.commit();
  sink.out.commit();
  if (!opt.metrics.empty()) io::write_metrics_json(opt.metrics, r, version_string());
  if (!opt.quiet) {
    std::cout << sc.name << ": " << r.status << ", " << r.row_count() << " rows -> " << csv << "\n"
              << io::metrics_json_text(r, version_string(), -1) << "\n";
  }
  if (opt.stats) {
    std::cout << "stats: samples " << r.samples << ", steps " << r.stats.steps << ", rhs_evals " << r.stats.rhs_evals
              << ", reinits " << r.stats.reinits << ", in-process time " << r.seconds * 1e3 << " ms\n";
  }
  return r.ok() ? 0 : 1;
}

}  // namespace ofc::cli
