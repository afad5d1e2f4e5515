// `check`'s predicted covariance and chatter (stability/noise_prediction.hpp) against computations
// that share none of its code, tight enough that a 10% error in ONE channel's variance fails:
//  - a hand-built two-channel discrete loop whose stationary covariance has a closed form;
//  - the channel variances of every sensor kind (noise power, noise std, quantiser step) by hand;
//  - a Kronecker solve of the Stein equation, vec P = (I - A (x) A)^-1 vec(B S B^T), on the
//    linearised A, B, C, D of the spacecraft, the formation, the DH arm and the Panda in joint
//    space, each with a different variance on every channel, against `predict_noise`'s `end`;
//  - the prediction along the motion against many seeded simulations of the spacecraft, with a
//    tolerance from the seeds' spread.
// Deliberate breaks of src/stability/noise_prediction.cpp, each seen failing the tests named
// (then undone; the whole of tests/stability/noise_prediction*_test.cpp run under each):
//  (a) measurement_variance: S(0) *= 1.1, 10% on the first channel's variance (the quaternion's
//      eta): failed MeasurementVarianceOfEveryChannelKind... and KroneckerSteinOnEverySystem (all
//      four systems); the older tests of noise_prediction_test.cpp all PASSED it (their spacecraft
//      rests at the identity, where eta's error drops out to first order), as did the motion test
//      below (eta weighs ~sin^2(15 deg) there);
//  (b) measurement_variance: S(1) *= 1.1: failed MeasurementVariance..., KroneckerStein...,
//      MotionPredictionMatchesManySeeds (predicted chatter^2 2.438 against the seeds' 2.362 +- 0.013)
//      and, of the older tests, the hand-model ones;
//  (c) predict: S(0, 0) *= 1.1 after measurement_variance: failed TwoChannelLoopMatchesItsClosedForm
//      and KroneckerSteinOnEverySystem (the older tests all passed it).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "scenario/assembly.hpp"
#include "stability/linearisation.hpp"
#include "stability/noise_prediction.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"

