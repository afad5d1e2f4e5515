#include "stability/noise_prediction.hpp"

#include <cmath>
#include <stdexcept>

#include "controllers/controller.hpp"
#include "stability/bounds.hpp"
#include "stability/chart.hpp"

namespace ofc::stability {

// Smith's doubling rather than a Kronecker solve: P = sum_k A^k Q A^kT, and after j doublings
//   P_j+1 = P_j + A_j P_j A_j^T,  A_j+1 = A_j^2
// P_j holds the first 2^j terms. Each step costs O(d^3) for the chart dimension d (12 for the
// spacecraft, 24 for the arm, up to ~100), against O(d^6) for the LU of the d^2 x d^2 matrix
// I - A (x) A; the loops here have multipliers close to 1 (Lambda_d = 0.01 at T = 5 ms gives
// 1 - 2.5e-5), which the doubling covers in ~20 steps, and every term added is positive
// semidefinite, so P stays symmetric positive semidefinite up to round-off.
Eigen::MatrixXd solve_stein(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  Eigen::MatrixXd P = Q, Ak = A;
  for (int j = 0; j < 64; ++j) {
    const Eigen::MatrixXd add = Ak * P * Ak.transpose();
    P += add;
    if (!P.allFinite()) break;
    // max-abs entries, not norm(): the Frobenius norm of a growing (divergent) series overflows
    // to inf before its entries do, and inf <= inf would read as converged.
    if (add.cwiseAbs().maxCoeff() <= 1e-15 * P.cwiseAbs().maxCoeff()) return 0.5 * (P + P.transpose());
    Ak = Ak * Ak;
  }
  throw std::domain_error("no stationary covariance: the sampled loop's spectral radius is not below 1");
}

Eigen::VectorXd measurement_variance(const std::vector<sensors::ChannelSpec>& channels) {
  Eigen::VectorXd S(static_cast<int>(channels.size()));
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const auto& c = channels[i];
    const double q = c.bits > 0 ? (c.hi - c.lo) / std::ldexp(1.0, c.bits) : 0.0;
    S(static_cast<int>(i)) = c.noise_std * c.noise_std + q * q / 12.0;
  }
  return S;
}

namespace {

double rms(const Eigen::VectorXd& e0, const Eigen::MatrixXd& E, const Eigen::MatrixXd& P) {
  return std::sqrt(e0.squaredNorm() + (E * P * E.transpose()).trace());
}

}  // namespace

PredictedNoise predict(const MeasurementSensitivity& m, const Eigen::VectorXd& S_diag) {
  const Eigen::MatrixXd S = S_diag.asDiagonal();
  const Eigen::MatrixXd P = solve_stein(m.A, m.B * S * m.B.transpose());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m.A.rows(), m.A.cols());
  const Eigen::MatrixXd CA = m.C * (m.A - I), CBD = m.C * m.B - m.D;
  PredictedNoise p;
  p.has_position = m.E_pos.rows() > 0;
  p.has_attitude = m.E_att.rows() > 0;
  p.has_observer = m.E_est.rows() > 0;
  p.chatter =
      std::sqrt((CA * P * CA.transpose()).trace() + (CBD * S * CBD.transpose()).trace() + (m.D * S * m.D.transpose()).trace());
  p.rms_pos = rms(m.e_pos0, m.E_pos, P);
  p.rms_att = rms(m.e_att0, m.E_att, P);
  p.rms_est = rms(m.e_est0, m.E_est, P);
  p.rms_command = std::sqrt((m.C * P * m.C.transpose()).trace() + (m.D * S * m.D.transpose()).trace());
  return p;
}

