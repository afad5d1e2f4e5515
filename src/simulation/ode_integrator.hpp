#pragma once
/// An RAII wrapper around one SUNDIALS 6.4 integrator (CVODE or ARKODE's ERKStep).
///
/// What it owns: one SUNContext, one serial N_Vector (the state, reused for every call), the
/// integrator memory, the nonlinear solver it attaches (fixed-point for Adams, Newton for BDF),
/// and for BDF the dense SUNMatrix and SUNLinearSolver (difference-quotient Jacobian). They are
/// created once in the constructor and freed in the destructor in the reverse order; there is no
/// global mutable state, so independent integrators may live in different threads.
///
/// Why it restarts at each input jump: the closed loop holds the control input constant between
/// samples, so the plant's right-hand side jumps at every sampling instant. A multistep method
/// (CVODE) carries a history that assumes a smooth f, and any method that steps across the jump
/// spends rejected steps locating it. As in SUNDIALS' cvDisc_dns example, the loop therefore
/// sets the stop time to the jump, integrates exactly to it (f is never evaluated past t_stop),
/// and re-initialises: call `reset(t_k, y_k)` after changing the input, then `advance_to(t_k+1)`.
///
/// `reset` is CVodeReInit for CVODE (a full re-initialisation) and ERKStepReset for ERK: the
/// latter moves ERKStep to (t0, y0) and re-evaluates f there, but skips the first-time setup
/// that ERKStepReInit repeats (re-creating and re-checking the Butcher table, re-allocating the
/// fused-operation arrays), which cost more than the physics per sample of a small system.
/// Options are retained; the step size is the one passed to reset (0: estimated afresh, as
/// after a ReInit). With these SUNDIALS 6.4 semantics the solution after a reset is that of a
/// freshly constructed integrator (ode_integrator_test checks it bit for bit, which holds for
/// 6.4; a later SUNDIALS keeping more controller history across ERKStepReset would only agree
/// to the tolerance). CVodeReInit zeroes CVODE's counters and ERKStepReset keeps ERKStep's
/// running; `stats()` accumulates both across resets.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ofc::simulation {

/// Which SUNDIALS integrator, and with which nonlinear solver.
enum class Method {
  cvode_adams,  ///< CVODE Adams-Moulton with a fixed-point iteration: non-stiff problems
  cvode_bdf,    ///< CVODE BDF with Newton and a dense difference-quotient Jacobian: stiff problems
  arkode_erk,   ///< ARKODE ERKStep, the default embedded table of order `erk_order`
};

struct IntegratorOptions {
  Method method = Method::cvode_adams;
  int erk_order = 4;  ///< ERK order with a default ARKODE table: 2, 3, 4, 5, 6 or 8 (only for arkode_erk)
  /// A named ARKODE ERK table (arkode_butcher_erk.h, e.g. "ARKODE_DORMAND_PRINCE_7_4_5"); it
  /// replaces the default table of erk_order. Empty: the default table.
  std::string erk_table;
  double rtol = 1e-8;       ///< scalar relative tolerance (> 0)
  double atol = 1e-10;      ///< scalar absolute tolerance (> 0)
  long max_steps = 500000;  ///< internal steps allowed per advance_to call (> 0)
  double max_step = 0.0;    ///< largest internal step; 0 = no limit
};

/// The names of ARKODE 6.4's ERK tables (ARKODE_ERKTableID), in table-number order. All but
/// ARKODE_KNOTH_WOLKE_3_3 (no embedding, so no adaptive steps) are accepted as `erk_table`.
const std::vector<std::string>& erk_table_names();

/// Cumulative counters since construction, summed across resets.
struct IntegratorStats {
  long steps = 0;      ///< internal steps taken
  long rhs_evals = 0;  ///< calls of the RHS, including those of the difference-quotient Jacobian (BDF)
  long reinits = 0;    ///< calls of reset()
  long failures = 0;   ///< advance_to calls that threw (solver error or an exception from the RHS)
};

/// Computes ydot = f(t, y). It may throw: advance_to rethrows the exception once SUNDIALS returned.
using RhsFn = void (*)(double t, const double* y, double* ydot, void* user);

/// A negative return flag from SUNDIALS, with the solver's own message.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(int flag, std::string flag_name, double t, std::string solver_message);
  int flag() const noexcept { return flag_; }                                     ///< e.g. CV_TOO_MUCH_WORK = -1
  const std::string& flag_name() const noexcept { return flag_name_; }            ///< e.g. "CV_TOO_MUCH_WORK"
  double t() const noexcept { return t_; }                                        ///< time the solver reached
  const std::string& solver_message() const noexcept { return solver_message_; }  ///< SUNDIALS' text

 private:
  int flag_;
  std::string flag_name_;
  double t_;
  std::string solver_message_;
};

/// Integrates y' = f(t, y) of a fixed size. Non-copyable; movable (a moved-from integrator may
/// only be destroyed or assigned to).
class OdeIntegrator {
 public:
  /// Creates every SUNDIALS object. Throws std::invalid_argument on a bad size, null f, or bad
  /// options (tolerances, max_steps, max_step, an ERK order without a default table, an unknown
  /// ERK table name).
  OdeIntegrator(int size, RhsFn f, void* user, const IntegratorOptions& opt);
  ~OdeIntegrator();
  OdeIntegrator(OdeIntegrator&&) noexcept;
  OdeIntegrator& operator=(OdeIntegrator&&) noexcept;
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// (Re)initialises at (t0, y0): required before the first advance_to and after every input
  /// jump or failure. Copies y0 (size() values). `h0` > 0 sets the first step size (e.g. the
  /// `restart_step()` of the previous interval); 0 lets SUNDIALS estimate it. CVODE: should the
  /// first interval fail with a given h0 (error test or convergence failures), advance_to
  /// starts it again from (t0, y0) with the estimate.
  void reset(double t0, const double* y0, double h0 = 0.0);
  /// The step size the solver would attempt next (0 before the first step).
  double next_step() const;
  /// A first step for `reset` at time() after an input jump, from the interval just finished:
  /// ERK: next_step(). CVODE, which restarts at order 1: SUNDIALS' own order-1 estimate with the
  /// y'' of the last interval's interpolating polynomial instead of two RHS calls at the new
  /// state. 0 (estimate afresh) before the first advance_to, after a reset or a failure, and
  /// when that polynomial is of order 1 or y'' is zero. State of this integrator only.
  double restart_step() const;

  /// Integrates from time() to exactly t_stop >= time() and writes y(t_stop) to y_out; f is
  /// never evaluated past t_stop. Throws IntegrationError on a negative SUNDIALS flag, rethrows
  /// an exception from the RHS (after which f is not called again), and std::logic_error if not
  /// initialised. On a throw y_out is untouched and a reset is required before the next advance.
  void advance_to(double t_stop, double* y_out);

  /// Replaces IntegratorOptions::max_steps (internal steps allowed per advance_to, > 0) for
  /// the following calls: how a caller enforces a budget of steps across calls.
  void set_max_steps(long n);

  IntegratorStats stats() const;
  int size() const;
  double time() const;  ///< the time of the current state (t0 after reset, then the last t_stop)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofc::simulation