namespace ofc::stability {
namespace {

using nlohmann::json;

TEST(NoisePredictionOracle, TwoChannelLoopMatchesItsClosedForm) {
  // x_k+1 = diag(a) x_k + diag(b) m_k, c_k = C x_k + D m_k, cov(m) = diag(S): the states are
  // independent AR(1) processes, P = diag(b_i^2 S_i / (1 - a_i^2)), and by the prediction's formula of docs/model.md (section 4)
  //   chatter^2 = sum_i C_i^2 (a_i - 1)^2 P_ii + (C_i b_i - D_i)^2 S_i + D_i^2 S_i,
  //   rms_att^2 = |e_att0|^2 + sum_i P_ii (E_att = I), rms_command^2 = sum_i C_i^2 P_ii + D_i^2 S_i.
  // a_2 = 0.999 is slow like the loops' Lambda_d modes. The doubling stops at 1e-15 relative:
  // 1e-10 relative is round-off, while 10% on one channel moves chatter^2 by >= 3% here.
  const double a[2] = {0.6, 0.999}, b[2] = {0.8, -0.05}, c[2] = {3.0, -40.0}, d[2] = {1.5, 0.7};
  const Eigen::Vector2d S(2.0e-3, 5.0e-4);
  MeasurementSensitivity m;
  m.A = Eigen::Vector2d(a[0], a[1]).asDiagonal();
  m.B = Eigen::Vector2d(b[0], b[1]).asDiagonal();
  m.C.resize(1, 2);
  m.C << c[0], c[1];
  m.D.resize(1, 2);
  m.D << d[0], d[1];
  m.E_pos.resize(0, 2);
  m.e_pos0.resize(0);
  m.E_att = Eigen::MatrixXd::Identity(2, 2);
  m.e_att0 = Eigen::Vector2d(0.01, -0.02);
  m.E_est = Eigen::MatrixXd::Ones(1, 2);
  m.e_est0 = Eigen::VectorXd::Zero(1);
  double chatter2 = 0, att2 = m.e_att0.squaredNorm(), cmd2 = 0, est2 = 0;
  for (int i = 0; i < 2; ++i) {
    const double P = b[i] * b[i] * S(i) / (1 - a[i] * a[i]);
    chatter2 +=
        c[i] * c[i] * (a[i] - 1) * (a[i] - 1) * P + (c[i] * b[i] - d[i]) * (c[i] * b[i] - d[i]) * S(i) + d[i] * d[i] * S(i);
    att2 += P, est2 += P, cmd2 += c[i] * c[i] * P + d[i] * d[i] * S(i);
  }
  const PredictedNoise p = predict(m, S);
  EXPECT_NEAR(p.chatter, std::sqrt(chatter2), 1e-10 * std::sqrt(chatter2));
  EXPECT_NEAR(p.rms_att, std::sqrt(att2), 1e-10 * std::sqrt(att2));
  EXPECT_NEAR(p.rms_est, std::sqrt(est2), 1e-10 * std::sqrt(est2));
  EXPECT_NEAR(p.rms_command, std::sqrt(cmd2), 1e-10 * std::sqrt(cmd2));
}

TEST(NoisePredictionOracle, MeasurementVarianceOfEveryChannelKindIsItsClosedForm) {
  // From a scenario: noise power P (variance P / T per sample), then per-channel noise std and
  // per-channel quantisers over per-channel ranges, q = (hi - lo) / 2^bits, uniform error q^2/12.
  // Every channel different, so a channel swapped or one variance off by 1e-9 fails (exact
  // arithmetic on both sides up to one rounding: 1e-14 relative).
  json j = test::spacecraft_scenario(0.1);
  j["sensor"] = {{"noise_power", 2e-12}, {"seed", 3}};
  {
    const scenario::Setup s = scenario::build_setup(test::scenario_from(j));
    std::vector<sensors::ChannelSpec> ch;
    for (int i = 0; i < s.sensor->channel_count(); ++i) ch.push_back(s.sensor->channel(i));
    const Eigen::VectorXd S = measurement_variance(ch);
    ASSERT_EQ(S.size(), 4);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(S(i), 2e-12 / 0.005, 1e-14 * 2e-12 / 0.005) << i;
  }
  const double std_[4] = {1e-4, 2e-4, 0.0, 5e-5};
  const int bits[4] = {12, 0, 10, 14};
  const double lo[4] = {-1, -1, -0.5, -2}, hi[4] = {1, 1, 1.5, 2};
  j["sensor"] = {{"noise_std", {std_[0], std_[1], std_[2], std_[3]}},
                 {"bits", {bits[0], bits[1], bits[2], bits[3]}},
                 {"range", {{lo[0], hi[0]}, {lo[1], hi[1]}, {lo[2], hi[2]}, {lo[3], hi[3]}}},
                 {"seed", 3}};
  const scenario::Setup s = scenario::build_setup(test::scenario_from(j));
  std::vector<sensors::ChannelSpec> ch;
  for (int i = 0; i < s.sensor->channel_count(); ++i) ch.push_back(s.sensor->channel(i));
  const Eigen::VectorXd S = measurement_variance(ch);
  ASSERT_EQ(S.size(), 4);
  for (int i = 0; i < 4; ++i) {
    const double q = bits[i] > 0 ? (hi[i] - lo[i]) / std::pow(2.0, bits[i]) : 0.0;
    const double expected = std_[i] * std_[i] + q * q / 12.0;
    EXPECT_NEAR(S(i), expected, 1e-14 * expected) << "channel " << i;
  }
}

/// A config of this checkout as JSON, its robot path made absolute.
json oracle_config(const std::string& name) {
  std::ifstream in(test::source_file("configs/" + name));
  json j = json::parse(in);
  if (j["system"].contains("model"))
    j["system"]["model"] = test::source_file("configs/" + j["system"]["model"].get<std::string>());
  return j;
}

/// The Stein equation P = A P A^T + B S B^T solved by vectorisation (column-major vec:
/// vec(A P A^T) = (A (x) A) vec P), one LU of I - A (x) A, then P as the sum over the channels of
/// S_i P_i, P_i the solution for channel i alone (the equation is linear in S).
struct KroneckerStein {
  std::vector<Eigen::MatrixXd> P_of_channel;
  KroneckerStein(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
    const int d = static_cast<int>(A.rows());
    Eigen::MatrixXd AA(d * d, d * d);
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) AA.block(i * d, j * d, d, d) = A(i, j) * A;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(d * d, d * d) - AA);
    for (int c = 0; c < B.cols(); ++c) {
      const Eigen::MatrixXd Q = B.col(c) * B.col(c).transpose();
      const Eigen::VectorXd vecP = lu.solve(Eigen::Map<const Eigen::VectorXd>(Q.data(), d * d));
      P_of_channel.push_back(Eigen::Map<const Eigen::MatrixXd>(vecP.data(), d, d));
    }
  }
  Eigen::MatrixXd P(const Eigen::VectorXd& S) const {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(P_of_channel[0].rows(), P_of_channel[0].cols());
    for (int c = 0; c < S.size(); ++c) sum += S(c) * P_of_channel[static_cast<std::size_t>(c)];
    return sum;
  }
};

