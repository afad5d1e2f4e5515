// ofc.sweep, ofc.region, ofc.margins and ofc.tune (docs/python.md): the campaigns, as the CLI
// runs them, through the same library calls (campaign::Sweep, api::RegionStudy,
// api::MarginsStudy, api::tune_stages), their files' texts from the same io/ writers.
#include <cmath>

#include <pybind11/stl.h>
#include "api/margins_study.hpp"
#include "api/region_study.hpp"
#include "api/tune_stages.hpp"
#include "campaign/ordered_pool.hpp"
#include "campaign/sweep.hpp"

#include "cli/version.hpp"
#include "io/scenario.hpp"
#include "io/scenario_edit.hpp"
#include "io/sweep_csv.hpp"
#include "io/sweep_file.hpp"
#include "io/tune_file.hpp"
#include "io/tune_results.hpp"
#include "python/bindings.hpp"
#include "python/common.hpp"

namespace ofc::python {

namespace {

scenario::Scenario load_scenario(const Document& d) {
  return d.from_dict() ? io::parse_scenario(io::parse_json_text(d.text, d.file), d.file) : io::load_scenario(d.path);
}

void positive(const char* key, double v) {
  if (!(v > 0) || !std::isfinite(v)) argument_error(key, "expected a positive number, got " + std::to_string(v));
}

/// "K/N" with 1 <= K <= N, as `ofc sweep --shard`.
std::pair<int, int> shard_of(const std::string& s) {
  const std::string what = "expected \"K/N\" with 1 <= K <= N, got \"" + s + "\"";
  const std::size_t slash = s.find('/');
  if (slash == std::string::npos) argument_error("shard", what);
  int k = 0, n = 0;
  try {
    std::size_t a = 0, b = 0;
    k = std::stoi(s.substr(0, slash), &a);
    n = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) argument_error("shard", what);
  } catch (const std::logic_error&) {
    argument_error("shard", what);
  }
  if (n < 1 || k < 1 || k > n) argument_error("shard", what);
  return {k, n};
}

py::dict sweep(py::handle arg, int jobs, const std::optional<std::string>& shard, bool check, bool predict,
               const py::object& base_dir, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  const int threads = jobs_of(jobs);
  // Not a structured binding: the lambdas below capture k and n, which clang 14 cannot do with one.
  const std::pair<int, int> part = shard ? shard_of(*shard) : std::pair<int, int>{0, 0};
  const int k = part.first, n = part.second;
  Progress progress(progress_cb);
  const campaign::SweepSpec spec =
      without_gil(d.file, [&] { return d.from_dict() ? io::parse_sweep(d.text, d.file) : io::load_sweep(d.path); });
  const campaign::Sweep sw(spec, {check, predict});
  warn(sw.warnings());
  const long mine = io::shard_run_count(sw.plan().run_count(), k, n);
  std::vector<std::vector<std::string>> rows;
  const long done = without_gil(d.file, [&] {
    sw.validate();  // every run's scenario, before any run starts
    const std::function<campaign::SweepRow(long)> work = [&](long i) { return sw.run(io::shard_run_index(i, k, n)); };
    const std::function<void(long, campaign::SweepRow&)> emit = [&](long i, campaign::SweepRow& row) {
      rows.push_back(io::sweep_row_fields(row, sw.options(), sw.has_actuator()));
      progress.report(static_cast<double>(i + 1), static_cast<double>(mine), i + 1 == mine);
    };
    return campaign::ordered_parallel<campaign::SweepRow>(mine, threads, progress.stop(), work, emit);
  });
  progress.rethrow();
  (void)done;
  py::dict out;
  out["name"] = spec.name;
  out["runs"] = mine;
  out["per_point"] = sw.plan().seed_count();
  out["columns"] = columns_of_fields(sw.columns(), rows);
  return out;
}

py::dict region(py::handle arg, int directions, std::optional<std::uint64_t> seed, double tolerance, double resolution,
                double min_scale, double max_scale, std::optional<double> t_final, std::optional<std::pair<int, int>> slice,
                int slice_directions, int jobs, const py::object& base_dir, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  if (directions < 1) argument_error("directions", "expected a positive number of directions, got " + std::to_string(directions));
  positive("tolerance", tolerance);
  positive("resolution", resolution);
  positive("min_scale", min_scale);
  positive("max_scale", max_scale);
  if (!(min_scale < max_scale)) argument_error("min_scale", "expected less than max_scale (" + std::to_string(max_scale) + ")");
  if (t_final) positive("t_final", *t_final);
  if (slice_directions < 0)
    argument_error("slice_directions", "expected 0 (no slice) or a positive number, got " + std::to_string(slice_directions));
  api::RegionRequest q;
  q.directions = directions;
  q.seed = seed;
  q.tolerance = tolerance;
  q.resolution = resolution;
  q.min_scale = min_scale;
  q.max_scale = max_scale;
  q.t_final = t_final;
  q.slice_directions = slice_directions;
  q.jobs = jobs_of(jobs);
  Progress progress(progress_cb);
  scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  std::optional<api::RegionStudy> study;
  without_gil(d.file, [&] { study.emplace(std::move(sc), d.file, q); });
  if (slice) {
    const int K = study->dimension();
    const auto [i, j] = *slice;
    if (i < 1 || j < 1 || i > K || j > K || i == j)
      argument_error("slice", "expected two component indices (I, J) with 1 <= I, J <= " + std::to_string(K) + " and I != J");
    study->set_slice(i - 1, j - 1);
  }
  const long total = directions + slice_directions;
  long finished = 0;  // the slice's directions count on from the directions' (each reported in order)
  const bool complete = without_gil(d.file, [&] {
    return study->run(progress.stop(), {}, [&](long) {
      ++finished;
      progress.report(static_cast<double>(finished), static_cast<double>(total), finished == total);
    });
  });
  progress.rethrow();
  if (!complete) throw std::runtime_error("region: stopped before the end");
  const io::RegionTexts t = io::region_texts({}, study->report());
  py::dict out = from_json(t.json);
  out["radii"] = columns_of_csv(t.csv);
  out["slice_radii"] = t.slice_csv.empty() ? py::object(py::none()) : py::object(columns_of_csv(t.slice_csv));
  return out;
}

py::dict margins(py::handle arg, double rms_factor, int seeds, double resolution, double max_factor,
                 std::optional<double> t_final, int jobs, const py::object& base_dir, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  positive("rms_factor", rms_factor);
  if (seeds < 1) argument_error("seeds", "expected a positive number of seeds, got " + std::to_string(seeds));
  positive("resolution", resolution);
  if (!(max_factor > 1.0 + 1e-9 && max_factor <= 1e6))
    argument_error("max_factor", "expected a number in (1, 1e6], got " + std::to_string(max_factor));
  if (t_final) positive("t_final", *t_final);
  api::MarginsRequest q;
  q.rms_factor = rms_factor;
  q.seeds = seeds;
  q.resolution = resolution;
  q.max_factor = max_factor;
  q.t_final = t_final;
  q.jobs = jobs_of(jobs);
  Progress progress(progress_cb);
  scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  std::optional<api::MarginsStudy> study;
  without_gil(d.file, [&] { study.emplace(std::move(sc), d.file, q); });
  if (study->nominal_ok()) {
    std::atomic<long> steps{0};
    const bool complete = without_gil(d.file, [&] {
      return study->run(progress.stop(), [&](const std::string&, double) { progress.report(static_cast<double>(++steps), 0.0); });
    });
    progress.rethrow();
    if (!complete) throw std::runtime_error("margins: stopped before the end");
  }
  const io::MarginsTexts t = io::margins_texts({}, study->report());
  py::dict out = from_json(t.json);
  out["curves"] = columns_of_csv(t.curves);
  return out;
}

py::dict tune(py::handle arg, int jobs, const py::object& base_dir, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  const int threads = jobs_of(jobs);
  Progress progress(progress_cb);
  const io::TuneFile file =
      without_gil(d.file, [&] { return d.from_dict() ? io::parse_tune(d.text, d.file) : io::load_tune(d.path); });
  const tuning::TuneSpec& spec = file.spec;
  const bool staged = spec.fidelity != tuning::Fidelity::simulated;
  std::optional<tuning::Objective> J;
  without_gil(d.file, [&] {
    tuning::check_algorithms(spec);
    J.emplace(spec, threads, staged);  // the search's objective: stage 1 when two-stage
  });
  warn(J->warnings());
  std::vector<std::vector<std::string>> rows;
  const api::TuneStages stages = without_gil(d.file, [&] {
    return api::tune_stages(file, *J, threads, &progress.stop(), [&](std::size_t k, const tuning::Evaluation& e, bool) {
      rows.push_back(io::evaluation_fields(k, e, staged));
      progress.report(static_cast<double>(k + 1), static_cast<double>(spec.max_evals));
    });
  });
  progress.rethrow();
  const tuning::TuneResult& r = stages.final_result();
  py::dict out;
  out["name"] = spec.name;
  out["stop_reason"] = r.stop_reason;
  out["search_stop_reason"] = stages.search.stop_reason;
  out["evaluations"] = columns_of_fields(io::evaluation_columns(*J), rows);
  if (r.best) {
    const tuning::Evaluation& best = r.evaluations[*r.best];
    out["best"] = stages.offset() + *r.best;
    out["parameters"] = [&] {
      py::dict p;
      for (std::size_t i = 0; i < spec.parameters.size(); ++i) p[py::str(spec.parameters[i].path)] = best.p[i];
      return p;
    }();
    // The tuned scenario as `ofc tune --out` writes it, robot paths relative to the current directory.
    out["scenario"] = from_json(io::tuned_scenario_text("tuned.json", file, spec, best.p, "_tuned",
                                                        api::tuned_description(spec, best, r, version_string())));
  } else {
    out["best"] = py::none();
    out["parameters"] = py::none();
    out["scenario"] = py::none();
  }
  return out;
}

}  // namespace

