// `ofc certify`: a guarantee for the sampled, quantised loop at rest after its motion
// (docs/reference/certify.md): l1 and ellipsoid ultimate bounds, a certified region, the attaining
// measurement error sequence.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/version.hpp"
#include "io/certificate_json.hpp"
#include "io/measurement_error_trace.hpp"
#include "io/number_text.hpp"
#include "io/scenario.hpp"
#include "stability/analysis.hpp"
#include "stability/certificate.hpp"

namespace ofc::cli {

void add_certify(CLI::App& app, CertifyOptions& opt) {
  auto* sub = app.add_subcommand("certify",
                                 "Certify the sampled, quantised loop at rest: ultimate bounds of every error coordinate and a "
                                 "region (docs/reference/certify.md)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file (sampled data with a sensor)")->required();
  sub->add_option("--json", opt.json, "Write the certificate as JSON to this file");
  sub->add_option("--noise-sigmas", opt.noise_sigmas, "K: the noise part of the error box is K sigma per channel (default 4)");
  sub->add_option(
      "--adversarial", opt.adversarial,
      "Write the measurement error sequence that attains the largest l1 bound (CSV t,w_1..w_m) for simulate --measurement-error");
  sub->add_flag("--linear-only", opt.linear_only, "Skip the nonlinear certificate (the level set of V)");
}

namespace {

std::string num(double v) { return io::significant(v, 6); }

void print(const scenario::Scenario& sc, const stability::Certificate& c, std::optional<double> omega, std::ostream& o) {
  const auto& M = c.model;
  o << "ofc certify: " << sc.name << " (" << sc.file << ")\n"
    << "Loop at rest after t = " << num(c.rest_time) << " s, sampled at T = " << num(c.period) << " s";
  if (c.commands_in_flight > 0)
    o << ", actuator delay " << num(c.delay) << " s (" << c.commands_in_flight << " commands in flight)";
  o << "; " << M.A.rows() << " states\n"
    << "Noise-free fixed point of the one-sample map (" << M.iterations << " Newton steps, residual " << num(M.residual)
    << "): offset from the desired state";
  if (M.n_pos) o << " ||x~_d|| = " << num(M.offset_pos());
  if (M.n_att) o << " ||eps~_d|| = " << num(M.offset_att());
  if (M.n_est) o << " ||e_e|| = " << num(M.offset_est());
  o << "\nSpectral radius of A there: " << std::setprecision(10) << M.spectral_radius << "\n";
  o << "Measurement error box wbar_i = q_i/2 + K sigma_i, K = " << num(c.noise_sigmas) << ":";
  for (int i = 0; i < c.wbar.size(); ++i) o << " " << num(c.wbar(i));
  o << "\n";
  if (c.has_noise)
    o << "  the noise part holds per sample and channel with probability erf(K/sqrt 2) = " << std::setprecision(10)
      << c.noise_probability << " (over " << c.wbar.size() << " channels: " << num(std::pow(c.noise_probability, c.wbar.size()))
      << "); the quantiser's part always\n";
  else
    o << "  no noise: the box is the quantiser's, the bound is deterministic\n";
  o << "Ultimate bounds on the deviation from the fixed point (|e_j - e_j*| for every k after the error acts):\n"
    << "  coordinate              l1 bound       (tail, terms)          ellipsoid\n";
  for (const auto& b : c.bounds)
    o << "  " << std::left << std::setw(24) << stability::coordinate_name(b) << std::right << std::setw(12) << num(b.l1.bound)
      << "   (" << num(b.l1.tail) << ", " << b.l1.terms << ")" << std::setw(16) << num(b.ellipsoid) << "\n";
  o << "  l1: peak-to-peak sum truncated at N terms, tail bounded in the Lyapunov norm P = A'PA + I; attained by the sign\n"
       "  sequence (--adversarial). Ellipsoid: invariant {x'Px <= 1} from the Stein family (alpha = "
    << num(c.ellipsoid.alpha) << ", ||A||_P = " << std::setprecision(10) << c.ellipsoid.gamma << ")\n";
  if (c.region) {
    const auto& r = *c.region;
    if (r.exists)
      o << "Region (nonlinear, the full one-sample map): V = x'Px <= c = " << num(r.level)
        << ", lambda = " << std::setprecision(10) << r.lambda << ", mu = " << num(r.mu)
        << "\n  radius in zeta (33): " << num(r.radius) << " (the invariant set c = 1: " << num(r.radius_at_one) << ")";
    else
      o << "Region: none certified: " << r.reason << "\n  radius in zeta of the linear invariant set: " << num(r.radius_at_one);
    o << (omega ? "; Theorem 1's Omega_rho: " + num(*omega) : std::string("; Theorem 1 gives no Omega_rho")) << "\n";
    o << "  method: sampled (" << r.points << " map evaluations at the level, " << r.evaluations << " in all, Lipschitz slope "
      << num(r.lipschitz) << ", margin " << num(r.margin) << "): evidence, not proof\n";
  }
  o << "Not certified:";
  if (c.saturation_outside) o << " the actuator's limit / rate limit (a saturated loop is not the map certified);";
  if (c.has_noise) o << " noise beyond K sigma;";
  o << " the motion before t = " << num(c.rest_time) << " s\n";
}

}  // namespace

int run_certify(const CertifyOptions& opt) {
  const scenario::Scenario sc = io::load_scenario(opt.scenario);
  for (const auto& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  stability::CertifyOptions co;  // certify() refuses K <= 0 naming --noise-sigmas (one check, not two)
  co.noise_sigmas = opt.noise_sigmas;
  co.nonlinear = !opt.linear_only;
  stability::Certificate c;
  try {
    c = stability::certify(sc, co);
  } catch (const std::domain_error& e) {
    std::cout << "ofc certify: " << sc.name << ": " << e.what() << "\n";
    return 1;
  } catch (const InputError&) {
    throw;  // bad input: main prints it with its key path and exits 2
  } catch (const std::runtime_error& e) {
    std::cerr << "ofc: error: " << sc.file << ": " << e.what() << "\n";
    return 2;
  }
  std::optional<double> omega;
  if (sc.output_feedback()) {
    const stability::Analysis a = stability::analyse(sc, {std::nullopt, false, false});
    if (a.rho_max.exists) omega = a.region.radius;
  }
  print(sc, c, omega, std::cout);
  if (!opt.json.empty()) io::write_certificate_json(opt.json, sc.name, c, omega, version_string());
  if (!opt.adversarial.empty()) {
    const Eigen::MatrixXd W = stability::adversarial_sequence(c, c.worst);
    const double T = c.period;
    const long K = static_cast<long>(std::floor(c.t_final / T * (1.0 + 1e-9)));
    const long rest = static_cast<long>(std::ceil(c.rest_time / T * (1.0 - 1e-9)));
    const long first = std::max(rest, K - static_cast<long>(W.rows()));
    const long peak = first + W.rows();
    const auto& b = c.bounds[c.worst];
    const std::string comment = "attains " + num(W.rows() == b.l1.terms ? b.l1.partial : 0.999 * b.l1.partial) +
                                " of the l1 bound " + num(b.l1.bound) + " on " + stability::coordinate_name(b) +
                                " at t = " + num(peak * T) + " s";
    io::write_measurement_error(opt.adversarial, W, first, T, comment);
    std::cout << "Wrote " << opt.adversarial << ": " << W.rows() << " samples from t = " << num(first * T) << " s; the peak of "
              << stability::coordinate_name(b) << " is at t = " << num(peak * T) << " s"
              << (peak > K ? " (after the scenario's t_final: extend simulation.t_final to see it)" : "") << "\n";
  }
  return 0;
}

}  // namespace ofc::cli