/// The prediction's numbers by the formulas of docs/model.md (section 4) from the sensitivities, S and P.
PredictedNoise oracle_prediction(const MeasurementSensitivity& m, const Eigen::VectorXd& S_diag, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd S = S_diag.asDiagonal();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(P.rows(), P.cols());
  const Eigen::MatrixXd G = m.C * (m.A - I), H = m.C * m.B - m.D;
  PredictedNoise p;
  p.chatter = std::sqrt((G * P * G.transpose()).trace() + (H * S * H.transpose()).trace() + (m.D * S * m.D.transpose()).trace());
  auto rms = [&](const Eigen::VectorXd& e0, const Eigen::MatrixXd& E) {
    return std::sqrt(e0.squaredNorm() + (E * P * E.transpose()).trace());
  };
  p.rms_pos = rms(m.e_pos0, m.E_pos), p.rms_att = rms(m.e_att0, m.E_att), p.rms_est = rms(m.e_est0, m.E_est);
  p.rms_command = std::sqrt((m.C * P * m.C.transpose()).trace() + (m.D * S * m.D.transpose()).trace());
  return p;
}

TEST(NoisePredictionOracle, KroneckerSteinOnEverySystem) {
  // Each system's sensor with a different noise std on every channel (std_i = s0 (1 + 0.37 i),
  // plus a quantiser on the quaternion channels where the config has one) and S_i by hand;
  // `predict_noise` (measurement_variance, then Smith's doubling) against the Kronecker solve on
  // the same linearisation. Both solve the same linear equations: the doubling to 1e-15 of the
  // largest entry, the LU with a backward error of eps times cond(I - A (x) A) ~ 1 / (1 - rho^2)
  // ~ 1e5 for the slow modes: 1e-8 relative covers both. The test then shows its teeth: for every
  // channel it computes (Kronecker) the chatter and rms with that channel's variance 10% larger,
  // and asserts that each channel that matters at all (moves a number by more than 1e-6) moves
  // one of them by more than 10 times the tolerance, so a 10% error in any channel fails.
  struct Case {
    const char* config;
    int channels;  // n positions or joints, then 4 per quaternion
    double s0;
    int quaternion_from;  // first quaternion channel (quantised at 12 bits over [-1, 1]); -1: none
  };
  for (const Case& cs :
       {Case{"spacecraft_output_feedback.json", 4, 1e-4, 0}, Case{"formation_two_spacecraft.json", 14, 1e-4, 6},
        Case{"manipulator_output_feedback.json", 6, 2e-6, -1}, Case{"panda_joint_output_feedback.json", 7, 2e-6, -1}}) {
    SCOPED_TRACE(cs.config);
    json j = oracle_config(cs.config);
    json stds = json::array(), bits = json::array(), range = json::array();
    Eigen::VectorXd S(cs.channels);
    for (int i = 0; i < cs.channels; ++i) {
      const double s = cs.s0 * (1.0 + 0.37 * i);
      const bool quantised = cs.quaternion_from >= 0 && i >= cs.quaternion_from;
      const double q = quantised ? 2.0 / 4096.0 : 0.0;
      stds.push_back(s), bits.push_back(quantised ? 12 : 0), range.push_back(quantised ? json{-1, 1} : json{-10, 10});
      S(i) = s * s + q * q / 12.0;
    }
    j["sensor"] = {{"noise_std", stds}, {"seed", 1}};
    if (cs.quaternion_from >= 0) j["sensor"]["bits"] = bits, j["sensor"]["range"] = range;
    scenario::Setup setup = scenario::build_setup(test::scenario_from(j, test::source_file("configs/" + std::string(cs.config))));
    ASSERT_EQ(setup.sensor->channel_count(), cs.channels);
    MeasurementSensitivity m;
    const Linearisation lin = linearise(setup, {}, &m);
    ASSERT_LT(lin.spectral_radius, 1.0);
    const PredictedNoise got = predict_noise(setup, lin, m).end;
    const KroneckerStein stein(m.A, m.B);
    const PredictedNoise want = oracle_prediction(m, S, stein.P(S));
    constexpr double kTol = 1e-8;
    EXPECT_NEAR(got.chatter, want.chatter, kTol * want.chatter);
    EXPECT_NEAR(got.rms_att, want.rms_att, kTol * want.rms_att);
    EXPECT_NEAR(got.rms_est, want.rms_est, kTol * want.rms_est);
    EXPECT_NEAR(got.rms_command, want.rms_command, kTol * want.rms_command);
    if (got.has_position) {
      EXPECT_NEAR(got.rms_pos, want.rms_pos, kTol * want.rms_pos);
    }
    int mattering = 0;
    for (int i = 0; i < cs.channels; ++i) {
      Eigen::VectorXd S1 = S;
      S1(i) *= 1.1;
      const PredictedNoise w1 = oracle_prediction(m, S1, stein.P(S1));
      const double moved =
          std::max({std::abs(w1.chatter / want.chatter - 1), std::abs(w1.rms_att / want.rms_att - 1),
                    std::abs(w1.rms_est / want.rms_est - 1), got.has_position ? std::abs(w1.rms_pos / want.rms_pos - 1) : 0.0});
      if (moved > 1e-6) {
        ++mattering;
        EXPECT_GT(moved, 10 * kTol) << "channel " << i;
      }
    }
    // Every channel of these loops moves the prediction (the spacecraft's eta too, away from the identity).
    EXPECT_EQ(mattering, cs.channels);
  }
}

