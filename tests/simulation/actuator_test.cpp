/// The `actuator` block (docs/model.md §3, docs/reference/scenario.md): clamp, rate limit and
/// delay of the command the plant receives, checked against first principles: a constant force
/// on a free mass (closed form), the ramp of a rate limit integrated by hand, and a delay of one
/// sample against a controller whose output is shifted by one sample (built here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "support/run_columns.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"

namespace {

using nlohmann::json;

/// One translating free body of mass m, at rest 10 m from its (resting) target along x; the
/// passivity law with the true velocity commands a force of about Kp 10 = 100 N along x, far
/// beyond any limit used below, so the applied force is the limit throughout (the error
/// shrinks by at most a few cm over the run) and nothing else acts: the attitude is at its target
/// at rest, so the moments and the other force channels are zero.
constexpr double kMass = 2.0, kOffset = 10.0, kT = 0.01;

json free_axis(const json& actuator) {
  json j = json::parse(R"({
    "name": "free_axis",
    "system": { "type": "rigid_bodies", "translation": true, "bodies": [ { "inertia": [1, 1, 1], "mass": 2.0 } ] },
    "trajectory": { "duration": 1.0, "attitude": [ { "axis": [0, 0, 1], "angle": 0 } ],
                    "position": { "start": [0, 0, 0], "displacement": [0, 0, 0] } },
    "initial": { "position": [ [-10, 0, 0] ] },
    "controller": { "type": "passivity", "velocity": "true", "Kp": 10, "Kv": 10, "Lambda_d": 1 },
    "sampling": { "period": 0.01 },
    "simulation": { "t_final": 1.0, "rtol": 1e-11, "atol": 1e-12 }
  })");
  j["actuator"] = actuator;
  return j;
}

ofc::simulation::RunResult simulate(const json& j) { return ofc::scenario::simulate(ofc::test::scenario_from(j)); }

double at(const ofc::simulation::RunResult& r, std::size_t row, std::size_t col) { return r.data[row * r.columns.size() + col]; }

// The integrator restarts at every sample (the command may jump there); each restart costs a local
// error of about rtol |x| = 1e-11 * 10 m, so 100 samples accumulate about 1e-8 m (measured: 10 times
// that with the body 100 m away). 1e-7 m leaves a margin and is 2e-6 of the final displacement
// (a force off by that fraction, or a sample off in the delay, moves it by far more).
constexpr double kPosTol = 1e-7;

TEST(Actuator, SaturatedCommandMovesTheFreeMassAsAConstantForce) {
  const double L = 0.5;
  const auto r = simulate(free_axis({{"limit", L}}));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::size_t ed = ofc::test::column(r, "ed_1"), ua = ofc::test::column(r, "ua_1"), t = ofc::test::column(r, "t");
  ASSERT_EQ(r.row_count(), 101u);
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    const double tk = at(r, k, t);
    // x(t) = x0 + L t^2 / (2 m) towards the target: |x~_d| = 10 - L t^2 / (2 m).
    EXPECT_NEAR(std::abs(at(r, k, ed)), kOffset - L * tk * tk / (2 * kMass), kPosTol) << "t = " << tk;
    EXPECT_EQ(at(r, k, ua), L) << "t = " << tk;  // the target lies at +x: the clamp gives +L exactly
  }
  EXPECT_TRUE(r.metrics.has_actuator);
  EXPECT_EQ(r.metrics.saturated, 1.0);        // every sample clamped
  EXPECT_EQ(r.metrics.chatter_applied, 0.0);  // a constant applied force
  EXPECT_GT(r.metrics.chatter, 0.0);          // while the commanded one moves
}

TEST(Actuator, DelayBeyondOneSampleStartsTheForceAtTheDelay) {
  // d = 2.5 T: the plant receives 0 over [0, d), then L: |x~_d| = 10 - L (t - d)^2 / (2 m) for
  // t >= d. The half sample tests the stop inside a sample.
  const double L = 0.5, d = 2.5 * kT;
  const auto r = simulate(free_axis({{"limit", L}, {"delay", d}}));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::size_t ed = ofc::test::column(r, "ed_1"), ua = ofc::test::column(r, "ua_1"), t = ofc::test::column(r, "t");
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    const double tk = at(r, k, t), s = std::max(0.0, tk - d);
    EXPECT_NEAR(std::abs(at(r, k, ed)), kOffset - L * s * s / (2 * kMass), kPosTol) << "t = " << tk;
    // The applied command acting at t_k: 0 up to t_2 (t_2 < d), L from t_3 on.
    EXPECT_EQ(at(r, k, ua), k <= 2 ? 0.0 : L) << "t = " << tk;
  }
}

