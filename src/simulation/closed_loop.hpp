#pragma once
/// The closed loop: plant (SUNDIALS), sensor, controller, logger and metrics.
///
/// Sampled data (T > 0), as SUNDIALS' cvDisc_dns example integrates across input jumps: at
/// t_k = k T the sensor reads the plant, the controller computes u_k (held until t_k+1, zero-order
/// hold) and its next state (forward Euler for the observer), and the integrator is re-initialised
/// at t_k and stopped exactly at t_k+1. Rows are logged at every `log_every`-th sample, t = 0
/// included; u_K at t_K is computed and logged although never applied.
/// Continuous time (T = 0): plant, controller and observer states in one ODE, exact
/// measurements, rows every `log_period`.
#include <optional>
#include <string>
#include <vector>

#include "controllers/controller.hpp"
#include "sensors/sensor.hpp"
#include "simulation/measurement_error.hpp"
#include "simulation/metrics.hpp"
#include "simulation/ode_integrator.hpp"

namespace ofc::simulation {

/// What the plant receives of the actuator command c (docs/model.md §3, `actuator`), per channel
/// (actuator_count values each): clamp to the limit, then limit the change per sample to
/// rate_limit T (c_-1 = 0), then delay: the command of t_k acts over [t_k + d, t_k+1 + d) and the
/// plant receives 0 before t_0 + d. Sampled data only. The controller does not know.
struct Actuator {
  std::vector<double> limit;       ///< > 0, +inf: none
  std::vector<double> rate_limit;  ///< [unit/s] > 0, +inf: none
  double delay = 0.0;              ///< [s] >= 0
  std::vector<double> gain;        ///< > 0, 1: none (a factor on the command, before the clamp)
};

struct LoopOptions {
  double T = 0.0;            ///< [s] sampling period; 0 = continuous time
  double t_final = 1.0;      ///< [s]
  int log_every = 1;         ///< sampled data: log every k-th sample
  double log_period = 1e-3;  ///< [s] continuous time: log interval
  IntegratorOptions integrator;
  double min_singular_value = 0.0;  ///< end the run when the measured J gets closer to a singularity
  double divergence_limit = 1e6;    ///< end the run when |any plant state| exceeds this
  bool reuse_step = true;           ///< sampled data: restart each sample with the previous step size
  bool keep_rows = true;            ///< store the rows in RunResult::data (false: metrics only)
  /// Per-run budget (0: none): end the run as `budget_exceeded` once the integrator would need
  /// more than `max_steps` internal steps in all, or once the run has taken more than
  /// `max_seconds` of wall time (checked at every sample and every 64 RHS calls).
  long max_steps = 0;
  double max_seconds = 0.0;
  std::optional<Actuator> actuator;  ///< absent: the plant receives c as computed (no `actuator` block)
};

/// Receives the logged rows of a run as they are produced (streamed to a file, say), so that a
/// run need not hold its history. `row` gets the values of one row in the order of csv_columns.
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void row(const double* values, std::size_t count) = 0;
};

/// Receives, at every control sample of a sampled-data run, the time, the measurement the
/// controller got (after re-normalisation) and its actuator command c (`ofc simulate --trace`).
/// Observing only: a run with a trace is the same run, bit for bit.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void sample(double t, const double* y, int ny, const double* c, int nc) = 0;
};

struct ClosedLoop {
  const systems::MechanicalSystem* plant = nullptr;
  const trajectory::DesiredMotion* motion = nullptr;
  controllers::Controller* controller = nullptr;
  sensors::Sensor* sensor = nullptr;  ///< nullptr: exact measurements
  StateVec s0;                        ///< initial plant state [y; nu]
  RowSink* sink = nullptr;            ///< rows go here when set (and are not stored)
  SampleSink* trace = nullptr;        ///< sampled data: every sample's t, y and c go here when set
  const MeasurementErrorTrace* measurement_error =
      nullptr;  ///< sampled data: added to the measurement (after quantisation) when set
};

/// How a run ended (docs/reference/outputs.md `status`): the kind, for code to branch on, and the text users read.
enum class Outcome {
  ok,                  ///< reached t_final
  diverged,            ///< a plant state beyond the divergence limit, or a non-finite command
  integrator_failure,  ///< SUNDIALS returned an error (flag name and time in the text)
  singularity,         ///< the measured J came closer to a singularity than allowed
  budget_exceeded,     ///< the run's step or wall-time budget (LoopOptions::max_steps, max_seconds) ran out
  invalid_input,       ///< the run could not start: a non-finite or non-positive gain, a model whose M(q(0)) is not SPD, ...
                       ///< (simulation::run)
};
const char* outcome_name(Outcome o);