void bind_campaigns(py::module_& m) {
  m.def("sweep", &sweep, py::arg("sweep"), py::kw_only(), py::arg("jobs") = 0, py::arg("shard") = py::none(),
        py::arg("check") = false, py::arg("predict") = false, py::arg("base_dir") = py::none(), py::arg("progress") = py::none(),
        R"(Every run of a sweep file (`ofc sweep`): grid, list or Monte Carlo, times seeds.

sweep: a sweep file or a dict (its `base` resolves against the file's folder, or base_dir, or the
current directory); jobs: threads (0: every core; the rows are the same for any number);
shard: "K/N", the K-th of N round-robin slices; check, predict: as --check, --predict;
progress(done, total) after runs in order. Returns a dict: name, runs, per_point, columns
({name: array}: int64, float64 (NaN where the CSV field is empty) or str, the CSV's columns).)");
  m.def("region", &region, py::arg("scenario"), py::kw_only(), py::arg("directions") = 16, py::arg("seed") = py::none(),
        py::arg("tolerance") = 1e-2, py::arg("resolution") = 0.05, py::arg("min_scale") = 1e-3, py::arg("max_scale") = 10.0,
        py::arg("t_final") = py::none(), py::arg("slice") = py::none(), py::arg("slice_directions") = 16, py::arg("jobs") = 0,
        py::arg("base_dir") = py::none(), py::arg("progress") = py::none(),
        R"(The largest converging initial error zeta(0) along seeded directions (`ofc region`).

Arguments as the command's options (slice: (I, J), 1-based components). Returns region's JSON
summary as a dict, with radii (the per-direction CSV as columns) and slice_radii (the slice CSV,
or None). progress(done, total) after each direction (the slice's included).)");
  m.def("margins", &margins, py::arg("scenario"), py::kw_only(), py::arg("rms_factor") = 2.0, py::arg("seeds") = 3,
        py::arg("resolution") = 0.05, py::arg("max_factor") = 64.0, py::arg("t_final") = py::none(), py::arg("jobs") = 0,
        py::arg("base_dir") = py::none(), py::arg("progress") = py::none(),
        R"(Each stress alone to the limit at which the run stops meeting the tracking bound (`ofc margins`).

Returns margins' JSON summary as a dict (`table`: one entry per stress), with curves (every
evaluated run, as columns). A failing nominal run is a result: nominal.status says why and the
table is empty. progress(steps, 0) after each evaluated value.)");
  m.def("tune", &tune, py::arg("tune"), py::kw_only(), py::arg("jobs") = 0, py::arg("base_dir") = py::none(),
        py::arg("progress") = py::none(),
        R"(NLopt over J(p) of a tune file (`ofc tune`, without --pareto).

Returns a dict: name, stop_reason (and search_stop_reason of a two-stage file's search),
evaluations (the evaluations CSV as columns), best (its row), parameters ({path: value}) and
scenario (the tuned scenario as `--out` writes it, robot paths relative to the current
directory), the last three None when no point is feasible. progress(evaluation, max_evals).)");
}

}  // namespace ofc::python