TEST(Actuator, RateLimitRampsTheForceAndTheMassFollowsTheRamp) {
  // After the clamp to L, |a_k - a_k-1| <= r T with a_-1 = 0: a_k = min((k + 1) r T, L). The plant
  // integrated by hand with a_k held over [t_k, t_k+1) (exact for a piecewise constant force).
  const double L = 0.5, rate = 5.0;  // r T = 0.05: the limit is reached at k = 9
  const auto r = simulate(free_axis({{"limit", L}, {"rate_limit", rate}}));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::size_t ed = ofc::test::column(r, "ed_1"), ua = ofc::test::column(r, "ua_1");
  double x = 0.0, v = 0.0;  // displacement towards the target
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    const double a = std::min(static_cast<double>(k + 1) * rate * kT, L);
    // The ramp adds r T to the previous value each sample: 1e-12 covers the rounding of k sums.
    EXPECT_NEAR(at(r, k, ua), a, 1e-12) << "k = " << k;
    EXPECT_NEAR(std::abs(at(r, k, ed)), kOffset - x, kPosTol) << "k = " << k;
    x += v * kT + a * kT * kT / (2 * kMass);
    v += a * kT / kMass;
  }
  EXPECT_EQ(r.metrics.saturated, 1.0);  // every command is changed: by the rate limit, then by the limit
}

/// A controller whose output is its inner controller's output one sample late (0 at t_0), with
/// the inner controller's state untouched: the loop of a one-sample delay, built without the
/// actuator code.
class ShiftedByOneSample : public ofc::controllers::Controller {
 public:
  explicit ShiftedByOneSample(std::unique_ptr<ofc::controllers::Controller> inner) : inner_(std::move(inner)) {}
  int state_size() const override { return inner_->state_size(); }
  void init(double t0, const double* y0, double* xc) override { inner_->init(t0, y0, xc); }
  void sample(double t, double T, const double* y, const ofc::Vec& v_true, const double* xc, ofc::Vec& u,
              double* xc_next) override {
    ofc::Vec now;
    inner_->sample(t, T, y, v_true, xc, now, xc_next);
    u = previous_.size() == now.size() ? previous_ : ofc::Vec::Zero(now.size());
    previous_ = now;
  }
  void derivative(double, const double*, const ofc::Vec&, const double*, ofc::Vec&, double*) override {
    ADD_FAILURE() << "sampled data only";
  }

 private:
  std::unique_ptr<ofc::controllers::Controller> inner_;
  ofc::Vec previous_;
};

