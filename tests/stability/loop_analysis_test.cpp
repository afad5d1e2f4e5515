// `ofc loop`'s analysis on the systems it claims, against independent routes:
//  - the spacecraft's L(z) at the plant input against the hand-built per-axis model of
//    tests/support/hand_axis_model.hpp broken at its input (the axes decouple at rest), and its gain
//    margins against the hand model's closed-loop eigenvalues with the gain inserted;
//  - its exact delay margin against `check`'s delay limit (the loop re-linearised through the
//    integrator at each delay) and the hand model's delayed spectral radius;
//  - the all-channel disk margin: the decoupled spacecraft's equals its smallest loop-at-a-time
//    one (mu of a diagonal M is max |M_ii|), a coupled 2 x 2 loop's mu against a brute-force scan
//    of rho(M diag(1, e^{j phi})), and the destabilising perturbation puts an eigenvalue on the circle;
//  - every system type and both controllers: finite margins, each gain margin where the closed
//    loop's eigenvalues with that gain cross the circle, the rebuilt delayed loop's radius equal to
//    the sampled Jacobian's.
// Deliberate breaks seen failing (each compiled into a copy of the library, 2026-12-24):
//  - the return ratio's sign flipped (L.C = C in from_plant_input): SpacecraftReturnRatio (it crashed
//    SpacecraftGainMargins on the empty margins then: that test now asserts the channels first);
//  - the phase margin's sign flipped, or the phase crossing not refined: SpacecraftGainMargins;
//  - the fractional delay's first piece without Phi(T - r): SpacecraftExactDelayMargin;
//  - the rebuilt delayed loop's controller rows taken from the plant rows: SpacecraftExactDelayMargin,
//    Configs/0 (spacecraft) and /5 (arm);
//  - the loop-at-a-time formula's sign flipped (L_ii + ...): Configs/3 (formation), /5 (arm), /6 (Panda)
//    (the spacecraft's axes decouple: it cannot see this one);
//  - D-scaling stopped after one iteration: CoupledLoop;
//  - the disk matrix shifted by (sigma + 1)/2: DecoupledSpacecraft, CoupledLoop;
//  - the continuous-time error naming `sampling` instead of `sampling.period`: ContinuousTimeScenario.
#include "stability/loop_analysis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "scenario/input_error.hpp"
#include "support/hand_axis_model.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"

