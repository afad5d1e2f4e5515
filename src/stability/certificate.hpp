#pragma once
/// The whole of `ofc certify` as one function (docs/reference/certify.md; beyond the paper): the
/// noise-free fixed point of the sampled loop's one-sample map at rest after the motion and its
/// offset from the desired state; the linear map there; per error coordinate the l1 ultimate
/// bound with its certified tail and the invariant-ellipsoid bound; the nonlinear certificate
/// {V <= c}; and the attaining sign sequence of the largest l1 bound.
///
/// The measurement error per channel i is bounded by wbar_i = q_i / 2 + K sigma_i (q_i the
/// quantiser's step, sigma_i the noise's standard deviation per sample, K = noise_sigmas): the
/// quantiser's part always holds, the noise part holds per sample and channel with the Gaussian
/// probability erf(K / sqrt 2). What is outside: the actuator's limit and rate limit (a clamped
/// loop is not the map certified; `saturation_outside` says when the scenario has either), and
/// the motion itself (the certificate is for the loop at rest after it).
#include <optional>
#include <string>
#include <vector>

#include "scenario/spec.hpp"
#include "stability/fixed_point.hpp"
#include "stability/invariant_ellipsoid.hpp"
#include "stability/l1_bound.hpp"
#include "stability/nonlinear_certificate.hpp"

namespace ofc::stability {

struct CertifyOptions {
  double noise_sigmas = 4.0;  ///< K > 0
  bool nonlinear = true;      ///< also the level set (the costly part)
  L1Options l1;
  NonlinearOptions region;
  FixedPointOptions fixed_point;
};

/// One error coordinate's bounds.
struct CoordinateBound {
  enum class Block { position, attitude, estimate } block;
  int body = 0;       ///< attitude: the body; else 0
  int component = 0;  ///< 0-based within the block (attitude: within the body's 3)
  L1Bound l1;
  double ellipsoid = 0;
};

struct Certificate {
  SampledLinearModel model;
  Eigen::VectorXd wbar, q, sigma;  ///< per measurement channel
  double noise_sigmas = 4;
  bool has_noise = false;
  double noise_probability = 1;         ///< per sample and noisy channel, erf(K / sqrt 2); 1 without noise
  std::vector<CoordinateBound> bounds;  ///< rows of model.E in order
  InvariantEllipsoid ellipsoid;
  std::optional<NonlinearCertificate> region;
  std::optional<InvariantEllipsoid> region_ellipsoid;  ///< the P of the region's V (the bounds' ellipsoid or a zeta-weighted one)
  int worst = 0;                                       ///< index in `bounds` of the largest l1 bound (the adversarial coordinate)
  bool saturation_outside = false;                     ///< the scenario's actuator has a limit or a rate limit
  double delay = 0;                                    ///< [s] actuator delay, in the certified map
  int commands_in_flight = 0;
  double rest_time = 0;  ///< [s] the end of the motion
  double period = 0;
  double t_final = 0;  ///< [s] the scenario's end (the adversarial trace is timed to peak there when it can)
};

/// Throws InputError (exit 2) for a continuous-time scenario (`sampling.period`), a scenario
/// without a sensor (`sensor`: nothing to bound), K <= 0 (`--noise-sigmas`); std::domain_error
/// when the spectral radius is not below 1 (no certificate: exit 1); std::runtime_error when
/// no fixed point is found.
Certificate certify(const scenario::Scenario& scenario, const CertifyOptions& options = {});

/// The attaining sequence of bound `index` of `c`, shortened to the first samples that reach
/// `fraction` of its partial sum (rows in time order, the peak right after the last row).
Eigen::MatrixXd adversarial_sequence(const Certificate& c, int index, double fraction = 0.999);

/// A coordinate's name: x~_d,1 (position), eps~_d,1 body 1 (attitude), e_e,1 ..
std::string coordinate_name(const CoordinateBound& b);

}  // namespace ofc::stability