TEST(Actuator, DelayOfOneSampleEqualsTheControllerOutputShiftedByOneSample) {
  // The paper's spacecraft (nonlinear, inertia error, noisy quantised sensor), d = T exactly.
  json j = ofc::test::spacecraft_scenario();
  j["actuator"] = {{"delay", 0.005}};
  const auto delayed = simulate(j);

  j.erase("actuator");
  const ofc::scenario::Scenario sc = ofc::test::scenario_from(j);
  const ofc::scenario::Problem p = ofc::scenario::build_problem(sc);
  ofc::scenario::Setup st = ofc::scenario::make_setup(p, ofc::scenario::build_instance(sc, p));
  st.controller = std::make_unique<ShiftedByOneSample>(std::move(st.controller));
  ofc::simulation::ClosedLoop loop = st.loop();
  const auto shifted = ofc::simulation::run(loop, st.options);

  ASSERT_TRUE(delayed.ok()) << delayed.status;
  ASSERT_TRUE(shifted.ok()) << shifted.status;
  ASSERT_EQ(delayed.row_count(), shifted.row_count());
  // Both integrate the same plant over the same intervals with the same held inputs and the same
  // sensor draws, so they agree to rounding; 1e-12 on errors of size 1e-3..1e-1 allows for a
  // different evaluation order and would catch a delay off by one sample (errors differ by 1e-4).
  for (int jcol = 1; jcol <= 3; ++jcol) {
    const std::string name = "ed_" + std::to_string(jcol);
    const std::size_t a = ofc::test::column(delayed, name), b = ofc::test::column(shifted, name);
    for (std::size_t k = 0; k < delayed.row_count(); ++k)
      ASSERT_NEAR(at(delayed, k, a), at(shifted, k, b), 1e-12) << name << " row " << k;
  }
  // The applied command of the delayed run is the shifted run's command column.
  for (int jcol = 1; jcol <= 3; ++jcol) {
    const std::size_t a = ofc::test::column(delayed, "ua_" + std::to_string(jcol)),
                      b = ofc::test::column(shifted, "u_" + std::to_string(jcol));
    for (std::size_t k = 0; k < delayed.row_count(); ++k) ASSERT_EQ(at(delayed, k, a), at(shifted, k, b)) << "row " << k;
  }
  // `chatter` stays the commanded one; chatter_applied runs over the applied commands c_0 .. c_K
  // in the order they act, which for a pure delay are the commands themselves (the zero the plant
  // receives before t_0 + d is no command): equal to `chatter`, to the bit (the same sums of the
  // same numbers). The shifted run's command sequence 0, u_0, .. starts with that zero and so has
  // a larger chatter (the 0 -> u_0 step, about 2 N m here).
  EXPECT_EQ(delayed.metrics.chatter_applied, delayed.metrics.chatter);
  EXPECT_GT(shifted.metrics.chatter, delayed.metrics.chatter_applied);
}

TEST(Actuator, ChatterAppliedOfARateLimitedRampIsTheRampsStepsWithOrWithoutADelay) {
  // The ramp of RateLimitRampsTheForce...: c_k = min((k + 1) r T, L) = 0.05, 0.10, .., 0.5, 0.5, ..
  // on the one moving channel. Its steps from c_0 on: 9 of r T = 0.05 (k = 1..9), then 91 zeros,
  // over the K = 100 successive pairs of c_0 .. c_100: chatter_applied = sqrt(9 0.05^2 / 100)
  // = 0.015, by hand. A delay moves when they act, not what they are: the same with d = 2.5 T.
  // (Broken on purpose, counting what acts at t_k, the zeros before d included, as before this
  // test: 10 steps with d = 2.5 T, 0.0158, failed here.) 1e-12: the ramp's sums round at 1e-17.
  const double L = 0.5, rate = 5.0, expected = std::sqrt(9.0 * 0.05 * 0.05 / 100.0);
  for (const double d : {0.0, 2.5 * kT}) {
    const auto r = simulate(free_axis({{"limit", L}, {"rate_limit", rate}, {"delay", d}}));
    ASSERT_TRUE(r.ok()) << r.status;
    EXPECT_NEAR(r.metrics.chatter_applied, expected, 1e-12) << "delay " << d;
    EXPECT_EQ(r.metrics.saturated, 1.0) << "delay " << d;
  }
}

/// The scenario's JSON from a config file of this checkout, the robot path made absolute.
json actuator_config(const std::string& name) {
  std::ifstream in(ofc::test::source_file("configs/" + name));
  json j = json::parse(in);
  if (j["system"].contains("model"))
    j["system"]["model"] = ofc::test::source_file("configs/" + j["system"]["model"].get<std::string>());
  return j;
}

