#include "stability/certificate.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "scenario/assembly.hpp"
#include "scenario/input_error.hpp"

namespace ofc::stability {

std::string coordinate_name(const CoordinateBound& b) {
  const std::string k = std::to_string(b.component + 1);
  switch (b.block) {
    case CoordinateBound::Block::position:
      return "x~_d," + k;
    case CoordinateBound::Block::attitude:
      return "eps~_d," + k + " (body " + std::to_string(b.body + 1) + ")";
    case CoordinateBound::Block::estimate:
      return "e_e," + k;
  }
  return "?";
}

Certificate certify(const scenario::Scenario& sc, const CertifyOptions& opt) {
  if (!(sc.period > 0.0))
    throw InputError(
        sc.file, "sampling.period",
        "expected a sampling period > 0: certify bounds the sampled, quantised loop (a continuous-time scenario has none)");
  if (!(opt.noise_sigmas > 0.0) || !std::isfinite(opt.noise_sigmas))
    throw InputError(
        "command line", "--noise-sigmas", "expected a number K > 0, got " + [&] {
          std::ostringstream os;
          os << opt.noise_sigmas;
          return os.str();
        }());
  scenario::Setup setup = scenario::build_setup(sc);
  if (!setup.sensor)
    throw InputError(
        sc.file, "sensor",
        "expected a sensor block: certify bounds the error its quantiser and noise cause (an exact measurement has none)");
  Certificate cert;
  cert.noise_sigmas = opt.noise_sigmas;
  const int m = setup.sensor->channel_count();
  cert.wbar.resize(m), cert.q.resize(m), cert.sigma.resize(m);
  for (int i = 0; i < m; ++i) {
    const sensors::ChannelSpec& ch = setup.sensor->channel(i);
    cert.q(i) = ch.bits > 0 ? (ch.hi - ch.lo) / std::ldexp(1.0, ch.bits) : 0.0;
    cert.sigma(i) = ch.noise_std;
    cert.wbar(i) = cert.q(i) / 2 + opt.noise_sigmas * ch.noise_std;
    if (ch.noise_std > 0) cert.has_noise = true;
  }
  cert.noise_probability = cert.has_noise ? std::erf(opt.noise_sigmas / std::sqrt(2.0)) : 1.0;
  if (setup.options.actuator) {
    const auto& a = *setup.options.actuator;
    for (double v : a.limit) cert.saturation_outside = cert.saturation_outside || std::isfinite(v);
    for (double v : a.rate_limit) cert.saturation_outside = cert.saturation_outside || std::isfinite(v);
    cert.delay = a.delay;
  }

  OneSampleMap map(setup);
  cert.commands_in_flight = map.commands_in_flight();
  cert.rest_time = map.rest_time();
  cert.period = map.period();
  cert.t_final = setup.options.t_final;
  cert.model = linearise_at_fixed_point(map, opt.fixed_point);
  const SampledLinearModel& M = cert.model;
  if (!(M.spectral_radius < 1.0))
    throw std::domain_error("no certificate exists: the sampled loop's spectral radius at its fixed point is " +
                            std::to_string(M.spectral_radius) + " >= 1 (not locally stable)");
  const std::vector<L1Bound> l1 = l1_bounds(M.A, M.B, M.E, cert.wbar, opt.l1);
  std::vector<double> l1_values;
  for (const auto& b : l1) l1_values.push_back(b.bound);
  cert.ellipsoid = invariant_ellipsoid(M.A, M.B, M.E, cert.wbar, l1_values);
  for (int j = 0; j < M.E.rows(); ++j) {
    CoordinateBound b;
    if (j < M.n_pos) b.block = CoordinateBound::Block::position, b.component = j;
    else if (j < M.n_pos + M.n_att)
      b.block = CoordinateBound::Block::attitude, b.body = (j - M.n_pos) / 3, b.component = (j - M.n_pos) % 3;
    else
      b.block = CoordinateBound::Block::estimate, b.component = j - M.n_pos - M.n_att;
    b.l1 = l1[j];
    b.ellipsoid = cert.ellipsoid.bounds[j];
    cert.bounds.push_back(b);
    if (b.l1.bound > cert.bounds[cert.worst].l1.bound) cert.worst = j;
  }
  if (opt.nonlinear) {
    // Candidates for V: the bounds' ellipsoid (elongated: it weighs only the error outputs), and
    // members of the Stein family weighted by zeta (33), round where the region is measured;
    // the largest zeta radius is kept.
    NonlinearOptions no = opt.region;
    no.seed = sc.sensor.seed;
    cert.region = nonlinear_certificate(map, M, cert.ellipsoid, cert.wbar, no);
    const int d = static_cast<int>(M.A.rows());
    Eigen::MatrixXd Q = M.Z.transpose() * M.Z;
    Q += 1e-2 * Q.trace() / d * Eigen::MatrixXd::Identity(d, d);
    const double r2 = M.spectral_radius * M.spectral_radius;
    for (double s : {0.5, 0.1, 0.02}) {
      const InvariantEllipsoid e = stein_ellipsoid(M.A, M.B, cert.wbar, Q, r2 + (1 - r2) * s);
      if (!(e.gamma < 1.0)) continue;
      NonlinearCertificate r = nonlinear_certificate(map, M, e, cert.wbar, no);
      r.evaluations += cert.region->evaluations;
      if (r.exists && (!cert.region->exists || r.radius > cert.region->radius)) {
        cert.region = r;
        cert.region_ellipsoid = e;
      } else {
        cert.region->evaluations = r.evaluations;
      }
    }
    if (!cert.region_ellipsoid) cert.region_ellipsoid = cert.ellipsoid;
  }
  return cert;
}

Eigen::MatrixXd adversarial_sequence(const Certificate& c, int index, double fraction) {
  const auto& M = c.model;
  const Eigen::RowVectorXd row = M.E.row(index);
  const long n = terms_for_fraction(M.A, M.B, row, c.wbar, fraction * c.bounds[index].l1.partial);
  return attaining_signs(M.A, M.B, row, c.wbar, std::min(n, c.bounds[index].l1.terms));
}

}  // namespace ofc::stability
