#pragma once
/// The exact delay margin of the sampled loop: the smallest extra input delay tau >= 0 (any real
/// value, section 8's semantics: the command of t_k acts over [t_k + d, t_k+1 + d)) at which the
/// spectral radius of the linearised sampled loop reaches 1.
///
/// For a delay d = m T + r (0 <= r < T) the plant's sample is not L(z) e^{-j w d}: the held command
/// switches inside the sample, so the loop is rebuilt as a state space for each d, from the plant in
/// continuous time (Ap, Bp of InputSensitivity) and the controller's rows of the sampled map:
///   s_k+1 = Phi(T) s_k + Phi(T - r) Psi(r) c_k-m-1 + Psi(T - r) c_k-m,   Psi(t) = int_0^t e^{Ap x} dx Bp,
/// (r = 0: Psi(T) c_k-m), the commands in flight as states, exp of [[Ap, Bp], [0, 0]] t for Phi and Psi.
/// The radius is scanned on a grid of T/4 from the scenario's delay (as `check` scans it), then the
/// first crossing is bisected to 1e-9 T. A window of instability narrower than T/4 could be missed
/// (said in docs/reference/loop.md). Each point costs the eigenvalues of a matrix of nw + p d/T
/// rows: the search stops at max_periods T.
#include <optional>
#include <string>

#include "stability/linearisation.hpp"

namespace ofc::stability {

/// Spectral radius of the linearised loop with total input delay d >= 0.
double delayed_loop_radius(const InputSensitivity& in, double d);

struct ExactDelayMargin {
  std::optional<double> extra;  ///< [s] tau beyond the scenario's delay
  double radius_nominal = 0;    ///< at the scenario's delay (rebuilt: compare with the sampled Jacobian's)
  double searched_to = 0;       ///< [s] extra delay searched
  std::string reason;           ///< when there is no value
};

ExactDelayMargin exact_delay_margin(const InputSensitivity& in, double max_periods = 40.0);

}  // namespace ofc::stability
