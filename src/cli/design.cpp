// `ofc design DESIGN.json`: requirements in, a verified design out (docs/reference/design.md).
// Before any search the requirements no parameter can meet are reported (exit 1); then the
// search (design/search.hpp), the verification of its best candidate on the `verify` seeds with
// the integrator's tolerances 10x tighter, and the files of DIR. Exit 0 when every requirement
// passes the verification, 1 when one fails or is infeasible, 2 for invalid input.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/progress.hpp"
#include "cli/version.hpp"
#include "design/feasibility.hpp"
#include "design/search.hpp"
#include "design/sil_replay.hpp"
#include "design/verification.hpp"
#include "io/design_file.hpp"
#include "io/design_report.hpp"
#include "io/design_results.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"

namespace ofc::cli {

void add_design(CLI::App& app, DesignOptions& opt) {
  auto* sub = app.add_subcommand("design", "From requirements to a verified design (docs/reference/design.md)");
  sub->add_option("design", opt.design, "Design JSON file")->required();
  sub->add_option("--out", opt.out, "Folder of the design's files (default: results/<name>/)");
  sub->add_option("-j,--jobs", opt.jobs, "Threads per candidate (default: all cores)")->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", opt.quiet, "No progress line");
  add_progress_flag(sub, opt.progress);
}

namespace {

std::string num(double x) { return io::significant(x, 4); }

void print_rows(const std::vector<io::RequirementRow>& rows) {
  std::cout << "\n  " << std::left << std::setw(44) << "requirement" << std::right << std::setw(12) << "value" << std::setw(12)
            << "bound" << std::setw(10) << "margin"
            << "  verdict\n";
  for (const auto& r : rows)
    std::cout << "  " << std::left << std::setw(44) << r.requirement << std::right << std::setw(12) << r.value << std::setw(12)
              << r.bound << std::setw(10) << r.margin << "  " << r.verdict << "\n";
}

}  // namespace

int run_design(const DesignOptions& opt) {
  const io::DesignFile file = io::load_design(opt.design);
  const design::DesignSpec& spec = file.spec;
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string dir = (opt.out.empty() ? "results/" + spec.name : opt.out) + "/";
  for (const char* f : {"design.json", "requirements.csv", "requirements.md", "search.csv", "verify.csv"})
    io::check_writable(dir + f);
  for (const std::string& f : io::verification_files()) io::check_writable(dir + f);
  const design::Evaluator evaluator(spec);  // checks every parameter path against the base
  for (const auto& w : spec.base.warnings) std::cerr << "warning: " << w << "\n";
  std::cout << spec.name << ": " << spec.parameters.size() << " parameters, " << spec.requirements.size() << " requirements, "
            << evaluator.corners().size() << " model corner(s) x " << spec.search_seeds.size() << " search seeds, budget "
            << spec.budget.evaluations << " candidates\n";

  // Requirements no parameter can meet: refused before any search.
  const design::FeasibilityReport feasibility = design::check_feasibility(spec);
  for (const auto& n : feasibility.notes) std::cout << "  " << n << "\n";
  if (!feasibility.infeasible.empty()) {
    for (const auto& f : feasibility.infeasible)
      std::cout << "infeasible: " << spec.requirements[f.requirement].key << ": " << f.reason << "\n";
    const auto rows = io::requirement_rows(spec, nullptr, feasibility);
    io::write_requirements_csv(dir + "requirements.csv", rows);
    io::write_requirements_md(dir + "requirements.md", spec.name + ": infeasible", rows, feasibility.notes);
    print_rows(rows);
    std::cout << "\nno search: a requirement is infeasible -> " << dir << "requirements.md\n";
    return 1;
  }

  // The search.
  const std::atomic<bool>& stop = install_interrupt_handlers();
  ProgressLine progress("design", opt.quiet, opt.progress);
  design::SearchOptions so;
  so.jobs = jobs;
  so.stop = &stop;
  double best_g = HUGE_VAL;
  so.on_evaluation = [&](std::size_t k, const design::CandidateResult& c, bool improved) {
    if (improved) best_g = c.worst_g;
    char text[160];
    std::snprintf(text, sizeof text, "%zu/%ld candidates, worst g %.4g%s, best %.4g", k + 1, spec.budget.evaluations, c.worst_g,
                  c.pass ? "" : " (fails)", best_g);
    progress.update(text);
  };
  const design::SearchResult r = design::search(evaluator, so);
  progress.finish();
  io::write_search_csv(dir + "search.csv", spec, r);
  std::cout << "search: " << r.stop_reason << " after " << r.evaluations.size() << " candidates in " << num(r.seconds) << " s -> "
            << dir << "search.csv\n";
  if (!r.best) {
    std::cout << "no candidate evaluated\n";
    return r.interrupted ? interrupt_status() : 1;
  }
  const design::CandidateResult& best = r.evaluations[*r.best];
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    std::cout << "  " << std::left << std::setw(24) << spec.parameters[i].path << std::right << std::setw(12) << num(best.p[i])
              << "   (base " << num(spec.base_values[i]) << ")\n";
  std::cout << "  worst g on the search seeds " << num(best.worst_g) << (best.pass ? "" : " (a requirement fails)") << "\n";

  // Verification: fresh seeds, every corner, tolerances 10x tighter; the designed scenario's
  // margins, certificate, export and its SIL replay. The table says what the verification finds.
  const design::Verification ver = design::verify(evaluator, best.p, jobs);
  const design::CandidateResult& v = ver.result;
  io::write_verify_csv(dir + "verify.csv", evaluator, v);
  std::ostringstream d;
  d << "ofc design " << spec.file << ": the best of " << r.evaluations.size() << " candidates (worst g " << num(best.worst_g)
    << " on " << spec.search_seeds.size() << " search seeds), verified on " << spec.verify_seeds.size()
    << " seeds: " << (v.pass ? "PASS" : "FAIL") << " (ofc " << version_string() << ")";
  io::write_design_json(dir + "design.json", file, best.p, d.str());
  io::write_verification_files(dir, spec.name, ver, version_string());
  design::SilReplay replay;
  // The export tests' tolerance for every system type (docs/reference/export.md).
  if (ver.code) replay = design::run_sil_replay(dir + "export", dir + "export/trace.csv", 1e-12);
  const auto rows = io::requirement_rows(spec, &v, feasibility);
  const std::string title = spec.name + ": " + (v.pass ? "every requirement passes" : "a requirement fails");
  io::write_requirements_csv(dir + "requirements.csv", rows);
  io::write_requirements_md(dir + "requirements.md", title, rows, feasibility.notes);
  io::DesignReport report{title, rows, feasibility.notes, best.p, static_cast<long>(r.evaluations.size()), r.stop_reason, replay};
  io::write_design_report(dir + "report.md", evaluator, ver, report);
  std::cout << "verification on " << spec.verify_seeds.size() << " seeds x " << evaluator.corners().size()
            << " corner(s), integrator tolerances x0.1:";
  print_rows(rows);
  std::cout << "\n  loop margins: "
            << (ver.loop ? (ver.loop->stable && ver.loop->all ? "all-channel disk alpha >= " + num(ver.loop->all->alpha_lower)
                                                              : "none (the loop is not stable)")
                         : "none: " + ver.loop_error)
            << "\n  certificate: "
            << (ver.certificate ? "spectral radius " + num(ver.certificate->model.spectral_radius)
                                : "none: " + ver.certificate_error)
            << "\n  export: "
            << (ver.code ? "export/ofc_controller.{h,c}; SIL replay " +
                               std::string(replay.ran ? (replay.passed ? "PASS: " : "FAIL: ") : "") + replay.summary
                         : "none: " + ver.export_error)
            << "\n";
  std::cout << "\n-> " << dir << "report.md, design.json, requirements.md, requirements.csv, verify.csv"
            << (ver.loop ? ", loop.json" : "") << (ver.certificate ? ", certificate.json" : "") << (ver.code ? ", export/" : "")
            << "\n";
  if (r.interrupted) {
    std::cout << "interrupted: the best candidate so far is verified and written\n";
    return interrupt_status();
  }
  return v.pass ? 0 : 1;
}

}  // namespace ofc::cli