namespace ofc::stability {
namespace {

constexpr double kAxisT = 0.005;
const double kAxisInertia[3] = {1.0, 0.63, 0.85};

/// One axis of the spacecraft broken at the plant input, by hand: the plant gets v instead of u.
DiscreteLoop hand_axis_open_loop(double m) {
  const test::AxisGains g{1600, 35, 0.01, 2400, 120, 0.01};
  const test::AxisForms f = test::hand_axis_forms(1.4 * m, g);
  DiscreteLoop L;
  L.A = Eigen::MatrixXd::Identity(4, 4);
  L.A(0, 1) = kAxisT;
  L.A.block(2, 0, 1, 4) += kAxisT * f.v_e;
  L.A.block(3, 0, 1, 4) += kAxisT * f.z_dot;
  L.B = Eigen::MatrixXd::Zero(4, 1);
  L.B(0, 0) = kAxisT * kAxisT / (2 * m);
  L.B(1, 0) = kAxisT / m;
  L.C = -f.u;  // u = f.u x is the command: negative feedback of -f.u x
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.T = kAxisT;
  return L;
}

LoopAnalysis spacecraft_loop(double delay = -1.0, int points = 2000) {
  nlohmann::json j = test::spacecraft_scenario();
  if (delay >= 0) j["actuator"] = {{"delay", delay}};
  return analyse_loop(test::scenario_from(j), {0.0, points});
}

/// `a`'s L(z) at the plant input against the per-axis hand loops hand(m) (the axes decouple).
/// The linearisation's entries carry ~1e-6 relative central-difference error (h = 1e-6, rtol 1e-12),
/// about 1e-7 absolute in L where |L| <= 1 (measured: off-diagonal entries up to 1.7e-7, and 5e-8
/// at z = -1 where the hand model's L vanishes; 3e-3 at 0.1 rad/s where |L| ~ 1e4): 1e-5 relative
/// plus 1e-6 absolute on the diagonal, 1e-6 relative plus 1e-6 absolute off it.
void expect_return_ratio_of_hand_axes(const LoopAnalysis& a, DiscreteLoop (*hand)(double)) {
  for (double w : {0.1, 1.0, 10.0, 40.0, 200.0, 628.3185307179586}) {
    const Eigen::MatrixXcd L = response_at(a.loop, w);
    for (int i = 0; i < 3; ++i) {
      const std::complex<double> h = response_at(hand(kAxisInertia[i]), w)(0, 0);
      EXPECT_NEAR(std::abs(L(i, i) - h), 0.0, 1e-5 * std::abs(h) + 1e-6) << "w " << w << " axis " << i;
      for (int k = 0; k < 3; ++k)
        if (k != i) {
          EXPECT_LT(std::abs(L(i, k)), 1e-6 * std::abs(h) + 1e-6);
        }
    }
  }
}

/// Channel c's gain margins are where the hand loop h with that gain inserted crosses the circle.
void expect_gain_margins_of_hand_loop(const ChannelMargins& c, const DiscreteLoop& h) {
  auto radius = [&](double k) { return closed_loop_radius(h, Eigen::MatrixXcd::Constant(1, 1, k)); };
  ASSERT_TRUE(c.gain_high.value);
  EXPECT_LT(radius(*c.gain_high.value * (1 - 1e-4)), 1.0);
  EXPECT_GT(radius(*c.gain_high.value * (1 + 1e-4)), 1.0);
  if (c.gain_low.value) {
    EXPECT_GT(radius(*c.gain_low.value * (1 - 1e-4)), 1.0);
    EXPECT_LT(radius(*c.gain_low.value * (1 + 1e-4)), 1.0);
  }
}

TEST(LoopAnalysis, SpacecraftReturnRatioIsTheHandAxisModels) {
  const LoopAnalysis a = spacecraft_loop();
  ASSERT_EQ(a.channels, 3);
  EXPECT_TRUE(a.stable);  // L(z) is built before (and whatever) the closed loop's verdict: compared below either way
  expect_return_ratio_of_hand_axes(a, hand_axis_open_loop);
}

TEST(LoopAnalysis, SpacecraftGainMarginsAreWhereTheHandClosedLoopCrossesTheCircle) {
  const LoopAnalysis a = spacecraft_loop();
  ASSERT_EQ(a.per_channel.size(), 3u) << "no margins: " << a.unstable_reason;
  for (int i = 0; i < 3; ++i) {
    const DiscreteLoop h = hand_axis_open_loop(kAxisInertia[i]);
    const ChannelMargins& c = a.per_channel[i];
    SCOPED_TRACE("channel " + std::to_string(i));
    expect_gain_margins_of_hand_loop(c, h);
    ASSERT_TRUE(c.phase.value);
    // The phase margin: the hand loop with e^{-j PM} inserted has an eigenvalue at e^{j w_c T}.
    const std::complex<double> rot = std::polar(1.0, -*c.phase.value * M_PI / 180);
    EXPECT_LT(closed_loop_distance(h, Eigen::MatrixXcd::Constant(1, 1, rot), std::polar(1.0, c.phase.frequency * kAxisT)), 1e-4);
  }
}

TEST(LoopAnalysis, SpacecraftExactDelayMarginAgreesWithCheckAndTheHandModel) {
  const LoopAnalysis a = spacecraft_loop(0.0);
  ASSERT_TRUE(a.delay_exact.extra);
  const double d = *a.delay_exact.extra;
  // `check`'s delay limit: the loop re-linearised through the integrator, bisected to 1e-4 T.
  nlohmann::json j = test::spacecraft_scenario();
  j["actuator"] = {{"delay", 0.0}};
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  const Linearisation lin = linearise(st);
  ASSERT_TRUE(lin.delay_limit);
  EXPECT_NEAR(d, *lin.delay_limit, 2e-4 * kAxisT);
  auto hand = [](double delay) {
    const long m = static_cast<long>(std::floor(delay / kAxisT));
    return test::hand_delayed_spectral_radius(1.4, kAxisT, m, delay - m * kAxisT);
  };
  EXPECT_LT(hand(d - 1e-4 * kAxisT), 1.0);
  EXPECT_GT(hand(d + 1e-4 * kAxisT), 1.0);
  // With the actuator's own delay d0 in L(z), the extra delay is the rest of the same total.
  const LoopAnalysis b = spacecraft_loop(0.002);
  ASSERT_TRUE(b.delay_exact.extra);
  EXPECT_NEAR(*b.delay_exact.extra + 0.002, d, 1e-6 * kAxisT);
  EXPECT_NEAR(b.delay_exact.radius_nominal, b.spectral_radius, 1e-6);
}

TEST(LoopAnalysis, DecoupledSpacecraftsAllChannelDiskMarginIsItsSmallestLoopAtATime) {
  const LoopAnalysis a = spacecraft_loop();
  ASSERT_TRUE(a.all) << a.unstable_reason;
  ASSERT_EQ(a.per_channel.size(), 3u);
  double smallest = 1e300;
  for (const auto& c : a.per_channel) smallest = std::min(smallest, c.disk_alpha);
  EXPECT_NEAR(a.all->alpha_lower, smallest, 1e-5 * smallest);  // the off-diagonal ~1e-6 of L
  EXPECT_NEAR(a.all->alpha_upper, smallest, 1e-5 * smallest);
  EXPECT_LT(a.all->check_distance, 1e-6);
}

/// One axis of the spacecraft under the passivity law (37) fed with a difference quotient,
/// broken at the plant input, by hand (docs/model.md §2.2 and §3; independent of src/). About
/// the rest (Q_d fixed, v_d = a_d = 0), small angles as in hand_axis_model.hpp: e_d = -theta/2,
/// de_d/dt = -w^/2 (A5 at eta = 1), C(X, w^) v_r and g vanish to first order. The law's state is
/// the previous measured angle theta_p, and w^ = (theta - theta_p) / T:
///   u = M vdot_r + K_v (v_r - w^) + K_p e_d,  v_r = Lambda_d e_d,  vdot_r = -Lambda_d w^ / 2,
/// x = [theta, w, theta_p]:  theta+ = theta + T w + T^2 u / (2 m),  w+ = w + T u / m,  theta_p+ = theta.
DiscreteLoop hand_difference_axis_open_loop(double m) {
  const double kp = 1600, kv = 35, ld = 0.01, m_c = 1.4 * m, T = kAxisT;
  const Eigen::RowVector3d w_hat(1 / T, 0, -1 / T), theta(1, 0, 0);
  const Eigen::RowVector3d u = (-m_c * ld / 2 - kv) * w_hat + (-kv * ld / 2 - kp / 2) * theta;
  DiscreteLoop L;
  L.A = Eigen::MatrixXd::Zero(3, 3);
  L.A(0, 0) = 1, L.A(0, 1) = T, L.A(1, 1) = 1, L.A(2, 0) = 1;
  L.B = Eigen::MatrixXd::Zero(3, 1);
  L.B(0, 0) = T * T / (2 * m);
  L.B(1, 0) = T / m;
  L.C = -u;
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.T = T;
  return L;
}

// The sampled-only law's loop: its equilibrium is the one-sample map's fixed point (there is no
// continuous-time right-hand side), and L(z) and the gain margins are the hand model's.
// Seen failing (2026-12-24, a broken copy linked before the library): the difference memory
// updated as (y_k + y_k-1) / 2 instead of y_k in controllers/velocity_estimator.cpp (the L(z)
// comparison fails at every frequency).
TEST(LoopAnalysis, SpacecraftDifferenceLawIsTheHandAxisModel) {
  nlohmann::json j = test::spacecraft_scenario();
  j["controller"] = {{"type", "passivity"}, {"velocity", "difference"}, {"Kp", 1600.0}, {"Kv", 35.0}, {"Lambda_d", 0.01}};
  const LoopAnalysis a = analyse_loop(test::scenario_from(j), {0.0, 2000});
  ASSERT_EQ(a.channels, 3);
  ASSERT_EQ(a.per_channel.size(), 3u) << "no margins: " << a.unstable_reason;
  expect_return_ratio_of_hand_axes(a, hand_difference_axis_open_loop);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("channel " + std::to_string(i));
    expect_gain_margins_of_hand_loop(a.per_channel[i], hand_difference_axis_open_loop(kAxisInertia[i]));
  }
}

/// A coupled 2 x 2 loop: a random stable plant with PD-like static feedback, sampled.
DiscreteLoop coupled_loop() {
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0.0, 1.0);
  DiscreteLoop L;
  L.A = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) L.A(i, k) = 0.25 * n(gen);
  L.B = Eigen::MatrixXd::Zero(4, 2);
  L.C = Eigen::MatrixXd::Zero(2, 4);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) L.B(i, k) = n(gen), L.C(k, i) = 0.6 * n(gen);
  L.D = Eigen::MatrixXd::Zero(2, 2);
  L.T = 0.01;
  return L;
}

