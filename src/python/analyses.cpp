// ofc.certify, ofc.loop and ofc.design (docs/python.md): as `ofc certify --json`, `ofc loop
// --json --csv` and `ofc design` compute them, through the same library calls, their files'
// texts from the same io/ writers. A verdict "no" (no certificate, an unstable loop, a design
// that fails) is a result, as the CLI's exit status 1 is; invalid input raises ofc.InputError.
#include <pybind11/stl.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "cli/version.hpp"
#include "design/feasibility.hpp"
#include "design/search.hpp"
#include "design/verification.hpp"
#include "io/certificate_json.hpp"
#include "io/design_file.hpp"
#include "io/design_results.hpp"
#include "io/loop_json.hpp"
#include "io/number_text.hpp"
#include "io/scenario.hpp"
#include "python/bindings.hpp"
#include "python/common.hpp"
#include "stability/analysis.hpp"
#include "stability/certificate.hpp"
#include "stability/loop_analysis.hpp"

namespace ofc::python {

namespace {

scenario::Scenario load_scenario(const Document& d) {
  return d.from_dict() ? io::parse_scenario(io::parse_json_text(d.text, d.file), d.file) : io::load_scenario(d.path);
}

/// The CLI's exit 1 ("the run failed") as a result: the scenario and the reason in `status`;
/// otherwise the command's JSON text as a dict with `status` "ok".
py::dict with_status(const std::string& scenario, const std::string& failed, const std::string& text) {
  if (!failed.empty()) {
    py::dict out;
    out["scenario"] = scenario;
    out["status"] = failed;
    return out;
  }
  py::dict out = from_json(text);
  out["status"] = "ok";
  return out;
}

/// `ofc certify` (src/cli/certify.cpp): the certificate, and Theorem 1's Omega_rho beside it.
py::dict certify(py::handle arg, double noise_sigmas, bool linear_only, const py::object& base_dir) {
  const Document d = document_of(arg, base_dir);
  if (!(noise_sigmas > 0.0) || !std::isfinite(noise_sigmas))
    argument_error("noise_sigmas", "expected a number K > 0, got " + io::significant(noise_sigmas, 6));
  const scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  std::string failed;  // the CLI's exit 1: no certificate, and why
  const std::string text = without_gil(d.file, [&]() -> std::string {
    stability::CertifyOptions co;
    co.noise_sigmas = noise_sigmas;
    co.nonlinear = !linear_only;
    stability::Certificate c;
    try {
      c = stability::certify(sc, co);
    } catch (const std::domain_error& e) {
      failed = e.what();
      return {};
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {  // no fixed point found: the CLI's exit 2 (file: what)
      throw InputError(sc.file, "", e.what());
    }
    std::optional<double> omega;
    if (sc.output_feedback()) {
      const stability::Analysis a = stability::analyse(sc, {std::nullopt, false, false});
      if (a.rho_max.exists) omega = a.region.radius;
    }
    return io::certificate_json_text(sc.name, c, omega, version_string());
  });
  return with_status(sc.name, failed, text);
}

/// `ofc loop` (src/cli/loop.cpp): the margins' JSON, with the frequency responses as columns.
py::dict loop(py::handle arg, double skew, int points, const py::object& base_dir) {
  const Document d = document_of(arg, base_dir);
  if (!(skew >= -1.0 && skew <= 1.0)) argument_error("skew", "expected a number in [-1, 1], got " + io::significant(skew, 6));
  if (points < 16 || points > 1000000)
    argument_error("points", "expected an integer in [16, 1000000], got " + std::to_string(points));
  const scenario::Scenario sc = without_gil(d.file, [&] { return load_scenario(d); });
  warn(sc.warnings);
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::string failed;  // the CLI's "the run failed: why" (exit 1): the motion's run or the analysis gave up
  const std::string text = without_gil(d.file, [&]() -> std::string {
    stability::LoopAnalysisOptions lo;
    lo.skew = skew;
    lo.points = points;
    try {
      const stability::LoopAnalysis a = stability::analyse_loop(sc, lo);
      names = stability::loop_csv_columns(a.channels);  // the --csv file's columns and rows
      rows = stability::loop_csv_rows(a);
      return io::loop_json_text(sc.name, a, version_string());
    } catch (const InputError&) {
      throw;
    } catch (const io::JsonError&) {
      throw;                             // without_gil's: the input's fault
    } catch (const std::exception& e) {  // what main reports as "the run failed" (exit 1)
      failed = e.what();
      return {};
    }
  });
  py::dict out = with_status(sc.name, failed, text);
  if (failed.empty()) out["responses"] = columns_of_doubles(names, rows);
  return out;
}

/// `ofc design` (src/cli/design.cpp): feasibility, the search, the verification of its best
/// candidate on the verify seeds with the integrator's tolerances 10x tighter, and the texts of
/// the files the command writes into DIR.
py::dict design(py::handle arg, int jobs, const py::object& base_dir, const py::object& progress_cb) {
  const Document d = document_of(arg, base_dir);
  const int threads = jobs_of(jobs);
  Progress progress(progress_cb);
  const io::DesignFile file =
      without_gil(d.file, [&] { return d.from_dict() ? io::parse_design(d.text, d.file) : io::load_design(d.path); });
  const design::DesignSpec& spec = file.spec;
  std::optional<design::Evaluator> evaluator;
  without_gil(d.file, [&] { evaluator.emplace(spec); });  // checks every parameter path against the base
  warn(spec.base.warnings);
  const design::FeasibilityReport feasibility = without_gil(d.file, [&] { return design::check_feasibility(spec); });
  py::dict out;
  out["name"] = spec.name;
  out["notes"] = feasibility.notes;
  py::list infeasible;
  for (const auto& f : feasibility.infeasible) {
    py::dict i;
    i["requirement"] = spec.requirements[f.requirement].key;
    i["reason"] = f.reason;
    infeasible.append(i);
  }
  out["infeasible"] = infeasible;
  out["pass"] = false;
  for (const char* k : {"stop_reason", "search", "best", "parameters", "verify", "scenario", "loop", "certificate", "export"})
    out[k] = py::none();
  if (!feasibility.infeasible.empty()) {  // refused before any search, as the CLI does (exit 1)
    out["requirements"] = columns_of_csv(io::requirements_csv_text(io::requirement_rows(spec, nullptr, feasibility)));
    return out;
  }
  design::SearchOptions so;
  so.jobs = threads;
  so.stop = &progress.stop();
  so.on_evaluation = [&](std::size_t k, const design::CandidateResult&, bool) {
    progress.report(static_cast<double>(k + 1), static_cast<double>(spec.budget.evaluations));
  };
  const design::SearchResult r = without_gil(d.file, [&] { return design::search(*evaluator, so); });
  progress.rethrow();
  out["stop_reason"] = r.stop_reason;
  out["search"] = columns_of_csv(io::search_csv_text(spec, r));
  if (!r.best) {
    out["requirements"] = columns_of_csv(io::requirements_csv_text(io::requirement_rows(spec, nullptr, feasibility)));
    return out;
  }
  const design::CandidateResult& best = r.evaluations[*r.best];
  // The verification: fresh seeds, every corner, tolerances 10x tighter; loop, certify, export.
  const design::Verification ver = without_gil(d.file, [&] { return design::verify(*evaluator, best.p, threads); });
  const design::CandidateResult& v = ver.result;
  // design.json's description, as the CLI writes it (4 significant digits there)
  std::ostringstream desc;
  desc << "ofc design " << spec.file << ": the best of " << r.evaluations.size() << " candidates (worst g "
       << io::significant(best.worst_g, 4) << " on " << spec.search_seeds.size() << " search seeds), verified on "
       << spec.verify_seeds.size() << " seeds: " << (v.pass ? "PASS" : "FAIL") << " (ofc " << version_string() << ")";
  py::dict p;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) p[py::str(spec.parameters[i].path)] = best.p[i];
  out["best"] = *r.best;
  out["parameters"] = p;
  out["pass"] = v.pass;
  out["verify"] = columns_of_csv(io::verify_csv_text(*evaluator, v));
  out["requirements"] = columns_of_csv(io::requirements_csv_text(io::requirement_rows(spec, &v, feasibility)));
  // design.json as `--out .` writes it: robot paths relative to the current directory
  out["scenario"] = from_json(io::design_json_text("design.json", file, best.p, desc.str()));
  // The verification files of DIR: loop.json, certificate.json, export/ (without the SIL replay)
  out["loop"] = ver.loop ? from_json(io::loop_json_text(spec.name, *ver.loop, version_string())) : py::object(py::none());
  out["loop_error"] = ver.loop_error;
  out["certificate"] = ver.certificate
                           ? from_json(io::certificate_json_text(spec.name, *ver.certificate, ver.omega, version_string()))
                           : py::object(py::none());
  out["certificate_error"] = ver.certificate_error;
  if (ver.code) {
    py::dict code;
    code["header_name"] = ver.code->header_name;
    code["header"] = ver.code->header;
    code["source_name"] = ver.code->source_name;
    code["source"] = ver.code->source;
    out["export"] = code;
  } else {
    out["export"] = py::none();
  }
  out["export_error"] = ver.export_error;
  return out;
}

}  // namespace

void bind_analyses(py::module_& m) {
  m.def("certify", &certify, py::arg("scenario"), py::kw_only(), py::arg("noise_sigmas") = 4.0, py::arg("linear_only") = false,
        py::arg("base_dir") = py::none(),
        R"(Ultimate bounds and a region of the sampled, quantised loop at rest (`ofc certify --json`).

noise_sigmas: K, the noise part of the error box (K sigma per channel); linear_only: skip the
nonlinear certificate. Returns the JSON certificate as a dict with status "ok", or, when no
certificate exists (the CLI's exit 1, e.g. a spectral radius not below 1), {scenario, status:
why}. Raises ofc.InputError for invalid input (continuous time, no sensor).)");
  m.def("loop", &loop, py::arg("scenario"), py::kw_only(), py::arg("skew") = 0.0, py::arg("points") = 2000,
        py::arg("base_dir") = py::none(),
        R"(Gain, phase, delay and disk margins of the sampled loop at the plant input (`ofc loop`).

skew: sigma in [-1, 1] of the disk margins; points: the frequency grid. Returns the --json
report as a dict with status "ok" (`stable` False: the CLI's exit 1, margins null) and responses
(the --csv file's frequency responses as float64 columns); or, when the motion's run or the
analysis fails (the CLI's "the run failed", exit 1), {scenario, status: why}.)");
  m.def("design", &design, py::arg("design"), py::kw_only(), py::arg("jobs") = 0, py::arg("base_dir") = py::none(),
        py::arg("progress") = py::none(),
        R"(From requirements to a verified design (`ofc design`).

Returns a dict: name, notes and infeasible (the feasibility check: a non-empty list means no
search), stop_reason, search (search.csv as columns), best (its row), parameters ({path:
value}), verify (verify.csv as columns), requirements (requirements.csv as columns), scenario
(design.json, robot paths relative to the current directory), loop, certificate (loop.json,
certificate.json of the designed scenario, or None and loop_error, certificate_error say why),
export (export/'s C texts, or None and export_error) and pass (the CLI's exit 0). Not run: the
SIL replay of the exported C and report.md (the CLI's, which compiles the C).
progress(candidates, budget) after each candidate; an exception it raises stops the search.)");
}

}  // namespace ofc::python
