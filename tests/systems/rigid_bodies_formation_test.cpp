// The general class R^n x SO(3)^l through the `rigid_bodies` system (docs/model.md §1): the controllers,
// observer, sensor and loop are generic in n and l. The facts:
//  1. k bodies flown together are k independent closed loops: every column of a k = 2 run equals,
//     body by body, the columns of the two k = 1 runs of the same bodies; and `rigid_body` is
//     `rigid_bodies` with one body;
//  2. with the attitudes held, the translational closed loop is linear and the nonlinear code
//     reproduces the solution exp(A t) xi(0) of the linear error dynamics, whose slowest
//     eigenvalue is the decay rate;
//  3. position channels of the sensor have their own range, bits and noise.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <unsupported/Eigen/MatrixFunctions>

#include "io/input_error.hpp"
#include "scenario/assembly.hpp"
#include "support/run_columns.hpp"
#include "support/scenarios.hpp"

namespace ofc::simulation {
namespace {

using nlohmann::json;

/// One body of the formation: plant and controller-model parameters, its desired motion, its
/// initial state and its gains (name -> {position gain, attitude gain}).
struct Body {
  json inertia, model_inertia;
  double mass, model_mass;
  json start, axis;
  double angle;
  std::vector<double> position_start, displacement;
  json attitude_error, velocity, position, linear_velocity;
  std::map<std::string, std::pair<double, double>> gains;
};

/// Two different bodies: the paper's spacecraft (50 kg) and a heavier one with a full inertia
/// matrix (80 kg), each with its own motion, initial errors and gains. The position gains are
/// scaled with the mass, so that both bodies' translational loops have the same eigenvalues.
std::vector<Body> two_bodies() {
  Body a{{1.0, 0.63, 0.85},
         {1.4, 0.882, 1.19},
         50.0,
         60.0,
         {1, 0, 0, 0},
         {1, 1, 1},
         0.5235987755982988,
         {0.0, 0.0, 0.0},
         {1.0, 0.5, -0.3},
         {-0.0044, -0.0022, -0.0009},
         {0.02, -0.01, 0.015},
         {0.02, -0.01, 0.0},
         {0.01, 0.0, -0.02},
         {}};
  a.gains = {{"Kp", {800, 1600}},   {"Kv", {500, 35}},   {"Lambda_d", {1, 0.01}},
             {"Lp", {10000, 2400}}, {"Lv", {3000, 120}}, {"Lambda_e", {4, 0.01}}};
  Body b{{{2.0, 0.1, -0.05}, {0.1, 1.5, 0.02}, {-0.05, 0.02, 1.8}},
         {2.2, 1.4, 1.9},
         80.0,
         72.0,
         {0.9800665778412416, 0.0, 0.19866933079506122, 0.0},
         {0.0, 1.0, 0.5},
         -0.8,
         {2.0, 0.0, 0.0},
         {-0.6, 0.2, 0.4},
         {0.01, -0.005, 0.002},
         {-0.01, 0.0, 0.02},
         {1.97, 0.03, -0.02},
         {0.0, 0.02, 0.01},
         {}};
  b.gains = {{"Kp", {1280, 3200}},  {"Kv", {800, 70}},   {"Lambda_d", {1, 0.01}},
             {"Lp", {16000, 4800}}, {"Lv", {4800, 240}}, {"Lambda_e", {4, 0.01}}};
  return {a, b};
}

const json kOutputFeedback = {{"type", "output_feedback"}};
const json kPassivityFilter = {{"type", "passivity"}, {"velocity", "quaternion_filter"}, {"filter_tau", 0.005}};

/// A scenario flying `bodies` together, stacked in the layout of docs/reference/scenario.md: positions of all bodies
/// first, then one attitude per body; position gains one per coordinate, attitude gains one per
/// body. Sampled at 5 ms with exact measurements; `simulation` as given.
json formation(const std::vector<Body>& bodies, bool translation, const json& controller, const json& simulation) {
  json sys = {{"type", "rigid_bodies"}, {"translation", translation}, {"bodies", json::array()}};
  json model = sys;
  json att = json::array(), att_err = json::array(), vel = json::array(), pos = json::array(), lin = json::array(),
       p_start = json::array(), p_disp = json::array();
  for (const Body& b : bodies) {
    sys["bodies"].push_back({{"inertia", b.inertia}, {"mass", b.mass}});
    model["bodies"].push_back({{"inertia", b.model_inertia}, {"mass", b.model_mass}});
    att.push_back({{"start", b.start}, {"axis", b.axis}, {"angle", b.angle}});
    att_err.push_back(b.attitude_error);
    vel.push_back(b.velocity);
    pos.push_back(b.position);
    lin.push_back(b.linear_velocity);
    for (int j = 0; j < 3; ++j) p_start.push_back(b.position_start[j]), p_disp.push_back(b.displacement[j]);
  }
  json j = {{"name", "formation_test"}, {"system", sys}, {"controller_model", model}};
  j["trajectory"] = {{"duration", 2.0}, {"attitude", att}};
  j["initial"] = {{"attitude_error", att_err}, {"velocity", vel}};
  if (translation) {
    j["trajectory"]["position"] = {{"start", p_start}, {"displacement", p_disp}};
    j["initial"]["position"] = pos;
    j["initial"]["linear_velocity"] = lin;
  }
  json c = controller;
  std::vector<std::string> names{"Kp", "Kv", "Lambda_d"};
  if (controller["type"] == "output_feedback") names.insert(names.end(), {"Lp", "Lv", "Lambda_e"});
  for (const std::string& name : names) {
    json gp = json::array(), ga = json::array();
    for (const Body& b : bodies) {
      const auto [p, a] = b.gains.at(name);
      for (int k = 0; k < 3; ++k) gp.push_back(p);
      ga.push_back(a);
    }
    c[name] = {{"attitude", ga}};
    if (translation) c[name]["position"] = gp;
  }
  j["controller"] = c;
  j["sampling"] = {{"period", 0.005}};
  j["simulation"] = simulation;
  return j;
}

RunResult run(const json& j) {
  RunResult r = simulate(test::scenario_from(j));
  EXPECT_TRUE(r.ok()) << r.status;
  return r;
}

/// Largest |single - stacked| over the rows, for the columns of body `b` of the stacked run
/// (`stacked_n`, `single_n`: position coordinates of each run), relative to the largest |value|
/// of that column group; `prefix` is ed_, ee_ or u_.
double body_mismatch(const RunResult& stacked, int stacked_n, const RunResult& single, int single_n, int b,
                     const std::string& prefix) {
  EXPECT_EQ(stacked.row_count(), single.row_count());
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (column in single, column in stacked)
  for (int j = 0; j < single_n; ++j)
    pairs.emplace_back(test::column(single, prefix + std::to_string(j + 1)),
                       test::column(stacked, prefix + std::to_string(3 * b + j + 1)));
  for (int j = 0; j < 3; ++j)
    pairs.emplace_back(test::column(single, prefix + std::to_string(single_n + j + 1)),
                       test::column(stacked, prefix + std::to_string(stacked_n + 3 * b + j + 1)));
  double diff = 0.0, scale = 0.0;
  const std::size_t ws = single.columns.size(), wk = stacked.columns.size();
  for (std::size_t k = 0; k < std::min(stacked.row_count(), single.row_count()); ++k)
    for (const auto& [cs, ck] : pairs) {
      diff = std::max(diff, std::abs(single.data[k * ws + cs] - stacked.data[k * wk + ck]));
      scale = std::max(scale, std::abs(single.data[k * ws + cs]));
    }
  return diff / scale;
}

TEST(Formation, TwoBodiesTogetherAreTwoIndependentLoops) {
  // M, C, g, the gains and the desired motion are block diagonal over the bodies, and so is
  // every step of both control laws (the LDLT of a block-diagonal M factors each block on its
  // own; products with the zero off-diagonal blocks add exact zeros). The one coupling left is
  // numerical: the integrator's error control takes one norm over the whole state, so the
  // stacked run takes other steps than the separate runs (a few steps in 6000 here).
  // Tolerances: CVODE is a poor referee, because its error control is relative to the states
  // (quaternions and positions of order 1) while the errors compared are ~1e-3 of them: even
  // rtol 1e-12 leaves ~1e-9 of the errors' range between the runs (measured 9.5e-10). Instead
  // ARKODE's ERK of order 4 with max_step = 0.5 ms (T / 10): within a sample the input is held,
  // the plant's solution is smooth on the time scale 1/|w| ~ 2 s (translation is exactly
  // quadratic in t, which the method integrates exactly), so the truncation error of one step is
  // ~(h |w|)^5 ~ 1e-18, below round-off, whichever steps each run takes. What is left is
  // round-off: ~1e-16 per step over 6000 steps, ~1e-14 of the errors' range (1e-12 asserted,
  // measured <= 1.2e-13), and in u up to ~100 times more, because u feeds back velocity
  // estimates (the filter s / (1 + s tau) has the gain 2 / (2 tau + T) = 133 1/s, the observer
  // L_v / M ~ 200 1/s) times K_v: 1e-10 asserted, measured <= 1.1e-12. Both are far inside the
  // 1e-9 that matters for a user.
  const json sim = {{"t_final", 3.0}, {"integrator", "arkode_erk"}, {"rtol", 1e-8}, {"atol", 1e-10}, {"max_step", 0.0005}};
  const auto bodies = two_bodies();
  for (const json& controller : {kOutputFeedback, kPassivityFilter}) {
    const bool observer = controller["type"] == "output_feedback";
    for (bool translation : {true, false}) {
      SCOPED_TRACE(controller.dump() + (translation ? " with translation" : " attitude only"));
      const RunResult both = run(formation(bodies, translation, controller, sim));
      const int n2 = translation ? 6 : 0, n1 = translation ? 3 : 0;
      std::vector<RunResult> alone;
      for (int b = 0; b < 2; ++b) {
        alone.push_back(run(formation({bodies[b]}, translation, controller, sim)));
        EXPECT_LT(body_mismatch(both, n2, alone[b], n1, b, "ed_"), 1e-12) << "body " << b;
        if (observer) {
          EXPECT_LT(body_mismatch(both, n2, alone[b], n1, b, "ee_"), 1e-12) << "body " << b;
        }
        EXPECT_LT(body_mismatch(both, n2, alone[b], n1, b, "u_"), 1e-10) << "body " << b;
      }
      // Teeth: the bodies do differ, so a mix-up of columns would show.
      EXPECT_GT(std::abs(alone[0].metrics.rms_att - alone[1].metrics.rms_att), 0.1 * alone[0].metrics.rms_att);
      // V (B1) is a sum over the blocks, so V of the pair is the sum of the bodies' V.
      if (observer) {
        double V_diff = 0.0, V_max = 0.0;
        const std::size_t i2 = test::column(both, "V"), i1 = test::column(alone[0], "V");
        for (std::size_t k = 0; k < both.row_count(); ++k) {
          const double V = both.data[k * both.columns.size() + i2];
          const double V_ab = alone[0].data[k * alone[0].columns.size() + i1] + alone[1].data[k * alone[1].columns.size() + i1];
          V_diff = std::max(V_diff, std::abs(V - V_ab));
          V_max = std::max(V_max, V);
        }
        EXPECT_LT(V_diff, 1e-12 * V_max);  // V is quadratic in the errors: twice their relative mismatch
      }
      // The metrics are norms over the stacked errors and commands: their squares add up.
      const auto sq = [](double x) { return x * x; };
      EXPECT_NEAR(sq(both.metrics.rms_att), sq(alone[0].metrics.rms_att) + sq(alone[1].metrics.rms_att),
                  1e-12 * sq(both.metrics.rms_att));
      EXPECT_NEAR(sq(both.metrics.chatter), sq(alone[0].metrics.chatter) + sq(alone[1].metrics.chatter),
                  1e-10 * sq(both.metrics.chatter));
      if (translation) {  // braces: gtest's EXPECT is an if-else
        EXPECT_NEAR(sq(both.metrics.rms_pos), sq(alone[0].metrics.rms_pos) + sq(alone[1].metrics.rms_pos),
                    1e-12 * sq(both.metrics.rms_pos));
      }
    }
  }
}

TEST(Formation, RigidBodyIsRigidBodiesWithOneBody) {
  // `rigid_body` is `rigid_bodies` with one body and no translation: the same model terms and the
  // same arithmetic, so every logged value agrees to the last bit (0 asserted; any difference
  // would mean the two types took different code paths).
  const json sim = {{"t_final", 3.0}};
  const auto bodies = two_bodies();
  for (const json& controller : {kOutputFeedback, kPassivityFilter}) {
    for (const Body& b : bodies) {
      json many = formation({b}, false, controller, sim);
      json one = many;
      one["system"] = {{"type", "rigid_body"}, {"inertia", b.inertia}};
      one["controller_model"] = {{"inertia", b.model_inertia}};
      const RunResult r1 = run(one), rk = run(many);
      ASSERT_EQ(r1.columns, rk.columns);
      EXPECT_EQ(r1.data, rk.data);
    }
  }
}

/// The translational error dynamics of one coordinate, derived from (22) and (24) with C = 0,
/// g = 0, A(.) = I on positions, the exact model and exact measurements (continuous time).
/// Plant m xddot = u. With x~_d = x_d - x, x~_e = x_e - x, x~_de = x~_d - x~_e and x_e' = v_e:
///   v_r = xdot_d + l_d x~_de,  v_o = v_e + l_e x~_e,  de_de/dt = xdot_d - v_e = x~_d' - x~_e',
///   a_r = xddot_d + l_d (xdot_d - v_e),  u = m a_r + k_v (v_r - v_o) + k_p x~_d,
///   zdot = m a_r - (l_p + l_v l_e) x~_e + k_p x~_d,  v_e = (z - l_v x~_e) / m - l_e x~_e.
/// Let sigma_d = v_r - xdot = x~_d' + l_d (x~_d - x~_e), sigma_e = v_o - xdot = x~_e' + l_e x~_e.
/// Tracking: m sigma_d' = m a_r - m xddot = m a_r - u = -k_v (sigma_d - sigma_e) - k_p x~_d.
/// Observer: z = m v_o + l_v x~_e, so m sigma_e' = zdot - l_v x~_e' - u
///   = -(l_p + l_v l_e) x~_e + k_p x~_d - l_v x~_e' - k_v (sigma_d - sigma_e) - k_p x~_d
///   = -l_p x~_e - l_v sigma_e - k_v sigma_d + k_v sigma_e.
/// That is (31)-(32) with C = 0, A = I:
///   m sigma_d' + k_v sigma_d + k_p x~_d = k_v sigma_e,  m sigma_e' + (l_v - k_v) sigma_e + l_p x~_e = -k_v sigma_d.
/// In xi = [x~_d, x~_e, sigma_d, sigma_e] the system is xi' = A xi, autonomous: the desired motion
/// x_d(t) drops out, so it holds during the motion too.
Eigen::Matrix4d translational_error_matrix(double m, double kp, double kv, double ld, double lp, double lv, double le) {
  Eigen::Matrix4d A;
  A << -ld, ld, 1.0, 0.0,             //
      0.0, -le, 0.0, 1.0,             //
      -kp / m, 0.0, -kv / m, kv / m,  //
      0.0, -lp / m, -kv / m, -(lv - kv) / m;
  return A;
}

TEST(Formation, TranslationWithAttitudesHeldIsTheLinearErrorSystem) {
  // Attitudes held (angle 0, no initial attitude error, no angular velocity): the attitude blocks
  // stay exactly at rest (every attitude term of (22), (24) vanishes), and each position
  // coordinate of each body follows xi' = A xi above, started at x~_d(0) = x_d(0) - x(0),
  // x~_e(0) = 0 (x_e(0) is the exact first measurement), sigma_d(0) = -xdot(0) + l_d x~_d(0),
  // sigma_e(0) = -xdot(0) (v_e(0) = 0). Two bodies of 50 and 80 kg with mass-scaled gains: the
  // same eigenvalues, -41.5, -14.8, -5.56, -3.12 1/s, all real.
  auto bodies = two_bodies();
  for (Body& b : bodies) {
    b.angle = 0.0;
    b.attitude_error = {0.0, 0.0, 0.0};
    b.velocity = {0.0, 0.0, 0.0};
  }
  const double t_final = 6.0;
  json j =
      formation(bodies, true, kOutputFeedback, {{"t_final", t_final}, {"rtol", 1e-12}, {"atol", 1e-14}, {"log_period", 0.01}});
  j.erase("controller_model");
  j["sampling"]["period"] = 0.0;
  const RunResult r = run(j);
  const std::size_t w = r.columns.size(), rows = r.row_count();

  // (a) The whole history against exp(A t) xi(0), coordinate by coordinate. CVODE's error
  // control is relative to the states (positions ~1-2 m) at rtol 1e-12 per step; the error
  // system is exponentially stable, so local errors do not pile up beyond the ~10^2 steps of one
  // decay time: ~1e-10 m. 1e-10 m asserted (measured 9e-12 m) against initial errors of 2-3 cm.
  double slowest = 1e300, mismatch = 0.0;
  for (int c = 0; c < 6; ++c) {
    const Body& b = bodies[c / 3];
    const auto g = [&](const char* name) { return b.gains.at(name).first; };
    const Eigen::Matrix4d A =
        translational_error_matrix(b.mass, g("Kp"), g("Kv"), g("Lambda_d"), g("Lp"), g("Lv"), g("Lambda_e"));
    slowest = std::min(slowest, -Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues().real().maxCoeff());
    const double x_d0 = b.position_start[c % 3], x0 = b.position[c % 3], xdot0 = b.linear_velocity[c % 3];
    const Eigen::Vector4d xi0(x_d0 - x0, 0.0, -xdot0 + g("Lambda_d") * (x_d0 - x0), -xdot0);
    const std::size_t ied = test::column(r, "ed_" + std::to_string(c + 1)), iee = test::column(r, "ee_" + std::to_string(c + 1));
    for (std::size_t k = 0; k < rows; ++k) {
      const double t = r.data[k * w];
      const Eigen::Vector4d xi = (A * t).exp() * xi0;
      mismatch = std::max({mismatch, std::abs(r.data[k * w + ied] - xi(0)), std::abs(r.data[k * w + iee] - xi(1))});
    }
  }
  EXPECT_LT(mismatch, 1e-10) << "largest |e(t) - exp(A t) xi(0)| [m]";
  for (int c = 6; c < 12; ++c)  // the attitudes never moved
    for (std::size_t k = 0; k < rows; ++k) EXPECT_EQ(r.data[k * w + test::column(r, "ed_" + std::to_string(c + 1))], 0.0);

  // (b) The decay rate: least-squares fit of log ||[x~_d; x~_e]|| = a - lambda t over [2, 5] s,
  // where ||.|| falls from 1.9e-4 to 1.7e-8 m (from 5.2e-2 m at t = 0), far above the
  // integrator's 1e-11 m. The next mode,
  // -5.56 1/s, is 2.45 1/s faster: its share of the norm is e^(-2.45 * 2) ~ 1e-2 times its
  // initial ratio at the window's start and falls off across it; the bias it puts on the fitted
  // slope is of the order of that share times 2.45 / 3.12 averaged over the window, a few 1e-3 at
  // most: 0.5% asserted (measured: fitted 3.11455 1/s, predicted 3.11513 1/s, 0.02%).
  double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = r.data[k * w];
    if (t < 2.0 - 1e-9 || t > 5.0 + 1e-9) continue;
    double e2 = 0.0;
    for (int c = 0; c < 6; ++c)
      e2 += std::pow(r.data[k * w + test::column(r, "ed_" + std::to_string(c + 1))], 2) +
            std::pow(r.data[k * w + test::column(r, "ee_" + std::to_string(c + 1))], 2);
    const double y = 0.5 * std::log(e2);
    st += t, sy += y, stt += t * t, sty += t * y, n += 1;
  }
  const double fitted = -(n * sty - st * sy) / (n * stt - st * st);
  EXPECT_NEAR(fitted, slowest, 0.005 * slowest) << "fitted " << fitted << " 1/s, linear analysis " << slowest << " 1/s";
}

/// Per-channel sensor lists for two translating bodies: 6 position channels, then 2 x 4
/// quaternion components (docs/reference/scenario.md: `range`, `bits`, `noise_std` one per channel).
template <class T>
json per_channel(const T& position, const T& quaternion) {
  json v = json::array();
  for (int i = 0; i < 6; ++i) v.push_back(position);
  for (int i = 0; i < 8; ++i) v.push_back(quaternion);
  return v;
}

std::string input_error_key(const json& j) {
  try {
    build_setup(test::scenario_from(j));
  } catch (const io::InputError& e) {
    return e.key_path() + ": " + e.what();
  }
  return "";
}

TEST(Formation, QuantisedPositionsNeedTheirOwnRange) {
  // Positions have no natural full scale: quantising them needs a range per channel. A single
  // [lo, hi] is refused too, since it would impose the quaternions' range on the positions.
  json j = formation(two_bodies(), true, kOutputFeedback, {{"t_final", 0.1}});
  j["sensor"] = {{"bits", 12}, {"seed", 1}};
  std::string msg = input_error_key(j);
  EXPECT_EQ(msg.rfind("sensor.range: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("channel 1 (a position)"), std::string::npos) << msg;
  j["sensor"]["range"] = {-1, 1};
  msg = input_error_key(j);
  EXPECT_EQ(msg.rfind("sensor.range: ", 0), 0u) << msg;
  // Quantising only the quaternions needs no position range; nor does noise alone.
  j["sensor"] = {{"bits", per_channel(0, 12)}, {"noise_std", 1e-4}};
  EXPECT_EQ(input_error_key(j), "");
  // Without translation every channel is a quaternion component, with the default [-1, 1].
  json att = formation(two_bodies(), false, kOutputFeedback, {{"t_final", 0.1}});
  att["sensor"] = {{"bits", 12}};
  EXPECT_EQ(input_error_key(att), "");
  // A list of the wrong length names its key.
  j["sensor"] = {{"bits", {16, 16, 12}}, {"range", per_channel(json{-20, 20}, json{-1, 1})}};
  msg = input_error_key(j);
  EXPECT_EQ(msg.rfind("sensor.bits: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("14 channels"), std::string::npos) << msg;
}

TEST(Formation, SensorChannelsTakeTheirOwnBitsRangeAndNoise) {
  json j = formation(two_bodies(), true, kOutputFeedback, {{"t_final", 0.1}});
  j["sensor"] = {{"bits", per_channel(16, 12)},
                 {"range", per_channel(json{-20, 20}, json{-1, 1})},
                 {"noise_std", per_channel(5e-4, 1.4e-5)},
                 {"seed", 3}};
  const scenario::Setup st = build_setup(test::scenario_from(j));
  ASSERT_EQ(st.sensor->channel_count(), 14);
  for (int i = 0; i < 14; ++i) {
    const sensors::ChannelSpec& c = st.sensor->channel(i);
    const bool position = i < 6;
    EXPECT_EQ(c.bits, position ? 16 : 12) << i;
    EXPECT_EQ(c.lo, position ? -20.0 : -1.0) << i;
    EXPECT_EQ(c.hi, position ? 20.0 : 1.0) << i;
    EXPECT_EQ(c.noise_std, position ? 5e-4 : 1.4e-5) << i;
  }
  // A noise power spectral density P applies to every channel: sigma = sqrt(P / T).
  j["sensor"] = {{"noise_power", 1e-12}, {"bits", per_channel(16, 12)}, {"range", per_channel(json{-20, 20}, json{-1, 1})}};
  const scenario::Setup st2 = build_setup(test::scenario_from(j));
  for (int i = 0; i < 14; ++i) EXPECT_DOUBLE_EQ(st2.sensor->channel(i).noise_std, std::sqrt(1e-12 / 0.005)) << i;
}

TEST(Formation, PositionsAreQuantisedWithTheirOwnStep) {
  // 4 bits over [-8, 8] m on positions (step 1 m), 20 bits on the quaternions (step 2^-19), no
  // noise. The observer starts on the first measurement, x_e(0) = quantise(x(0)), so the logged
  // estimation error at t = 0 is the quantisation error of each channel: exactly
  // quantise(x(0)) - x(0) for the positions (round-off 1e-16 asserted 1e-15), and at most one
  // quaternion step for the attitudes (four components off by half a step each, re-normalised).
  const auto bodies = two_bodies();
  json j = formation(bodies, true, kOutputFeedback, {{"t_final", 0.1}});
  j["sensor"] = {{"bits", per_channel(4, 20)}, {"range", per_channel(json{-8, 8}, json{-1, 1})}};
  const RunResult r = run(j);
  const double q_att = 2.0 / std::ldexp(1.0, 20);
  for (int c = 0; c < 6; ++c) {
    const double x0 = bodies[c / 3].position[c % 3];
    const double expected = sensors::quantise(x0, 4, -8, 8) - x0;  // -8 + round(x0 + 8)
    EXPECT_NEAR(r.data[test::column(r, "ee_" + std::to_string(c + 1))], expected, 1e-15) << "position " << c;
    EXPECT_NEAR(expected, std::round(x0) - x0, 1e-15);  // the 1 m grid, independently
  }
  double att = 0.0;
  for (int c = 6; c < 12; ++c) att = std::max(att, std::abs(r.data[test::column(r, "ee_" + std::to_string(c + 1))]));
  EXPECT_LT(att, q_att);
}

/// The translational loop of one position coordinate of a rigid_bodies scenario, sampled, by
/// hand from docs/model.md §2.1 and §3 (positions: C = 0, g = 0, A(.) = I): plant mass m, model mass m_c,
/// desired x_d(t) = start + disp s(t / D) with the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5.
/// At t_k, from the exact measurement x_k (x~_d = x_d - x, x~_e = x_e - x, x~_de = x_d - x_e):
///   v_e = (z - l_v x~_e) / m_c - l_e x~_e,  v_r = xdot_d + l_d x~_de,  v_o = v_e + l_e x~_e,
///   a_r = xddot_d + l_d (xdot_d - v_e),  u = m_c a_r + k_v (v_r - v_o) + k_p x~_d,
///   z' = m_c a_r - (l_p + l_v l_e) x~_e + k_p x~_d;
/// then u is held: x+ = x + T xdot + T^2 u / (2 m), xdot+ = xdot + T u / m (exact), and the
/// observer steps by forward Euler: x_e+ = x_e + T v_e, z+ = z + T z'. Started at rest with
/// x_e(0) = x(0) and v_e(0) = 0, so z(0) = 0. Returns x~_d at t_0 .. t_K.
std::vector<double> hand_translation(double m, double m_c, const std::map<std::string, double>& g, double start, double disp,
                                     double x0, double D, double T, long K) {
  double x = x0, xdot = 0.0, x_e = x0, z = 0.0;
  std::vector<double> e;
  for (long k = 0; k <= K; ++k) {
    const double t = k * T, tau = std::min(t / D, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double s_dot = t < D ? 30 * tau * tau * (1 - tau) * (1 - tau) / D : 0.0;
    const double s_ddot = t < D ? 60 * tau * (1 - 3 * tau + 2 * tau * tau) / (D * D) : 0.0;
    const double x_d = start + disp * s, xdot_d = disp * s_dot, xddot_d = disp * s_ddot;
    const double ed = x_d - x, ee = x_e - x, ede = x_d - x_e;
    const double v_e = (z - g.at("Lv") * ee) / m_c - g.at("Lambda_e") * ee;
    const double v_r = xdot_d + g.at("Lambda_d") * ede, v_o = v_e + g.at("Lambda_e") * ee;
    const double a_r = xddot_d + g.at("Lambda_d") * (xdot_d - v_e);
    const double u = m_c * a_r + g.at("Kv") * (v_r - v_o) + g.at("Kp") * ed;
    const double z_dot = m_c * a_r - (g.at("Lp") + g.at("Lv") * g.at("Lambda_e")) * ee + g.at("Kp") * ed;
    e.push_back(ed);
    x += T * xdot + T * T * u / (2 * m);
    xdot += T * u / m;
    x_e += T * v_e;
    z += T * z_dot;
  }
  return e;
}

TEST(Formation, ConfigShowsThePapersComparisonForTwoSpacecraft) {
  // configs/formation_two_spacecraft.json and its passivity baseline: the paper's Sec. IV.A
  // finding carried to R^6 x SO(3)^2. Both track alike (the same K_p, K_v, Lambda_d, and the same
  // initial errors dominate the RMS: positions within 10%, attitudes within 15%), while the
  // filtered-derivative baseline chatters several times more (asserted: > 3.3x).
  //
  // The position errors are checked against the hand-built sampled translational loop above, with
  // the config's own masses (10% model error), gains, motion and initial positions. Without the
  // sensor the code's loop is that linear system exactly, up to CVODE's error (rtol 1e-8 on
  // positions of ~2 m: ~1e-8 m per sample, damped by the stable error dynamics): every logged
  // x~_d within 1e-6 m of the hand values (errors are ~3e-2 m) and rms_pos within 1e-5 relative.
  // With the config's sensor (16 bits over 10 m: step 1.5e-4 m; noise 1e-4 m), the measurement
  // errors of ~1e-4 m move an RMS of ~1.8e-2 m by < 1e-4 / 1.8e-2 = 0.6% even if they acted
  // coherently: 1% asserted.
  const std::string file = std::string(OFC_SOURCE_DIR) + "/configs/formation_two_spacecraft.json";
  const json cfg = json::parse(std::ifstream(file));
  const double T = cfg["sampling"]["period"], t_final = cfg["simulation"]["t_final"], D = cfg["trajectory"]["duration"];
  const long K = std::lround(t_final / T);
  std::vector<std::vector<double>> hand(6);
  for (int c = 0; c < 6; ++c) {
    const int b = c / 3;
    std::map<std::string, double> g;
    for (const char* name : {"Kp", "Kv", "Lp", "Lv"}) g[name] = cfg["controller"][name]["position"][c];
    for (const char* name : {"Lambda_d", "Lambda_e"}) g[name] = cfg["controller"][name]["position"];
    hand[c] = hand_translation(cfg["system"]["bodies"][b]["mass"], cfg["controller_model"]["bodies"][b]["mass"], g,
                               cfg["trajectory"]["position"]["start"][c], cfg["trajectory"]["position"]["displacement"][c],
                               cfg["initial"]["position"][b][c % 3], D, T, K);
  }
  double sum = 0.0;
  for (long k = 0; k <= K; ++k)
    for (int c = 0; c < 6; ++c) sum += hand[c][k] * hand[c][k];
  const double rms_pos_hand = std::sqrt(sum / (K + 1));

  json exact = cfg;
  exact.erase("sensor");
  const RunResult ex = simulate(test::scenario_from(exact, file));
  ASSERT_TRUE(ex.ok()) << ex.status;
  ASSERT_EQ(ex.row_count(), static_cast<std::size_t>(K + 1));
  double worst = 0.0;
  for (int c = 0; c < 6; ++c) {
    const std::size_t j = test::column(ex, "ed_" + std::to_string(c + 1));
    for (long k = 0; k <= K; ++k) worst = std::max(worst, std::abs(ex.data[k * ex.columns.size() + j] - hand[c][k]));
  }
  EXPECT_LT(worst, 1e-6) << "largest |x~_d - hand| [m]";
  EXPECT_NEAR(ex.metrics.rms_pos, rms_pos_hand, 1e-5 * rms_pos_hand);

  const auto load = [](const char* name) {
    RunResult r = simulate(io::load_scenario(std::string(OFC_SOURCE_DIR) + "/configs/" + name));
    EXPECT_TRUE(r.ok()) << name << ": " << r.status;
    return r;
  };
  const RunResult of = load("formation_two_spacecraft.json");
  const RunResult pf = load("formation_two_spacecraft_passivity_filter.json");
  EXPECT_NEAR(of.metrics.rms_pos, rms_pos_hand, 0.01 * rms_pos_hand);
  EXPECT_NEAR(of.metrics.rms_pos, pf.metrics.rms_pos, 0.1 * pf.metrics.rms_pos);
  EXPECT_NEAR(of.metrics.rms_att, pf.metrics.rms_att, 0.15 * pf.metrics.rms_att);
  EXPECT_LT(of.metrics.chatter, 0.3 * pf.metrics.chatter);
}

}  // namespace
}  // namespace ofc::simulation
