// `ofc check`: Theorem 1's gain conditions (B11)-(B14), the region estimate (B15)-(B16) and the
// local linearisation about the end of the motion (docs/model.md §4, docs/cli.md); `--synthesize` proposes gains.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/version.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"
#include "io/result_files.hpp"
#include "io/scenario.hpp"
#include "io/scenario_edit.hpp"
#include "scenario/assembly.hpp"
#include "stability/analysis.hpp"
#include "stability/synthesis.hpp"

namespace ofc::cli {

void add_check(CLI::App& app, CheckOptions& opt) {
  auto* sub = app.add_subcommand(
      "check", "Check the gain conditions (B11)-(B14) of Theorem 1 and the local stability of a scenario (docs/model.md §4)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file (output_feedback controller)")->required();
  auto* rho = sub->add_option_function<double>(
      "--rho", [&opt](double r) { opt.rho = r, opt.rho_given = true; },
      "Radius rho in (0, 1) of B_rho to check (default: the largest for which (B11)-(B14) hold)");
  sub->add_option("--json", opt.json, "Write the report as JSON to this file (docs/cli.md)");
  auto* syn = sub->add_flag("--synthesize", opt.synthesize,
                            "Propose the smallest K_p, K_v, L_p, L_v (each scaled by one factor, block ratios and "
                            "Lambda_d, Lambda_e kept) satisfying (B11)-(B14) at --rho, and write them as a scenario");
  syn->needs(rho);
  sub->add_option("--out", opt.out, "Synthesised scenario file (default: results/<name>_synthesized.json)")->needs(syn);
}

namespace {

/// What `check` prints: the analysis and the scenario it is of.
struct Report : stability::Analysis {
  scenario::Scenario scenario;
};

Report make_report(const scenario::Scenario& sc, std::optional<double> rho) {
  Report r;
  static_cast<stability::Analysis&>(r) = stability::analyse(sc, {rho, true, true});
  r.scenario = sc;
  return r;
}

std::string num(double v) { return io::significant(v, 6); }

/// The noise prediction (docs/model.md §4), when the scenario is sampled with a sensor.
void print_prediction(const Report& r, std::ostream& o) {
  if (!r.prediction) {
    if (!r.prediction_error.empty()) o << "Predicted noise response: not available: " << r.prediction_error << "\n";
    return;
  }
  const auto& p = r.prediction->end;
  o << "Predicted noise response at rest at the end of the motion (linearisation, quantiser as white noise q^2/12):\n"
    << "  chatter = " << num(p.chatter);
  if (p.has_position) o << ", rms ||x~_d|| = " << num(p.rms_pos);
  if (p.has_attitude) o << ", rms ||eps~_d|| = " << num(p.rms_att);
  if (p.has_observer) o << ", rms ||e_e|| = " << num(p.rms_est);
  o << ", rms command fluctuation = " << num(p.rms_command) << "\n";
  if (const auto& m = r.prediction->motion) {
    o << "Predicted along the run (time-varying linearisation about the noise-free run, averaged as the metrics):\n"
      << "  chatter = " << num(m->chatter);
    if (m->has_position) o << ", rms_pos = " << num(m->rms_pos);
    if (m->has_attitude) o << ", rms_att = " << num(m->rms_att);
    if (m->has_observer) o << ", rms ||e_e|| = " << num(m->rms_est);
    o << "\n";
  } else if (!r.prediction->motion_error.empty()) {
    o << "Predicted along the run: " << r.prediction->motion_error << "\n";
  }
  if (r.prediction->levels_per_sample)
    o << "  quantiser levels crossed per sample along the motion: " << num(*r.prediction->levels_per_sample)
      << " (the white-noise quantiser model holds while the state sweeps the levels, not at rest without noise)\n";
}

void print_report(const Report& r, std::ostream& o) {
  const auto& b = r.bounds;
  const auto& g = r.eig;
  o << "ofc check: " << r.scenario.name << " (" << r.scenario.file << ")\n"
    << "Bounds from the controller's model over the commanded motion:\n"
    << "  M_m = " << num(b.M_m) << ", M_M = " << num(b.M_M) << ", C_M = " << num(b.C_M) << ", v_dM = " << num(b.v_dM)
    << "\n  method: " << b.method << "\n"
    << "Gains: lambda_dM = " << num(g.lambda_dM) << ", k_pm = " << num(g.k_pm) << ", k_pM = " << num(g.k_pM)
    << ", k_vm = " << num(g.k_vm) << ", k_vM = " << num(g.k_vM) << ", l_pm = " << num(g.l_pm) << ", l_vm = " << num(g.l_vm)
    << "\n";
  if (r.rho_max.exists)
    o << "Largest rho in (0, 1) with (B11)-(B14): rho_max = " << std::setprecision(10) << r.rho_max.rho << " ("
      << stability::condition_name(r.rho_max.binding) << " binds)\n";
  else
    o << "No rho in (0, 1) satisfies (B11)-(B14): " << stability::condition_name(r.rho_max.binding)
      << " fails even as rho -> 0+\n";
  o << (r.rho_given        ? "At the asked rho = "
        : r.rho_max.exists ? "At rho = rho_max = "
                           : "In the limit rho -> 0+, rho = ")
    << num(r.conditions.rho) << ":\n"
    << "  cond        lhs            rhs            margin         holds\n";
  for (int i = 0; i < 4; ++i) {
    const auto& B = r.conditions.B[i];
    o << "  " << std::left << std::setw(6) << stability::condition_name(i) << std::right << std::setw(15) << num(B.lhs)
      << std::setw(15) << num(B.rhs) << std::setw(15) << num(B.margin()) << "   " << (B.holds() ? "yes" : "NO") << "\n";
  }
  o << "Region of attraction estimate (B15)-(B16): c_m = " << num(r.region.c_m) << ", c_M = " << num(r.region.c_M)
    << ", radius of Omega_rho = rho sqrt(c_m/c_M) = " << num(r.region.radius) << "\n"
    << "Initial state: ||zeta(0)|| = " << num(r.initial_norm) << (r.initial_norm < r.region.radius ? " < " : " >= ")
    << num(r.region.radius)
    << (r.inside() ? ": inside Omega_rho, Theorem 1 guarantees convergence from it\n"
                   : ": Theorem 1 does not guarantee convergence from it\n");
  if (!r.departures.empty()) {
    o << "  (Theorem 1 assumes continuous time, exact measurements and an exact model;\n   this scenario has ";
    for (std::size_t i = 0; i < r.departures.size(); ++i) o << (i ? ", " : "") << r.departures[i].what;
    o << ")\n  What is certified of each (docs/reference/certify.md):\n";
    for (const auto& d : r.departures) o << "    " << d.what << ": " << d.certify << "\n";
  }
  if (!r.ok())
    o << "Note: (B11)-(B14) are sufficient, not necessary, conservative and not invariant under a change of units;\n"
         "      failing them does not mean the loop is unstable: see the linearisation below.\n";
  o << "Linearisation about the end of the motion (beyond the paper; the same model and controller code as simulate):\n";
  if (!r.lin) {
    o << "  not available: " << r.lin_error << "\n";
    return;
  }
  const auto& L = *r.lin;
  const std::complex<double> slowest = L.eigenvalues.front();
  o << "  continuous time: max Re(eig) = " << num(L.max_real_part) << " 1/s, slowest eigenvalue " << num(slowest.real())
    << (slowest.imag() != 0 ? " +/- " + num(std::abs(slowest.imag())) + "i" : "") << " ("
    << (L.max_real_part < 0 ? "locally exponentially stable" : "NOT locally stable") << ", " << L.dimension << " states)\n";
  if (L.sampled)
    o << "  sampled at T = " << num(L.period) << " s (forward-Euler observer): spectral radius = " << std::setprecision(8)
      << L.spectral_radius << ", ln(radius)/T = " << num(std::log(L.spectral_radius) / L.period) << " 1/s ("
      << (L.spectral_radius < 1 ? "locally stable" : "NOT locally stable") << ")\n";
  if (L.has_actuator) {
    o << "  with the actuator's delay d = " << num(L.delay) << " s (" << L.delayed_commands
      << " held commands in flight; limit and rate limit are outside the linearisation)\n";
    if (L.delay_limit)
      o << "  largest delay with a spectral radius below 1: " << num(*L.delay_limit) << " s (" << num(*L.delay_limit / L.period)
        << " T)\n";
    else if (!L.stable_without_delay)
      o << "  largest delay with a spectral radius below 1: none (not locally stable even without a delay)\n";
    else
      o << "  largest delay with a spectral radius below 1: beyond the " << num(L.delay_limit_bound) << " s searched\n";
  }
  print_prediction(r, o);
}

}  // namespace

int run_check(const CheckOptions& opt) {
  const scenario::Scenario sc = io::load_scenario(opt.scenario);
  for (const auto& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  if (opt.rho_given && !(opt.rho > 0.0 && opt.rho < 1.0))
    throw InputError("command line", "--rho", "expected a number in (0, 1), got " + num(opt.rho));
  const Report r = make_report(sc, opt.rho_given ? std::optional<double>(opt.rho) : std::nullopt);
  print_report(r, std::cout);
  if (!opt.json.empty()) io::write_check_json(opt.json, sc.name, r, version_string());
  if (!opt.synthesize) return r.ok() ? 0 : 1;

  scenario::Setup setup = scenario::build_setup(sc);
  const stability::Synthesis syn = stability::synthesize(r.bounds, setup.gains, opt.rho);
  const std::string out = opt.out.empty() ? "results/" + sc.name + "_synthesized.json" : opt.out;
  io::write_synthesized_scenario(out, opt.scenario, sc, syn.factor, syn.rho, version_string());
  const char* names[4] = {"K_p", "K_v", "L_p", "L_v"};
  std::cout << "\nSynthesis at rho = " << num(opt.rho)
            << " (Lambda_d, Lambda_e kept; each of K_p, K_v, L_p, L_v scaled by one factor):\n";
  for (int i = 0; i < 4; ++i)
    std::cout << "  " << names[i] << " x " << num(syn.factor[i])
              << (syn.minimal[i] ? "" : " (unconstrained by (B11)-(B14): kept as in the scenario)") << "\n";
  std::cout << "These are the smallest gains of this form for which Theorem 1 applies at rho, not gains tuned for\n"
               "performance: see the local rate of their linearisation below.\n"
            << "Wrote " << out << "; its check:\n\n";
  const Report s = make_report(io::load_scenario(out), opt.rho);
  print_report(s, std::cout);
  return s.ok() ? 0 : 1;
}

}  // namespace ofc::cli