TEST(NoisePredictionOracle, MotionPredictionMatchesManySeeds) {
  // The spacecraft's 2 s turn from an initial error, 3 s, noise only, a different std on each
  // of the 4 quaternion channels: `predicted.motion`'s chatter against the seeds' mean of
  // chatter^2 (each run's is a mean over its 600 increments). N = 64 seeds: the tolerance is 4
  // standard errors of that mean (the seeds' spread / sqrt(N), computed here: 0.55% of chatter^2,
  // so 2.2%; a false failure has odds below 1e-4); the linear model's own error is O(sigma) = 1e-4
  // relative, and the prediction came within 0.4% (2.3536 against 2.3621). A 10% error in the
  // second channel's variance moves the predicted chatter^2 by 3.6% (break (b) above failed
  // here). 64 runs of 600 samples: about 1 CPU s.
  json j = test::spacecraft_scenario();
  j["sensor"] = {{"noise_std", {1.0e-4, 1.3e-4, 0.8e-4, 1.1e-4}}, {"seed", 1}};
  scenario::Scenario sc = test::scenario_from(j);
  scenario::Setup setup = scenario::build_setup(sc);
  const NoisePrediction pred = predict_noise(setup, {}, true);
  ASSERT_TRUE(pred.motion.has_value()) << pred.motion_error;
  const double predicted2 = pred.motion->chatter * pred.motion->chatter;
  constexpr int N = 64;
  double mean = 0, sq = 0;
  for (int seed = 1; seed <= N; ++seed) {
    sc.sensor.seed = static_cast<std::uint64_t>(seed);
    const auto r = scenario::simulate(sc);
    ASSERT_TRUE(r.ok()) << r.status;
    const double c2 = r.metrics.chatter * r.metrics.chatter;
    mean += c2 / N, sq += c2 * c2;
  }
  const double sd = std::sqrt((sq - N * mean * mean) / (N - 1)), se = sd / std::sqrt(double(N));
  EXPECT_NEAR(mean, predicted2, 4.0 * se) << "simulated chatter " << std::sqrt(mean) << ", predicted " << pred.motion->chatter;
  std::cout << "[ measured ] motion: simulated chatter^2 " << mean << " (standard error " << se / mean << " relative over " << N
            << " seeds), predicted " << predicted2 << "\n";
}

}  // namespace
}  // namespace ofc::stability
