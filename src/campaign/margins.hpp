#pragma once
/// `ofc margins`: how far each stress, applied alone from the scenario's nominal values, can go
/// before the run stops meeting a tracking bound, beyond Theorem 1 (which assumes continuous time,
/// an exact model and exact measurements).
///
/// Stresses (each applicable one, in this order):
///   model_scale  down / up : the controller model's inertia and mass (free bodies: every body's
///                            inertia and mass; the arm: every link's mass and inertia and the
///                            rotor inertias) times a factor, on top of the scenario's own model
///   noise_power  up        : sensor.noise_power times a factor (noise-dependent: several seeds)
///   bits         down      : sensor.bits, integers from the nominal down to 1 (several seeds)
///   period       up        : sampling.period T
///   friction     up        : the arm plant's joint friction (Fv, Fc, Fs) times a factor
///   delay        up        : the actuator's delay d [s] (sampled data): from the scenario's own
///                            (0 without an `actuator` block) to that plus max_factor T, bisected on
///                            a linear scale to resolution x T
///   limit        down      : an actuator limit on every channel (sampled data), as a fraction f
///                            of the nominal run's max |command| (L = f max_k ||c_k||_inf, replacing
///                            the scenario's own), from 1 down to 1 / max_factor
///   gain    down / up      : the actuator's `gain` on every channel (sampled data): the command
///                            the plant receives times a factor, 1 / max_factor .. max_factor, the
///                            simulation's side of `ofc loop`'s gain margins; `gain[i]` (asked for
///                            by name only) the gain of channel i alone (0-based, as the knob
///                            `actuator.gain[i]`), the others at the scenario's, the side of `loop`'s
///                            loop-at-a-time margin of channel i + 1
/// The bound: every seed's run ends `ok` and its rms_pos and rms_att are at most rms_factor
/// times the nominal run's (the scenario itself, its own seed). Each limit is found by
/// bisection on a log scale between the nominal value and the stress's far end (a factor
/// `max_factor` away), to hi / lo <= 1 + resolution (integers: adjacent values); the limit is
/// the last value that met the bound, `bound_hit` false when even the far end meets it (the delay:
/// a linear scale, to hi - lo <= resolution x T). The
/// bisection assumes one crossing; the curves file keeps every evaluated point to see if not.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scenario/spec.hpp"
#include "simulation/metrics.hpp"