std::optional<double> levels_per_sample(const scenario::Setup& setup, const std::vector<sensors::ChannelSpec>& channels) {
  const double T = setup.options.T, duration = setup.motion->duration();
  const int nc = setup.plant->coordinate_count();
  const int K = std::max(1, static_cast<int>(std::lround(duration / T)));
  double y0[kMaxState];
  for (int j = 0; j < nc; ++j) y0[j] = setup.s0(j);
  setup.plant->normalise(y0);
  const auto y = coordinates_along_motion(*setup.model, *setup.motion, y0, K + 1);
  double sum = 0;
  long count = 0;
  for (int i = 0; i < nc && i < static_cast<int>(channels.size()); ++i) {
    const auto& c = channels[i];
    if (c.bits <= 0) continue;
    const double q = (c.hi - c.lo) / std::ldexp(1.0, c.bits);
    for (int k = 0; k < K; ++k) sum += std::abs(y[k + 1][i] - y[k][i]) / q;
    count += K;
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

PredictedNoise predict_along_run(scenario::Setup& setup, const Eigen::VectorXd& S_diag, long max_linearisations,
                                 const LinearisationOptions& opt) {
  const systems::MechanicalSystem& plant = *setup.plant;
  const systems::Layout L = plant.layout();
  const int nc = plant.coordinate_count(), ns = plant.state_size(), na = plant.actuator_count();
  controllers::Controller* controller = setup.controller.get();
  const controllers::Observer* of = controller->observer();
  const int nw = ns + controller->state_size();
  std::vector<int> quaternions = plant.quaternion_blocks();
  if (of)
    for (int i = 0; i < L.l; ++i) quaternions.push_back(ns + of->q_e_offset(i));
  const detail::Chart chart(nw, quaternions), flat(nc, {});
  const int nd = chart.dim();
  const double T = setup.options.T;
  const long K = static_cast<long>(std::floor(setup.options.t_final / T * (1.0 + 1e-9)));
  if (K > max_linearisations)
    throw std::length_error("not computed: " + std::to_string(K) + " samples, more than the " +
                            std::to_string(max_linearisations) + " linearisations it allows (one per sample)");
  const int stride = 1;
  simulation::IntegratorOptions integ = setup.options.integrator;
  integ.rtol = std::min(integ.rtol, opt.sampled_rtol);
  integ.atol = std::min(integ.atol, opt.sampled_atol);
  simulation::ClosedLoop loop{&plant, setup.motion.get(), controller, nullptr, StateVec()};

  // The nominal run (exact measurements), as run() starts it: w_k and c_k for k = 0..K.
  std::vector<std::vector<double>> w(K + 1, std::vector<double>(nw, 0.0));
  std::vector<Eigen::VectorXd> c(K + 1);
  for (int j = 0; j < ns; ++j) w[0][j] = setup.s0(j);
  plant.normalise(w[0].data());
  controller->init(0.0, w[0].data(), w[0].data() + ns);
  double cbuf[kMaxP];
  for (long k = 0; k <= K; ++k) {
    std::vector<double> next = w[k];
    simulation::sample_step_measured(loop, k * T, T, integ, w[k].data(), next.data(), next.data() + ns, cbuf);
    c[k] = Eigen::Map<const Eigen::VectorXd>(cbuf, na);
    if (k < K) w[k + 1] = std::move(next);
  }

  // The logged errors at sample k (as in linearise), and their Jacobian in the chart at w_k.
  trajectory::DesiredState d;
  auto errors = [&](const std::vector<double>& wk) { return logged_errors(plant, of, ns, d.X_d, wk.data()); };
  // The sensitivities about w_k: [x_k+1 in the chart at w_k+1; c_k] by state and by measurement.
  auto linearise_at = [&](long k, MeasurementSensitivity& m) {
    const long k1 = std::min(k + 1, K);
    auto step = [&](const std::vector<double>& wk, const double* y) {
      std::vector<double> next = wk;
      double cc[kMaxP];
      simulation::sample_step_measured(loop, k * T, T, integ, y, next.data(), next.data() + ns, cc);
      Eigen::VectorXd out(nd + na);
      out << chart.local(w[k1].data(), next.data()), Eigen::Map<const Eigen::VectorXd>(cc, na);
      return out;
    };
    const Eigen::MatrixXd Js =
        detail::jacobian(chart, w[k], opt.h, [&](const std::vector<double>& x) { return step(x, x.data()); });
    std::vector<double> y(w[k].begin(), w[k].begin() + nc);
    plant.normalise(y.data());
    const Eigen::MatrixXd Jm =
        detail::jacobian(flat, y, opt.h, [&](const std::vector<double>& yy) { return step(w[k], yy.data()); });
    m.A = Js.topRows(nd), m.C = Js.bottomRows(na), m.B = Jm.topRows(nd), m.D = Jm.bottomRows(na);
    setup.motion->evaluate(k * T, d);
    const Eigen::MatrixXd E = detail::jacobian(chart, w[k], opt.h, errors);
    m.E_pos = E.topRows(L.n), m.E_att = E.middleRows(L.n, 3 * L.l), m.E_est = E.bottomRows(of ? L.p() : 0);
  };

  const Eigen::MatrixXd S = S_diag.asDiagonal();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(nd, nd);
  MeasurementSensitivity prev, cur;
  long current = -1;
  double dc2 = 0, pos2 = 0, att2 = 0, est2 = 0;
  long rows = 0;
  const int log_every = std::max(1, setup.options.log_every);
  for (long k = 0; k <= K; ++k) {
    const long block = std::min(k / stride * stride, K);
    if (block != current) {
      if (current >= 0) prev = cur;
      linearise_at(block, cur);
      current = block;
    }
    if (k == 0) prev = cur;
    if (k >= 1) {  // P holds P_k-1 here
      const Eigen::MatrixXd G = cur.C * prev.A - prev.C, H = cur.C * prev.B - prev.D;
      dc2 += (c[k] - c[k - 1]).squaredNorm() + (G * P * G.transpose()).trace() + (H * S * H.transpose()).trace() +
             (cur.D * S * cur.D.transpose()).trace();
      P = prev.A * P * prev.A.transpose() + prev.B * S * prev.B.transpose();  // now P_k
    }
    if (k % log_every == 0) {
      setup.motion->evaluate(k * T, d);
      const Eigen::VectorXd e = errors(w[k]);
      const int ne = of ? L.p() : 0;
      pos2 += e.head(L.n).squaredNorm() + (cur.E_pos * P * cur.E_pos.transpose()).trace();
      att2 += e.segment(L.n, 3 * L.l).squaredNorm() + (cur.E_att * P * cur.E_att.transpose()).trace();
      est2 += e.tail(ne).squaredNorm() + (cur.E_est * P * cur.E_est.transpose()).trace();
      ++rows;
    }
    prev = cur;
  }
  PredictedNoise p;
  p.has_position = L.n > 0, p.has_attitude = L.l > 0, p.has_observer = of != nullptr;
  p.chatter = K > 0 ? std::sqrt(dc2 / static_cast<double>(K)) : 0.0;
  p.rms_pos = std::sqrt(pos2 / rows), p.rms_att = std::sqrt(att2 / rows), p.rms_est = std::sqrt(est2 / rows);
  return p;
}

NoisePrediction predict_noise(scenario::Setup& setup, const Linearisation& lin, const MeasurementSensitivity& model,
                              bool along_run) {
  if (!lin.sampled || !setup.sensor) throw std::invalid_argument("the noise prediction needs a sampled-data loop with a sensor");
  if (!(lin.spectral_radius < 1.0))
    throw std::domain_error("no stationary covariance: the sampled loop is not locally stable (spectral radius >= 1)");
  std::vector<sensors::ChannelSpec> channels;
  for (int i = 0; i < setup.sensor->channel_count(); ++i) channels.push_back(setup.sensor->channel(i));
  NoisePrediction out;
  out.end = predict(model, measurement_variance(channels));
  out.levels_per_sample = levels_per_sample(setup, channels);
  if (along_run) try {
      out.motion = predict_along_run(setup, measurement_variance(channels));
    } catch (const std::length_error& e) {
      out.motion_error = e.what();
    }
  return out;
}

NoisePrediction predict_noise(scenario::Setup& setup, const LinearisationOptions& options, bool along_run) {
  if (!(setup.options.T > 0.0) || !setup.sensor)
    throw std::invalid_argument("the noise prediction needs a sampled-data loop with a sensor");
  MeasurementSensitivity model;
  const Linearisation lin = linearise(setup, options, &model);
  return predict_noise(setup, lin, model, along_run);
}

}  // namespace ofc::stability
