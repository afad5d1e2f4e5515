// ofc.simulate, ofc.check and ofc.export (docs/python.md): one scenario each, as `ofc simulate`,
// `ofc check --json` and `ofc export` compute it, through the same library calls.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "cli/version.hpp"
#include "export/controller_export.hpp"
#include "io/result_files.hpp"
#include "io/scenario.hpp"
#include "python/bindings.hpp"
#include "python/common.hpp"
#include "scenario/assembly.hpp"
#include "stability/analysis.hpp"

namespace ofc::python {

namespace {

/// Rows kept in one row-major buffer, which the numpy columns then view (no copy).
struct Rows final : simulation::RowSink, simulation::SampleSink {
  std::vector<double> data;
  Progress* progress = nullptr;
  double t_final = 0;
  void row(const double* v, std::size_t n) override {
    data.insert(data.end(), v, v + n);
    if (progress && n > 0) progress->report(v[0], t_final);
  }
  void sample(double t, const double* y, int ny, const double* c, int nc) override {  // the trace: t, y, u per sample
    data.push_back(t);
    data.insert(data.end(), y, y + ny);
    data.insert(data.end(), c, c + nc);
  }
};

/// {name: 1-D float64 view of column k} over `data` (row-major, names.size() columns), which a
/// capsule owns and frees with the last view.
py::dict column_views(std::vector<double>&& data, const std::vector<std::string>& names) {
  py::dict out;
  const std::size_t n = names.size();
  if (n == 0) return out;
  auto* buffer = new std::vector<double>(std::move(data));
  const py::capsule owner(buffer, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto rows = static_cast<py::ssize_t>(buffer->size() / n);
  for (std::size_t k = 0; k < n; ++k) {
    if (rows == 0) {
      out[py::str(names[k])] = py::array_t<double>(0);
      continue;
    }
    out[py::str(names[k])] =
        py::array_t<double>({rows}, {static_cast<py::ssize_t>(n * sizeof(double))}, buffer->data() + k, owner);
  }
  return out;
}

scenario::Scenario load_scenario(const Document& d) {
  return d.from_dict() ? io::parse_scenario(io::parse_json_text(d.text, d.file), d.file) : io::load_scenario(d.path);
}

py::dict simulate(py::handle arg, const py::object& base_dir, bool trace, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  Progress progress(progress_cb);
  const scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  Rows rows, samples;
  std::vector<std::string> columns, trace_columns;
  const simulation::RunResult r = without_gil(d.file, [&] {
    const scenario::Problem problem = scenario::build_problem(sc);
    const scenario::Instance instance = scenario::build_instance(sc, problem);
    if (trace && !(instance.options.T > 0.0))
      throw InputError(sc.file, "sampling.period", "expected a sampling period > 0: trace=True works on sampled data");
    columns = simulation::csv_columns(*problem.plant, instance.controller.output_feedback, instance.options.actuator.has_value());
    rows.progress = progress.enabled() ? &progress : nullptr;
    rows.t_final = instance.options.t_final;
    if (!trace) return scenario::run(problem, instance, &rows);
    trace_columns = {"t"};  // docs/reference/outputs.md, as `ofc simulate --trace` writes it
    for (int j = 1; j <= problem.plant->coordinate_count(); ++j) trace_columns.push_back("y_" + std::to_string(j));
    for (int j = 1; j <= problem.plant->actuator_count(); ++j) trace_columns.push_back("u_" + std::to_string(j));
    if (const std::string why = scenario::invalid_run_reason(problem, instance); !why.empty()) {
      simulation::RunResult invalid;
      invalid.outcome = simulation::Outcome::invalid_input;
      invalid.status = "invalid input: " + why;
      return invalid;
    }
    scenario::Setup st = scenario::make_setup(problem, instance);
    simulation::ClosedLoop loop = st.loop();
    loop.sink = &rows;
    loop.trace = &samples;
    return simulation::run(loop, st.options);
  });
  progress.report(rows.t_final, rows.t_final, true);
  progress.rethrow();
  py::dict out;
  out["name"] = sc.name;
  out["status"] = r.status;
  out["ok"] = r.ok();
  out["rows"] = r.row_count();
  out["columns"] = column_views(std::move(rows.data), columns);
  out["metrics"] = from_json(io::metrics_json_text(r, version_string(), -1));
  py::dict stats;
  stats["samples"] = r.samples;
  stats["steps"] = r.stats.steps;
  stats["rhs_evals"] = r.stats.rhs_evals;
  stats["reinits"] = r.stats.reinits;
  stats["seconds"] = r.seconds;
  out["stats"] = stats;
  out["trace"] = trace ? py::object(column_views(std::move(samples.data), trace_columns)) : py::object(py::none());
  return out;
}

py::object check(py::handle arg, const std::optional<double>& rho, const py::object& base_dir) {
  const Document d = document_of(arg, base_dir);
  if (rho && !(*rho > 0.0 && *rho < 1.0))
    argument_error("rho", "expected None or a number in (0, 1), got " + std::to_string(*rho));
  const scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  const std::string text = without_gil(d.file, [&] {
    return io::check_json_text(sc.name, stability::analyse(sc, {rho, true, true}), version_string());
  });
  return from_json(text);
}

py::dict export_controller(py::handle arg, const std::string& precision, const std::string& prefix, const py::object& base_dir) {
  const Document d = document_of(arg, base_dir);
  if (precision != "double" && precision != "float")
    argument_error("precision", "expected \"double\" or \"float\", got \"" + precision + "\"");
  const scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  const exporter::ExportedCode code = without_gil(d.file, [&] {
    const scenario::Problem problem = scenario::build_problem(sc);
    const scenario::Instance instance = scenario::build_instance(sc, problem);
    exporter::ExportOptions eo;
    eo.precision = precision == "float" ? exporter::Precision::float_precision : exporter::Precision::double_precision;
    eo.prefix = prefix;
    return exporter::export_controller(sc, problem, instance, eo);
  });
  py::dict out;
  out["header_name"] = code.header_name;
  out["header"] = code.header;
  out["source_name"] = code.source_name;
  out["source"] = code.source;
  return out;
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("simulate", &simulate, py::arg("scenario"), py::kw_only(), py::arg("base_dir") = py::none(), py::arg("trace") = false,
        py::arg("progress") = py::none(),
        R"(Run one closed-loop simulation of a scenario (`ofc simulate`).

scenario: a scenario file (str or os.PathLike) or a dict of its JSON; base_dir: for a dict, the
folder its relative paths (robot model files) resolve against (default: the current directory).
trace=True: also every control sample's t, y_1..y_NY, u_1..u_NU (`--trace`; sampled data only).
progress: None or a callable progress(t, t_final), called at most every 0.1 s.

Returns a dict: name, status (`ok` or why the run ended early: a failed run is a result, not an
exception), ok, rows, columns ({name: float64 array}, the CSV's columns as views of one buffer
the library filled, no copy), metrics (the `--metrics` JSON), stats, trace (None or columns).
Raises ofc.InputError for invalid input. Releases the GIL while it runs.)");
  m.def("check", &check, py::arg("scenario"), py::kw_only(), py::arg("rho") = py::none(), py::arg("base_dir") = py::none(),
        R"(Theorem 1's conditions (B11)-(B14), the region estimate and the linearisation (`ofc check --json`).

rho: None (the largest admissible rho) or a radius in (0, 1). Returns the JSON report as a dict;
`conditions_hold` is the verdict. Raises ofc.InputError for invalid input (e.g. a controller that
is not output feedback).)");
  m.def("export", &export_controller, py::arg("scenario"), py::kw_only(), py::arg("precision") = "double",
        py::arg("prefix") = "ofc_", py::arg("base_dir") = py::none(),
        R"(The scenario's sampled-data controller as C99 (`ofc export`).

precision: "double" or "float"; prefix: of every public C name. Returns a dict: header_name,
header, source_name, source (the texts the command writes).)");
}

}  // namespace ofc::python