TEST(LoopAnalysis, CoupledLoopsMuBoundsMeetTheBruteForceScanAndThePerturbationDestabilises) {
  const DiscreteLoop L = coupled_loop();
  ASSERT_LT(closed_loop_radius(L, Eigen::MatrixXcd::Identity(2, 2)), 1.0) << "the test's loop must be stable";
  const std::vector<double> grid = frequency_grid(L.T, 1e-2, 1500);
  for (double sigma : {0.0, 0.5}) {
    const AllChannelsDisk d = all_channels_disk(L, grid, sigma);
    // Two complex scalar blocks: the D-scaling bound is mu (Doyle 1982), so the bounds meet.
    EXPECT_NEAR(d.alpha_lower, d.alpha_upper, 1e-6 * d.alpha_upper);
    // mu at the peak by brute force: max over phi of rho(M diag(1, e^{j phi})), 2e5 phases.
    const Eigen::MatrixXcd M = disk_matrix(response_at(L, d.frequency), sigma);
    double mu = 0;
    for (int k = 0; k < 200000; ++k) {
      Eigen::MatrixXcd U = Eigen::MatrixXcd::Identity(2, 2);
      U(1, 1) = std::polar(1.0, 2 * M_PI * k / 2e5);
      mu = std::max(mu, Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(M * U, false).eigenvalues().cwiseAbs().maxCoeff());
    }
    EXPECT_NEAR(1.0 / d.alpha_upper, mu, 1e-6 * mu);
    // and no larger peak elsewhere: the upper bound on a fine grid stays below the refined one.
    const AllChannelsDisk fine = all_channels_disk(L, frequency_grid(L.T, 1e-2, 6000), sigma);
    for (double m : fine.mu_upper_on_grid) EXPECT_LE(m, 1.0 / d.alpha_lower * (1 + 1e-9));
    EXPECT_LT(d.check_distance, 1e-8);
    EXPECT_NEAR(d.delta.cwiseAbs().maxCoeff(), d.alpha_upper, 1e-9);
  }
}

