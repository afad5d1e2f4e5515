#pragma once
/// Local stability of the closed loop about the end of the commanded motion, beyond the paper:
/// (B11)-(B14) are sufficient and conservative, the linearisation says what happens near the
/// equilibrium.
///
/// Equilibrium: for t >= duration the desired motion rests at its end pose X_d(end). The plant
/// sits there at rest (coordinates by inverse kinematics of the controller's model, tracked
/// along the motion from the initial configuration; velocity zero), the observer is exact
/// (x_e = x, Q_e = Q, z from (24) with v_e = 0, i.e. z = 0), a velocity filter at rest, each from
/// the controller's own `init`. If the closed-loop right-hand side does not vanish there (model
/// error in g), Newton's method on it finds the nearby equilibrium. A law that exists on samples
/// only (the passivity law fed with a difference quotient over T, `"velocity": "difference"`) has
/// no right-hand side: its equilibrium is the fixed point of the one-sample map, found by Newton
/// as `certify` finds it (fixed_point.hpp), and it has no continuous-time A (no `eigenvalues`).
///
/// The closed loop is differentiated numerically from the very code `simulate` runs
/// (simulation::continuous_closed_loop_rhs, simulation::sample_step), by central differences in a
/// chart of the state manifold: each unit quaternion (plant attitudes, observer Q_e) is perturbed
/// as Q * {cos(|d|/2), sin(|d|/2) d/|d|} and read back as the rotation vector of Q*^-1 * Q, so
/// its norm direction does not appear as a spurious neutral eigenvalue.
///  - continuous time: A = df/dw; the local exponential rate is max Re eig(A);
///  - sampled data: Phi = dF/dw of the one-sample map at the scenario's T (u held, observer by
///    forward Euler, plant integrated by SUNDIALS), stable locally iff its spectral radius < 1.
#include <complex>
#include <optional>
#include <vector>

#include "scenario/assembly.hpp"

namespace ofc::controllers {
class Observer;
}

namespace ofc::stability {

struct LinearisationOptions {
  double h = 1e-6;                ///< central-difference step in every chart coordinate
  double sampled_rtol = 1e-12;    ///< integrator tolerances for the one-sample map: its error
  double sampled_atol = 1e-14;    ///<   divided by h is the error of Phi's entries
  int newton_iterations = 8;      ///< for the equilibrium when the nominal one has a residual
  double max_delay_periods = 40;  ///< the delay limit is searched over [0, this many T]
};

struct Linearisation {
  double t_eq = 0;                                ///< [s] the motion rests from here on
  int dimension = 0;                              ///< chart dimension of w = [s; xc]
  double residual = 0;                            ///< ||f(w*)|| in the chart at the equilibrium used
                                                  ///<   (sampled-only law: ||F(w*) - w*|| / T)
  bool continuous_form = true;                    ///< false: a sampled-only law, no A, eigenvalues empty
  std::vector<double> equilibrium;                ///< w* = [s; xc], the point linearised about
  std::vector<std::complex<double>> eigenvalues;  ///< of A [1/s], by decreasing real part
  double max_real_part = 0;                       ///< [1/s] < 0: locally exponentially stable in continuous time (nan: no A)
  bool sampled = false;                           ///< the scenario is sampled-data
  double period = 0;                              ///< [s] T
  std::vector<std::complex<double>> multipliers;  ///< of Phi, by decreasing modulus
  double spectral_radius = 0;                     ///< < 1: locally stable when sampled at T
  /// With an `actuator` block (sampled data): the one-sample map includes its delay d, the state
  /// augmented with the commands still in flight (simulation::delayed_sample_step), so
  /// `multipliers` and `spectral_radius` are those of the delayed loop. The limit and the rate
  /// limit are outside a linearisation (a saturated loop is not this linear one).
  bool has_actuator = false;
  double delay = 0;          ///< [s] d of the actuator
  int delayed_commands = 0;  ///< commands in flight at a sampling instant (augmented states / actuator_count)
  /// [s] the largest delay for which the spectral radius stays below 1: the delayed radius on a
  /// grid of T/4 up to max_delay_periods T, then bisection to 1e-4 T; nullopt when the loop is
  /// unstable at d = 0 or stable over the whole grid (delay_limit_bound says which).
  std::optional<double> delay_limit;
  double delay_limit_bound = 0;       ///< [s] the end of the grid searched
  bool stable_without_delay = false;  ///< the radius at d = 0 is below 1
};

/// The sampled loop about the same equilibrium, driven by a measurement error m (added to the
/// exact coordinates the controller reads, before the re-normalisation run() applies), in the
/// chart coordinates x of w = [s; xc]:  x_k+1 = A x_k + B m_k,  c_k = C x_k + D m_k (c the
/// actuator command), and the logged errors e = e0 + E x to first order. By the same central
/// differences as Phi (A is Phi).
struct MeasurementSensitivity {
  Eigen::MatrixXd A, B, C, D;
  Eigen::MatrixXd E_pos, E_att, E_est;     ///< rows: x~_d (n), eps~_d stacked (3l), e_e (p; 0 rows without an observer)
  Eigen::VectorXd e_pos0, e_att0, e_est0;  ///< the same errors at the equilibrium (model error leaves an offset)
};

/// The sampled loop broken at the plant input (docs/reference/loop.md): the command the plant and
/// its delay line receive is an input u instead of the controller's command c, so that
///   x_k+1 = A x_k + B u_k,   c_k = C x_k   (no direct term: c_k is computed before u_k acts),
/// x the chart coordinates of w = [s; xc] followed by the commands in flight (oldest first), all
/// about the equilibrium (u = c = c_eq). Closing u = c gives the loop `check` linearises; its return
/// ratio at the plant input is L(z) = -C (zI - A)^-1 B. For the exact delay margin the plant alone
/// in continuous time too: s' = Ap s + Bp c in the plant's chart (its first plant_dim coordinates).
struct InputSensitivity {
  Eigen::MatrixXd A, B, C;
  Eigen::MatrixXd Ap, Bp;
  Eigen::VectorXd c_eq;  ///< the command at the equilibrium
  int plant_dim = 0;     ///< chart coordinates of the plant state s
  int loop_dim = 0;      ///< chart coordinates of w = [s; xc]
  int in_flight = 0;     ///< commands in flight (the delay line), p values each
  double delay = 0;      ///< [s] the actuator's delay d (0 without an `actuator` block)
  double period = 0;     ///< [s] T
};

/// Linearise the scenario's closed loop (plant, controller's model, gains and controller type of
/// `setup`). Throws std::runtime_error when no equilibrium is found or the integrator fails, and
/// std::logic_error for a controller without a continuous-time form (the `difference` estimator)
/// in a continuous-time scenario.
/// When `sensitivity` is given and the scenario is sampled-data, it is filled too.
/// The errors the simulation logs for a closed-loop state w (the plant's ns values, then the
/// controller's): e_d of the plant against X_d (each quaternion taken in X_d's hemisphere), then,
/// with the output-feedback controller `of`, e_e against its estimate. For the error Jacobians
/// of the noise prediction.
Eigen::VectorXd logged_errors(const systems::MechanicalSystem& plant, const controllers::Observer* of, int ns,
                              const systems::Configuration& X_d, const double* w);

/// When `input` is given and the scenario is sampled-data, it is filled too.
Linearisation linearise(scenario::Setup& setup, const LinearisationOptions& options = {},
                        MeasurementSensitivity* sensitivity = nullptr, InputSensitivity* input = nullptr);

}  // namespace ofc::stability