namespace ofc::campaign {

/// What a stress varies (the list above, in its order).
enum class StressKind { model_scale, noise_power, bits, period, friction, delay, limit, gain };
/// Which way from the nominal value the search goes.
enum class Direction { up, down };

/// The names in outputs and on the command line.
const char* name(StressKind kind);
const char* name(Direction direction);
/// Every kind's name, for messages: "model_scale, noise_power, ...".
std::string stress_kind_names();

/// A stress as a user names it: `name` (both directions where there are two) or `name/up`,
/// `name/down`.
struct StressChoice {
  StressKind kind = StressKind::model_scale;
  std::optional<Direction> direction;  ///< none: every direction of the kind
  int channel = -1;                    ///< `gain[i]`: channel i alone; -1 every channel
};
/// Parses `text` (e.g. "model_scale/down", "gain[1]/up"). Throws std::invalid_argument naming the allowed
/// kinds and directions, with `text` as given, for anything else: a misspelt stress is never
/// taken for another.
StressChoice parse_stress_choice(const std::string& text);

struct MarginsOptions {
  double rms_factor = 2.0;
  std::vector<std::uint64_t> seeds;  ///< for noise-dependent stresses (empty: the scenario's seed only)
  double resolution = 0.05;
  double max_factor = 64.0;  ///< the far end of a scale stress, and of T and noise (x 1e6 for noise)
  int jobs = 1;
  /// The stresses to evaluate (empty: every applicable one); margins() refuses a choice that does
  /// not apply to the scenario.
  std::vector<StressChoice> only;
  /// Progress: after each value of a stress ("name/direction") is evaluated for every seed, on a
  /// worker thread (must be thread-safe).
  std::function<void(const std::string& stress, double value)> on_step;
};

/// One stress applied to a scenario: a value of the stressed quantity.
struct Stress {
  StressKind kind = StressKind::model_scale;
  Direction direction = Direction::up;
  double nominal = 0;  ///< the scenario's value (1 for scale factors)
  double far = 0;      ///< the other end of the search
  bool integer = false;
  bool noise_dependent = false;
  bool linear = false;  ///< bisect on a linear scale to an absolute resolution (the delay)
  double unit = 1.0;    ///< the knob receives value x unit (limit: the nominal max |command|)
  int channel = -1;     ///< gain: the one channel stressed (0-based), -1 every channel
};

/// The stress's name in outputs: the kind's, with `[i]` for one channel's gain ("gain[1]").
std::string stress_name(const Stress& stress);

struct NominalRun;

/// "name/direction", as the curves file and the progress lines show a stress.
std::string label(const Stress& stress);

/// The stresses that apply to this scenario (the limit's unit comes from the nominal run), all of
/// them: options.only is not applied (margins() applies it).
std::vector<Stress> stresses_for(const scenario::Scenario& scenario, const NominalRun& nominal, const MarginsOptions& options);

/// The scenario with `stress` set to `value` by its knob (everything else nominal).
scenario::Scenario stressed(const scenario::Scenario& scenario, const Stress& stress, double value);

/// One evaluated run.
struct MarginPoint {
  std::string stress;  ///< name/direction
  double value = 0;
  std::uint64_t seed = 0;
  std::string status;
  simulation::Metrics metrics;
  bool meets = false;
  std::string binding;  ///< when not met: status, rms_pos or rms_att
};

struct MarginRow {
  Stress stress;
  double limit = 0;
  bool bound_hit = false;
  std::string binding_metric;  ///< at the first value beyond the limit
  std::string reason;          ///< its status or the metric against the bound
  double resolution = 0;       ///< relative (0 for integers: exact; the delay: absolute, in s)
  std::vector<MarginPoint> points;
};

struct NominalRun {
  std::string status;
  simulation::Metrics metrics;
};

/// The nominal run (the scenario as given). Throws InputError for invalid input.
NominalRun nominal_run(const scenario::Scenario& scenario);

/// Whether the scenario with `stress` at `value` meets the bound for every seed.
std::vector<MarginPoint> evaluate(const scenario::Scenario& scenario, const Stress& stress, double value,
                                  const NominalRun& nominal, const MarginsOptions& options);

MarginRow margin_of(const scenario::Scenario& scenario, const Stress& stress, const NominalRun& nominal,
                    const MarginsOptions& options);

/// The stresses margins() evaluates: stresses_for's, restricted to options.only when it is not
/// empty. Throws InputError(--stress, ...) for a choice that matches no applicable stress.
std::vector<Stress> selected_stresses(const scenario::Scenario& scenario, const NominalRun& nominal,
                                      const MarginsOptions& options);

/// Every selected stress's margin, each on its own thread (options.jobs at a time), in
/// stresses_for's order.
std::vector<MarginRow> margins(const scenario::Scenario& scenario, const NominalRun& nominal, const MarginsOptions& options,
                               const std::atomic<bool>& stop);

/// The sampling period at which the linearisation's sampled spectral radius (as `check` computes
/// it) crosses 1, by scanning up from the scenario's T by factors of 1.25 and then bisection to
/// `relative` resolution; nullopt for continuous time, another controller, or no crossing below
/// `t_max`.
struct PeriodLimit {
  double lo = 0, hi = 0;  ///< spectral radius < 1 at lo, >= 1 at hi
  double spectral_radius_nominal = 0;
};
std::optional<PeriodLimit> spectral_radius_period_limit(const scenario::Scenario& scenario, double relative = 1e-3,
                                                        double t_max = 1.0);

/// The delay at which the linearisation's sampled spectral radius (the state augmented with the
/// commands in flight, as `check` computes it) reaches 1, from the scenario's own delay (0 without
/// an `actuator` block); nullopt for continuous time or another controller.
struct DelayLimit {
  std::optional<double> limit;  ///< none: unstable without delay, or no crossing up to searched_to
  double searched_to = 0;
  bool stable_without_delay = false;
};
std::optional<DelayLimit> linearised_delay_limit(const scenario::Scenario& scenario);

}  // namespace ofc::campaign
