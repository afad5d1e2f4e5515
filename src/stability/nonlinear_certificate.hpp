#pragma once
/// The nonlinear certificate of the sampled loop (docs/reference/certify.md; beyond the paper): a
/// level set {V <= c} of V(x) = x' P x (P of the invariant ellipsoid, so that {V <= 1} is the
/// linear map's invariant set) on which the full one-sample map F (OneSampleMap: the integrator,
/// controller and measurement code of `simulate`) satisfies, for every measurement error in the box,
///   V(F(x, w)) <= lambda V(x) + mu,   mu / (1 - lambda) < c,
/// so that {V <= c} is invariant and every state in it enters {V <= mu / (1 - lambda)}.
///
/// With F(x, w) = A x + B w + R(x, w) and ||.||_P the norm of P:
///   ||F(x, w)||_P <= gamma ||x||_P + beta + rho(c),  rho(c) = sup over {V <= c} x box of ||R||_P,
/// and sqrt V' <= gamma sqrt V + a (a = beta + rho) gives V' <= gamma V + a^2 / (1 - gamma) (the
/// difference is gamma/(1-gamma) ((1-gamma) sqrt V - a)^2 >= 0): lambda = gamma, mu = a^2/(1-gamma),
/// and the condition mu / (1 - lambda) < c reads a < (1 - gamma) sqrt c.
/// rho(c) is `sampled`: the largest ||R||_P over `points` states (the 2 d principal axes of the
/// ellipsoid's boundary, then seeded random directions; a quarter inside), each with two errors
/// (the vertex that maximises the linear part's growth, and a random vertex), plus a Lipschitz
/// margin: the largest slope |r_i - r_j| / ||x_i - x_j||_P seen between the samples times half
/// the mean distance to the nearest other sample. Evidence, not proof: a remainder peak between
/// the samples can be missed. The level search is in nonlinear_certificate.cpp (from c = 1.1,
/// doubling, and a guess from the remainder's quadratic growth; bisection of the upper end).
#include <cstdint>
#include <optional>
#include <string>

#include "stability/fixed_point.hpp"
#include "stability/invariant_ellipsoid.hpp"

namespace ofc::stability {

struct NonlinearOptions {
  int points = 96;          ///< sampled states per level
  int bisections = 6;       ///< in log c after bracketing
  double max_level = 1e12;  ///< give up growing beyond this c
  std::uint64_t seed = 1;
};

struct NonlinearCertificate {
  bool exists = false;  ///< some c > 1 passes
  double level = 0;     ///< c
  double lambda = 1, mu = 0;
  double remainder = 0;  ///< rho(c) as sampled plus the margin
  double lipschitz = 0;  ///< slope estimate
  double margin = 0;     ///< added to the sampled remainder
  long points = 0;       ///< map evaluations at the certified level
  long evaluations = 0;  ///< in all
  double radius = 0;  ///< in zeta (33): the largest ||zeta|| ball (plant and observer coordinates, the rest at the fixed point)
                      ///< inside {V <= c}
  double radius_at_one = 0;  ///< the same for c = 1 (the linear invariant set)
  std::string method = "sampled";
  std::string reason;  ///< why there is none
};

NonlinearCertificate nonlinear_certificate(OneSampleMap& map, const SampledLinearModel& model,
                                           const InvariantEllipsoid& ellipsoid, const Eigen::VectorXd& wbar,
                                           const NonlinearOptions& options = {});

/// The zeta radius of {V <= c} (see NonlinearCertificate::radius); 0 when zeta does not
/// determine the plant and observer coordinates (a singular d zeta / dx).
double zeta_radius(const SampledLinearModel& model, const Eigen::MatrixXd& P, double c);

}  // namespace ofc::stability