/// chatter_applied and saturated recomputed from a run's commanded columns (PREFIX_1..PREFIX_p,
/// one row per sample): c_k = clamp(clamp(u_k, -L, L), c_k-1 - r T, c_k-1 + r T), c_-1 = 0,
/// as docs/reference/scenario.md says, with no delay anywhere.
std::pair<double, double> actuator_hand_applied(const ofc::simulation::RunResult& r, const std::string& prefix, int p, double L,
                                                double rate, double T) {
  std::vector<std::size_t> cols;
  for (int i = 1; i <= p; ++i) cols.push_back(ofc::test::column(r, prefix + std::to_string(i)));
  std::vector<double> prev(static_cast<std::size_t>(p), 0.0), c(static_cast<std::size_t>(p));
  double sum = 0.0;
  long clamped = 0;
  for (std::size_t k = 0; k < r.row_count(); ++k) {
    bool changed = false;
    for (int i = 0; i < p; ++i) {
      const double u = at(r, k, cols[static_cast<std::size_t>(i)]);
      const double x = std::clamp(std::clamp(u, -L, L), prev[static_cast<std::size_t>(i)] - rate * T,
                                  prev[static_cast<std::size_t>(i)] + rate * T);
      changed = changed || x != u;
      c[static_cast<std::size_t>(i)] = x;
    }
    if (k > 0)
      for (int i = 0; i < p; ++i)
        sum += (c[static_cast<std::size_t>(i)] - prev[static_cast<std::size_t>(i)]) *
               (c[static_cast<std::size_t>(i)] - prev[static_cast<std::size_t>(i)]);
    if (changed) ++clamped;
    prev = c;
  }
  const double n = static_cast<double>(r.row_count());
  return {std::sqrt(sum / (n - 1.0)), static_cast<double>(clamped) / n};
}

TEST(Actuator, ChatterAppliedIsTheLimitedRateLimitedCommandsChatterOnEverySystem) {
  // A limit and a rate limit that both act (a fraction of the samples clamped, not all), and a
  // fractional delay, on the spacecraft (rigid_body, 3 torques; the paper's noisy 12-bit sensor),
  // the DH arm (manipulator, operational space, 6 joint torques) and the Panda URDF arm in joint space (7): chatter_applied
  // and saturated recomputed from the commanded columns by actuator_hand_applied. The rows hold
  // every sample (log_every 1) with the commands at full double precision, and both sides sum
  // the same squares in the same order: 1e-12 relative is rounding, where a step lost or a
  // delayed zero counted moves the result by 1e-3 or more. (Broken on purpose, counting what
  // acts at t_k, the zeros before d included, as before this test: failed all three.)
  struct Case {
    const char* config;
    const char* prefix;
    int p;
    double L, rate, T, delay, t_final;
  };
  for (const Case& cs : {Case{"spacecraft_output_feedback.json", "u_", 3, 2.0, 300.0, 0.005, 0.002, 3.0},
                         Case{"manipulator_output_feedback.json", "tau_", 6, 120.0, 2.0e4, 0.001, 0.0025, 0.4},
                         Case{"panda_joint_output_feedback.json", "tau_", 0, 20.0, 5.0e3, 0.0, 0.0015, 0.4}}) {
    json j = actuator_config(cs.config);
    const double T = cs.T > 0 ? cs.T : j["sampling"]["period"].get<double>();
    j["actuator"] = {{"limit", cs.L}, {"rate_limit", cs.rate}, {"delay", cs.delay}};
    j["simulation"]["t_final"] = cs.t_final;
    j["simulation"]["log_every"] = 1;
    const auto r = simulate(j);
    ASSERT_TRUE(r.ok()) << cs.config << ": " << r.status;
    int p = cs.p;
    if (p == 0)
      while (std::find(r.columns.begin(), r.columns.end(), std::string(cs.prefix) + std::to_string(p + 1)) != r.columns.end())
        ++p;
    ASSERT_GT(p, 0) << cs.config;
    ASSERT_EQ(r.row_count(), static_cast<std::size_t>(std::floor(cs.t_final / T * (1 + 1e-9))) + 1) << cs.config;
    const auto [chatter, saturated] = actuator_hand_applied(r, cs.prefix, p, cs.L, cs.rate, T);
    EXPECT_GT(saturated, 0.0) << cs.config << ": the limits must act";
    EXPECT_LT(saturated, 1.0) << cs.config << ": and not on every sample";
    std::cout << "[ measured ] " << cs.config << ": saturated " << saturated << ", chatter " << r.metrics.chatter
              << ", chatter_applied " << r.metrics.chatter_applied << "\n";
    EXPECT_NEAR(r.metrics.chatter_applied, chatter, 1e-12 * chatter) << cs.config;
    EXPECT_NEAR(r.metrics.saturated, saturated, 1e-15) << cs.config;
  }
}