/// Every claimed system and both controllers: finite, consistent margins.
class LoopAnalysisConfigs : public ::testing::TestWithParam<const char*> {};

TEST_P(LoopAnalysisConfigs, MarginsAreFiniteAndConsistentAcrossRoutes) {
  const scenario::Scenario sc = io::load_scenario(test::source_file(std::string("configs/") + GetParam()));
  const LoopAnalysis a =
      analyse_loop(sc, {0.0, 600, 12.0});  // the exact delay margin searched to 12 T (the arm's 24 + 6 d/T states)
  ASSERT_TRUE(a.stable);
  // The sampled Jacobian's closed loop and the loop rebuilt from the plant in continuous time.
  EXPECT_NEAR(a.delay_exact.radius_nominal, a.spectral_radius, 1e-6);
  ASSERT_EQ(static_cast<int>(a.per_channel.size()), a.channels);
  for (int i = 0; i < a.channels; ++i) {
    const ChannelMargins& c = a.per_channel[i];
    EXPECT_TRUE(std::isfinite(c.disk_alpha) && c.disk_alpha > 0);
    auto radius = [&](double k) {
      Eigen::MatrixXcd F = Eigen::MatrixXcd::Identity(a.channels, a.channels);
      F(i, i) = k;
      return closed_loop_radius(a.loop, F);
    };
    if (c.gain_high.value) {
      EXPECT_LT(radius(*c.gain_high.value * (1 - 1e-3)), 1.0) << "channel " << i;
      EXPECT_GT(radius(*c.gain_high.value * (1 + 1e-3)), 1.0) << "channel " << i;
    }
    if (c.gain_low.value) {
      EXPECT_GT(radius(*c.gain_low.value * (1 - 1e-3)), 1.0) << "channel " << i;
      EXPECT_LT(radius(*c.gain_low.value * (1 + 1e-3)), 1.0) << "channel " << i;
    }
    if (c.delay.value) {
      EXPECT_GT(*c.delay.value, 0.0);
    }
  }
  ASSERT_TRUE(a.all);
  EXPECT_LE(a.all->alpha_lower, a.all->alpha_upper * (1 + 1e-9));
  for (const auto& c : a.per_channel) EXPECT_LE(a.all->alpha_lower, c.disk_alpha * (1 + 1e-6));
  EXPECT_LT(a.all->check_distance, 1e-6);
  if (a.delay_exact.extra) {
    EXPECT_LT(delayed_loop_radius(a.input, a.delay + *a.delay_exact.extra * (1 - 1e-6)), 1.0);
    EXPECT_GT(delayed_loop_radius(a.input, a.delay + *a.delay_exact.extra * (1 + 1e-6)), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Systems, LoopAnalysisConfigs,
                         ::testing::Values("spacecraft_output_feedback.json", "spacecraft_passivity_filter.json",
                                           "spacecraft_actuated.json", "formation_two_spacecraft.json",
                                           "formation_two_spacecraft_passivity_filter.json", "manipulator_output_feedback.json",
                                           "panda_joint_output_feedback.json", "manipulator_passivity_difference.json",
                                           "panda_joint_passivity_difference.json"));

TEST(LoopAnalysis, ContinuousTimeScenarioIsAnInputErrorNamingThePeriod) {
  nlohmann::json j = test::spacecraft_scenario();
  j["sampling"]["period"] = 0.0;
  j.erase("sensor");
  try {
    analyse_loop(test::scenario_from(j));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "sampling.period");
  }
}

}  // namespace
}  // namespace ofc::stability