struct RunResult {
  std::vector<std::string> columns;
  std::vector<double> data;  ///< row-major, columns.size() per row (empty when streamed or not kept)
  long rows = 0;             ///< rows logged (stored, streamed or dropped)
  Metrics metrics;
  Outcome outcome = Outcome::ok;
  std::string status = "ok";  ///< the text of docs/reference/outputs.md: `ok` or why the run ended early, with the time
  IntegratorStats stats;
  long samples = 0;      ///< control samples computed
  double seconds = 0.0;  ///< in-process wall time of the run
  bool ok() const { return outcome == Outcome::ok; }
  std::size_t row_count() const { return static_cast<std::size_t>(rows); }
};

/// Column names of docs/reference/outputs.md for this loop; with an actuator the applied command
/// (`ua_j`, or `taua_j` for the arm) follows the others.
std::vector<std::string> csv_columns(const systems::MechanicalSystem& plant, bool has_observer, bool has_actuator = false);

RunResult run(ClosedLoop& loop, const LoopOptions& options);

/// Continuous time: w_dot = f(t, w) for w = [s; xc] (plant state, then controller state), from
/// exact measurements, as run() integrates it (run() calls this). For linearising the loop.
void continuous_closed_loop_rhs(ClosedLoop& loop, double t, const double* w, double* w_dot);

/// Sampled data, exact measurements: one sample of run()'s loop from t_k to t_k + T. At t_k the
/// controller computes u_k from y_k = s(t_k) (and its state for t_k+1: forward Euler for the
/// observer), the plant is integrated with u_k held and re-normalised. s and xc are updated in
/// place. `loop.sensor` is not used. For linearising the loop.
void sample_step(ClosedLoop& loop, double t, double T, const IntegratorOptions& options, double* s, double* xc);

/// sample_step from a given measurement `y` of the coordinates (re-normalised as run() does)
/// instead of the exact one; `c` receives the actuator command applied over the sample. For the
/// sensitivity of the loop to measurement errors (stability/noise_prediction.hpp).
void sample_step_measured(ClosedLoop& loop, double t, double T, const IntegratorOptions& options, const double* y, double* s,
                          double* xc, double* c);
/// A delay d as m whole sampling periods and a remainder r in [0, T), to a relative 1e-9 of T
/// (a delay of exactly m T has r = 0: no stop inside a sample).
void split_delay(double T, double d, long& m, double& r);
/// How many applied commands are in flight at a sampling instant with delay d: those computed
/// before t_k that still act on [t_k, t_k+1): m + 1 when r > 0, m when r = 0.
long commands_in_flight(double T, double d);

/// The actuator command c (actuator_count values) that sample_step would hold at t from the
/// exact measurement of s and the controller state xc.
void sample_command(ClosedLoop& loop, double t, double T, const double* s, const double* xc, double* c);

/// sample_step with a delay d (an actuator's `limit` and `rate_limit` are left out: they are
/// outside a linearisation): `inflight` holds commands_in_flight(T, d) commands of
/// actuator_count values, oldest first; the plant receives the oldest over [t, t + r), the next
/// (or this sample's command when none is left) over [t + r, t + T), and the list moves on by one
/// with this sample's command appended. With `applied` given, the loop is broken at the plant
/// input: `applied` takes the place of this sample's command (in the delay line, or acting at once
/// when nothing is in flight) and the command the controller computed goes to `command` (for the
/// return ratio at the plant input, stability/input_loop.hpp). `gain` (actuator_count factors, or
/// nullptr: 1) multiplies this sample's command before it enters the delay line (the actuator's
/// `gain`, linear, so inside the linearisation), not `applied`.
void delayed_sample_step(ClosedLoop& loop, double t, double T, double d, const IntegratorOptions& options, double* s, double* xc,
                         double* inflight, const double* applied = nullptr, double* command = nullptr,
                         const double* gain = nullptr);
/// delayed_sample_step from a given measurement `y` (re-normalised as run() does); `c` receives
/// this sample's command (the one appended to `inflight`). For the certificate (stability/one_sample_map.hpp).
/// `applied` and `gain` as in delayed_sample_step (`c` is then the command computed, before either).
void delayed_sample_step_measured(ClosedLoop& loop, double t, double T, double d, const IntegratorOptions& options,
                                  const double* y, double* s, double* xc, double* inflight, double* c,
                                  const double* applied = nullptr, const double* gain = nullptr);

}  // namespace ofc::simulation
