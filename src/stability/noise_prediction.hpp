#pragma once
/// Predicted noise-induced error and chatter of a sampled-data loop with a sensor, from its
/// linearisation about the rest at the end of the motion (docs/model.md §4; beyond the paper).
///
/// Model: x_k+1 = A x_k + B m_k, c_k = C x_k + D m_k (stability::MeasurementSensitivity), the
/// measurement error m white with independent channels of variance
///   S_ii = sigma_i^2 + q_i^2 / 12,  sigma_i the noise standard deviation (sqrt(P/T) or std),
///   q_i = (hi - lo) / 2^bits the quantiser step (0 without a quantiser),
/// the quantiser's error read as uniform white noise on [-q/2, q/2]. The stationary covariance
/// P_x = A P_x A^T + B S B^T then gives
///   rms of an error e = e0 + E x:  sqrt(|e0|^2 + tr(E P_x E^T)),
///   chatter^2 = E||c_k - c_k-1||^2 = tr(C(A-I)P_x(A-I)^T C^T) + tr((CB-D) S (CB-D)^T) + tr(D S D^T)
/// (c_k - c_k-1 = C(A-I)x_k-1 + (CB - D)m_k-1 + D m_k, the three terms independent).
///
/// The quantiser's error is white only while the measured coordinates cross several quantiser
/// levels per sample (or noise larger than q dithers it): `levels_per_sample` says how many they
/// cross along the commanded motion; at rest without noise the model does not hold.
#include <optional>
#include <string>
#include <vector>

#include "scenario/assembly.hpp"
#include "stability/linearisation.hpp"

namespace ofc::stability {

/// The stationary covariance of x_k+1 = A x_k + w_k, cov(w) = Q: the solution P of the Stein
/// (discrete Lyapunov) equation P = A P A^T + Q. Requires the spectral radius of A below 1
/// (throws std::domain_error when the series does not converge).
Eigen::MatrixXd solve_stein(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Per-channel variance S_ii of the measurement error (see above).
Eigen::VectorXd measurement_variance(const std::vector<sensors::ChannelSpec>& channels);

struct PredictedNoise {
  bool has_position = false;  ///< n > 0 (rms_pos is meaningful)
  bool has_attitude = false;  ///< l > 0 (rms_att is meaningful)
  bool has_observer = false;  ///< rms_est is meaningful
  double chatter = 0;         ///< sqrt(E||c_k - c_k-1||^2), as the `chatter` metric
  double rms_pos = 0;         ///< rms of ||x~_d||
  double rms_att = 0;         ///< rms of ||eps~_d|| (stacked over the bodies)
  double rms_est = 0;         ///< rms of ||e_e||
  double rms_command = 0;     ///< rms of the command's fluctuation about its rest value, sqrt(tr(C P C^T + D S D^T))
};

/// The prediction from the linear model and the channel variances S (diagonal).
PredictedNoise predict(const MeasurementSensitivity& model, const Eigen::VectorXd& S);

struct NoisePrediction {
  PredictedNoise end;                       ///< the loop at rest at the end of the motion
  std::optional<PredictedNoise> motion;     ///< along the run, averaged as the metrics average (when asked)
  std::string motion_error;                 ///< why `motion` is absent although asked
  std::optional<double> levels_per_sample;  ///< absent without a quantised channel
};

/// Levels of the quantised channels crossed per sample along the commanded motion: the mean over
/// the samples k of [0, duration] and over the quantised channels i of |y_i(t_k+1) - y_i(t_k)| / q_i,
/// y the coordinates along the motion (the controller model's inverse kinematics, tracked from the
/// initial configuration). Absent when no channel is quantised.
std::optional<double> levels_per_sample(const scenario::Setup& setup, const std::vector<sensors::ChannelSpec>& channels);

/// The time-varying prediction along the whole run [0, t_final], averaged as the metrics average:
/// the noise-free run (exact measurements, the scenario's initial state) is the nominal; about it
/// the loop is linearised at every one of the K samples (throws std::length_error when K >
/// max_linearisations; a version that held the matrices over ceil(K / 400) samples gave 1e10 on
/// the arm, 22000 samples held over 55, cause not found, so it is not offered), the covariance
/// propagated from P_0 = 0 by
/// P_k+1 = A_k P_k A_k^T + B_k S B_k^T, and
///   chatter^2 = mean over k >= 1 of ||c_k - c_k-1||^2 (nominal)
///               + tr((C_k A_k-1 - C_k-1) P_k-1 (.)^T) + tr((C_k B_k-1 - D_k-1) S (.)^T) + tr(D_k S D_k^T),
///   rms^2     = mean over the logged samples of |e_k|^2 (nominal) + tr(E_k P_k E_k^T).
/// The nominal terms carry the transient and the model error, the others the noise. Throws
/// std::runtime_error when the nominal run's integrator fails.
PredictedNoise predict_along_run(scenario::Setup& setup, const Eigen::VectorXd& S, long max_linearisations = 2000,
                                 const LinearisationOptions& options = {});

/// The whole prediction for a sampled-data setup with a sensor. Throws std::domain_error when the
/// sampled loop is not locally stable (no stationary covariance), std::invalid_argument without a
/// sensor or in continuous time, and what linearise throws.
NoisePrediction predict_noise(scenario::Setup& setup, const LinearisationOptions& options = {}, bool along_run = false);

/// The same from a linearisation already made with its sensitivity (avoids linearising twice).
NoisePrediction predict_noise(scenario::Setup& setup, const Linearisation& lin, const MeasurementSensitivity& model,
                              bool along_run = false);

}  // namespace ofc::stability
