#include "stability/noise_prediction.hpp"

#include <cmath>
#include <stdexcept>

#include "stability/bounds.hpp"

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
    if (add.norm() <= 1e-15 * P.norm()) return 0.5 * (P + P.transpose());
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
  p.chatter = std::sqrt((CA * P * CA.transpose()).trace() + (CBD * S * CBD.transpose()).trace() +
                        (m.D * S * m.D.transpose()).trace());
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

NoisePrediction predict_noise(const scenario::Setup& setup, const Linearisation& lin, const MeasurementSensitivity& model) {
  if (!lin.sampled || !setup.sensor) throw std::invalid_argument("the noise prediction needs a sampled-data loop with a sensor");
  if (!(lin.spectral_radius < 1.0))
    throw std::domain_error("no stationary covariance: the sampled loop is not locally stable (spectral radius >= 1)");
  std::vector<sensors::ChannelSpec> channels;
  for (int i = 0; i < setup.sensor->channel_count(); ++i) channels.push_back(setup.sensor->channel(i));
  NoisePrediction out;
  out.end = predict(model, measurement_variance(channels));
  out.levels_per_sample = levels_per_sample(setup, channels);
  return out;
}

NoisePrediction predict_noise(scenario::Setup& setup, const LinearisationOptions& options) {
  if (!(setup.options.T > 0.0) || !setup.sensor)
    throw std::invalid_argument("the noise prediction needs a sampled-data loop with a sensor");
  MeasurementSensitivity model;
  const Linearisation lin = linearise(setup, options, &model);
  return predict_noise(setup, lin, model);
}

}  // namespace ofc::stability