TEST(Actuator, PureDelayLeavesChatterAppliedEqualToChatterOnTheArms) {
  // No limit, no rate limit: c_k = u_k, so the two metrics sum the same squares (the spacecraft's
  // case is in DelayOfOneSampleEquals...). Broken on purpose as above, the zero before d counted:
  // the 0 -> tau_0 step (the gravity load) made chatter_applied 4.58 against chatter 2.10 for the
  // DH arm, 1.09 against 0.083 for the Panda, and this failed.
  for (const char* config : {"manipulator_output_feedback.json", "panda_joint_output_feedback.json"}) {
    json j = actuator_config(config);
    j["actuator"] = {{"delay", 0.0025}};
    j["simulation"]["t_final"] = 0.3;
    const auto r = simulate(j);
    ASSERT_TRUE(r.ok()) << config << ": " << r.status;
    EXPECT_EQ(r.metrics.chatter_applied, r.metrics.chatter) << config;
  }
}

TEST(Actuator, AbsentBlockAddsNoColumnAndNoMetric) {
  const auto r = simulate(ofc::test::spacecraft_scenario());
  ASSERT_TRUE(r.ok()) << r.status;
  EXPECT_FALSE(r.metrics.has_actuator);
  for (const auto& c : r.columns) EXPECT_NE(c.rfind("ua_", 0), 0u) << c;
}

TEST(Actuator, PerChannelLimitsOfTheWrongCountAndContinuousTimeAreInputErrors) {
  json j = ofc::test::spacecraft_scenario();
  j["actuator"] = {{"limit", {1.0, 2.0}}};
  EXPECT_THROW(simulate(j), ofc::InputError);
  j["actuator"] = {{"delay", 0.001}};
  j["sampling"]["period"] = 0;
  EXPECT_THROW(simulate(j), ofc::InputError);
}

TEST(Actuator, KnobsSetTheBlockAsTheFileWouldAndRefuseWhatTheFileRefuses) {
  // A sweep or tune varies the actuator only through knobs: a run with the knobs' values must be
  // the run of a file that writes them (the same metrics, bit for bit), from a base without the block.
  const ofc::scenario::Scenario base =
      ofc::test::scenario_from(free_axis(json::object()).patch(json::parse(R"([{"op": "remove", "path": "/actuator"}])")));
  ASSERT_FALSE(base.actuator.given);
  ofc::scenario::Scenario s = base;
  ofc::scenario::Knob::compile("actuator.limit", base).apply(s, 0.5);
  ofc::scenario::Knob::compile("actuator.delay", base).apply(s, 2.5 * kT);
  ofc::scenario::Knob::compile("actuator.rate_limit", base).apply(s, 5.0);
  ofc::scenario::Knob::compile("actuator.rate_limit[0]", base).apply(s, 7.0);  // one channel: the list widens to 6
  ASSERT_TRUE(s.actuator.given);
  ASSERT_EQ(s.actuator.rate_limit.size(), 6u);
  const auto by_knob = ofc::scenario::simulate(s);
  const auto by_file = simulate(free_axis({{"limit", 0.5}, {"delay", 2.5 * kT}, {"rate_limit", {7.0, 5.0, 5.0, 5.0, 5.0, 5.0}}}));
  ASSERT_TRUE(by_knob.ok() && by_file.ok());
  EXPECT_EQ(by_knob.metrics.rms_pos, by_file.metrics.rms_pos);
  EXPECT_EQ(by_knob.metrics.saturated, by_file.metrics.saturated);
  EXPECT_EQ(by_knob.metrics.chatter_applied, by_file.metrics.chatter_applied);
  // Refused as a file's reader refuses them, naming the path.
  EXPECT_THROW(ofc::scenario::Knob::compile("actuator.limits", base), ofc::InputError);
  EXPECT_THROW(ofc::scenario::Knob::compile("actuator.limit", base).apply(s, -1.0), ofc::InputError);
  EXPECT_THROW(ofc::scenario::Knob::compile("actuator.delay", base).apply(s, NAN), ofc::InputError);
  EXPECT_THROW(ofc::scenario::Knob::compile("actuator.limit[6]", base).apply(s, 1.0), ofc::InputError);
}

}  // namespace
