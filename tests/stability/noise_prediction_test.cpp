// The noise prediction (stability/noise_prediction.hpp): the Stein solver against a closed form
// and against a Monte Carlo simulation of the linear system itself, and the predicted chatter of
// the spacecraft's loop against the per-axis model derived by hand (tests/support/hand_axis_model.hpp)
// and against a long seeded `ofc simulate` run with noise only.
#include "stability/noise_prediction.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <sstream>

#include "support/hand_axis_model.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::stability {
namespace {

TEST(NoisePrediction, SteinMatchesTheClosedFormForADiagonalA) {
  // For A = diag(a), P = A P A^T + Q has the entries P_ij = Q_ij / (1 - a_i a_j). One multiplier
  // at 1 - 1e-5 (as slow as the loops' Lambda_d modes) needs ~20 doublings; round-off in the
  // squarings of a^(2^j) is ~2^j eps relative, so 1e-9 relative is a safe bound.
  const Eigen::Vector4d a(0.5, -0.9, 0.99999, 0.0);
  Eigen::MatrixXd B(4, 2);
  B << 1.0, 0.2, -0.3, 0.7, 0.05, 1.1, 0.4, -0.6;
  const Eigen::MatrixXd Q = B * Eigen::Vector2d(2.0, 0.5).asDiagonal() * B.transpose();
  const Eigen::MatrixXd P = solve_stein(a.asDiagonal().toDenseMatrix(), Q);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double expected = Q(i, j) / (1.0 - a(i) * a(j));
      EXPECT_NEAR(P(i, j), expected, 1e-9 * std::abs(expected) + 1e-15) << i << "," << j;
    }
}

TEST(NoisePrediction, SteinRefusesAnUnstableA) {
  EXPECT_THROW(solve_stein(Eigen::MatrixXd::Identity(2, 2) * 1.01, Eigen::MatrixXd::Identity(2, 2)), std::domain_error);
}

TEST(NoisePrediction, SteinMatchesAMonteCarloSimulationOfTheLinearSystem) {
  // A non-normal A (so A P A^T differs from A^T P A), spectral radius ~0.8; M independent chains
  // x_k+1 = A x_k + B m_k, m ~ N(0, diag(S)), run 200 steps from 0 (the transient A^200 ~ 1e-19
  // is negligible), and the covariance of their final states. Each sample covariance entry of M
  // independent Gaussian vectors has standard deviation sqrt((P_ii P_jj + P_ij^2) / M); 5 of them
  // bound all 6 distinct entries with a false-failure chance below 1e-5.
  Eigen::Matrix3d A;
  A << 0.5, 0.8, 0.0, 0.0, 0.6, 0.5, -0.2, 0.0, 0.7;
  ASSERT_LT(Eigen::EigenSolver<Eigen::Matrix3d>(A).eigenvalues().cwiseAbs().maxCoeff(), 0.9);
  Eigen::Matrix<double, 3, 2> B;
  B << 1.0, 0.0, 0.3, -0.5, 0.0, 0.8;
  const Eigen::Vector2d S(1.0, 0.25);
  const Eigen::MatrixXd P = solve_stein(A, B * S.asDiagonal() * B.transpose());

  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal;
  const int M = 40000;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int c = 0; c < M; ++c) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 200; ++k) x = A * x + B * Eigen::Vector2d(std::sqrt(S(0)) * normal(rng), std::sqrt(S(1)) * normal(rng));
    sum += x * x.transpose();
  }
  const Eigen::Matrix3d P_mc = sum / M;  // the mean is zero exactly, so no mean is subtracted
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(P_mc(i, j), P(i, j), 5.0 * std::sqrt((P(i, i) * P(j, j) + P(i, j) * P(i, j)) / M)) << i << "," << j;
}

// -- the spacecraft's loop --------------------------------------------------------------------

constexpr double kT = 0.005, kSigma = 1e-4;  // noise std per quaternion component

/// The paper's spacecraft, exact model, resting at the identity from t = 0 (no motion, no
/// initial error), sensor with Gaussian noise of std kSigma and no quantiser.
nlohmann::json resting_noisy_spacecraft(double t_final) {
  auto j = test::spacecraft_scenario();
  j.erase("controller_model");
  j["trajectory"]["attitude"][0]["angle"] = 0.0;
  j["initial"] = {{"attitude_error", {{0.0, 0.0, 0.0}}}};
  j["sampling"]["period"] = kT;
  j["sensor"] = {{"noise_std", kSigma}, {"seed", 7}};
  j["simulation"]["t_final"] = t_final;
  return j;
}

/// The prediction from the hand-derived per-axis model: measured theta = theta + 2 m (the
/// measured quaternion {1 + m_0, theta/2 + m} re-normalised; m_0 drops out to first order), which
/// enters only the controller's forms, so per axis x = [theta, w, theta_e, z]:
///   B = 2 [T^2/(2m) u_0; T/m u_0; T v_e,0; T z'_0],  C = u,  D = 2 u_0  (u_0: the theta coefficient),
/// and the axes are independent, so the squared chatter and rms add over the axes.
PredictedNoise hand_prediction() {
  const test::AxisGains g{1600, 35, 0.01, 2400, 120, 0.01};
  PredictedNoise p;
  double chatter2 = 0, att2 = 0, est2 = 0;
  for (double m : {1.0, 0.63, 0.85}) {
    const test::AxisForms f = test::hand_axis_forms(m, g);
    const Eigen::Matrix4d A = test::hand_axis_sampled(m, m, g, kT);
    const Eigen::Vector4d B = 2.0 * Eigen::Vector4d(kT * kT / (2 * m) * f.u(0), kT / m * f.u(0), kT * f.v_e(0), kT * f.z_dot(0));
    const Eigen::RowVector4d C = f.u;
    const double D = 2.0 * f.u(0), S = kSigma * kSigma;
    const Eigen::Matrix4d P = solve_stein(A, S * B * B.transpose());
    const Eigen::RowVector4d CA = C * (A - Eigen::Matrix4d::Identity());
    const double CBD = C.dot(B) - D;
    chatter2 += CA * P * CA.transpose() + CBD * S * CBD + D * S * D;
    const Eigen::RowVector4d e_d(-0.5, 0, 0, 0), e_e(-0.5, 0, 0.5, 0);
    att2 += e_d * P * e_d.transpose();
    est2 += e_e * P * e_e.transpose();
  }
  p.chatter = std::sqrt(chatter2), p.rms_att = std::sqrt(att2), p.rms_est = std::sqrt(est2);
  return p;
}

TEST(NoisePrediction, SpacecraftPredictionMatchesTheHandDerivedModel) {
  // The numerical sensitivities (central differences, h = 1e-6, on gains of O(1e3)) carry ~1e-7
  // relative error per entry; the prediction is a smooth function of them, with the slow
  // Lambda_d modes amplifying the rms (1 / (1 - rho^2) ~ 2e4 for rms, not for the chatter, where
  // A - I removes them): 1e-5 relative for the chatter, 1e-3 for the rms.
  scenario::Setup setup = scenario::build_setup(test::scenario_from(resting_noisy_spacecraft(1.0)));
  const NoisePrediction got = predict_noise(setup);
  const PredictedNoise hand = hand_prediction();
  EXPECT_FALSE(got.end.has_position);
  EXPECT_FALSE(got.levels_per_sample.has_value());  // no quantiser
  EXPECT_NEAR(got.end.chatter, hand.chatter, 1e-5 * hand.chatter);
  EXPECT_NEAR(got.end.rms_att, hand.rms_att, 1e-3 * hand.rms_att);
  EXPECT_NEAR(got.end.rms_est, hand.rms_est, 1e-3 * hand.rms_est);
}

class NoisePredictionCli : public test::CliTest {};

TEST_F(NoisePredictionCli, PredictedChatterMatchesALongSeededSimulation) {
  // 100 s at T = 5 ms: 20000 samples of ||u_k - u_k-1||^2 from the logged command (u = c for
  // the rigid body). Their mean estimates chatter^2; its standard error comes from 100 batch
  // means of 200 samples (1 s, far longer than the loop's fast correlation time of a few samples;
  // the slow Lambda_d modes hardly reach u - u_prev). The linear model's own error is
  // O(kSigma) = 1e-4 relative. Allowed: 4 standard errors, plus the first second discarded
  // (the covariance's fast transient from the exact start).
  const std::string scenario = write_scenario(resting_noisy_spacecraft(101.0));
  const std::string csv = path("run.csv");
  const auto p = test::run_ofc("simulate " + scenario + " --csv " + csv + " -q");
  ASSERT_EQ(p.status, 0) << p.output;
  std::istringstream in(test::read_text(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  const auto col = [&](const std::string& n) {
    return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const int u1 = col("u_1");
  ASSERT_LT(u1 + 2, static_cast<int>(names.size()));
  std::vector<double> d2;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();  // read only once `have` is set
  bool have = false;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::vector<double> v;
    for (std::string c; std::getline(r, c, ',');) v.push_back(std::stod(c));
    const Eigen::Vector3d u(v[u1], v[u1 + 1], v[u1 + 2]);
    if (have && v[0] > 1.0) d2.push_back((u - prev).squaredNorm());
    prev = u, have = true;
  }
  ASSERT_EQ(d2.size(), 20000u);
  const int batches = 100, size = 200;
  double mean = 0, var = 0;
  std::vector<double> b(batches, 0.0);
  for (int i = 0; i < batches; ++i) {
    for (int k = 0; k < size; ++k) b[i] += d2[i * size + k] / size;
    mean += b[i] / batches;
  }
  for (double x : b) var += (x - mean) * (x - mean) / (batches - 1);
  const double stderr_mean = std::sqrt(var / batches);

  scenario::Setup setup = scenario::build_setup(test::scenario_from(resting_noisy_spacecraft(1.0)));
  const double predicted = predict_noise(setup).end.chatter;
  const double hand = hand_prediction().chatter;
  EXPECT_NEAR(mean, predicted * predicted, 4.0 * stderr_mean)
      << "simulated chatter " << std::sqrt(mean) << ", predicted " << predicted;
  EXPECT_NEAR(mean, hand * hand, 4.0 * stderr_mean) << "simulated chatter " << std::sqrt(mean) << ", hand model " << hand;
  std::cout << "[ measured ] simulated chatter " << std::sqrt(mean) << " (relative standard error of chatter^2 "
            << stderr_mean / mean << "), predicted " << predicted << ", hand model " << hand << "\n";
}

TEST_F(NoisePredictionCli, CheckJsonWritesThePredictionOfTheHandModel) {
  // `check --json` writes `predicted` (docs/cli.md): the chatter and rms of the hand-derived model
  // (tolerances as in SpacecraftPredictionMatchesTheHandDerivedModel), no position key for the
  // attitude-only body, and levels_per_sample null without a quantiser; with a quantiser it is
  // the hand count: the spacecraft's quintic rotation by 0.3 rad about e1 (only eps_1 and eta
  // move), eps_1 = sin(angle/2) goes 0 -> sin(0.15) monotonically and eta = cos(angle/2) 1 -> cos(0.15),
  // so the levels crossed per sample, averaged over the 4 channels and the K = duration / T
  // samples, are (sin 0.15 + 1 - cos 0.15) / q / (4 K), q = 2 / 2^12.
  const std::string plain = write_scenario(resting_noisy_spacecraft(1.0), "plain.json");
  ASSERT_LE(test::run_ofc("check " + plain + " --json " + path("plain_check.json")).status,
            1);  // 1: (B11)-(B14) fail, still reported
  const auto j = read_json("plain_check.json");
  ASSERT_TRUE(j.contains("predicted")) << j.dump(2);
  const PredictedNoise hand = hand_prediction();
  EXPECT_NEAR(j["predicted"]["end"]["chatter"].get<double>(), hand.chatter, 1e-5 * hand.chatter);
  EXPECT_NEAR(j["predicted"]["end"]["rms_att"].get<double>(), hand.rms_att, 1e-3 * hand.rms_att);
  EXPECT_NEAR(j["predicted"]["end"]["rms_est"].get<double>(), hand.rms_est, 1e-3 * hand.rms_est);
  EXPECT_FALSE(j["predicted"]["end"].contains("rms_pos"));
  EXPECT_TRUE(j["predicted"]["levels_per_sample"].is_null());

  auto q = resting_noisy_spacecraft(1.0);
  q["trajectory"]["attitude"][0]["axis"] = {1, 0, 0};
  q["trajectory"]["attitude"][0]["angle"] = 0.3;
  q["sensor"]["bits"] = 12;
  const std::string quantised = write_scenario(q, "quantised.json");
  ASSERT_LE(test::run_ofc("check " + quantised + " --json " + path("q_check.json")).status, 1);
  const double K = 2.0 / kT, step = 2.0 / 4096.0;
  const double expected = (std::sin(0.15) + 1.0 - std::cos(0.15)) / step / (4.0 * K);
  // The count is exact for monotone channels sampled at the K + 1 instants (1e-9 relative: the
  // inverse kinematics of a free body is the motion's own quaternion).
  EXPECT_NEAR(read_json("q_check.json")["predicted"]["levels_per_sample"].get<double>(), expected, 1e-9 * expected);
}

TEST_F(NoisePredictionCli, PredictionAlongTheRunMatchesTheMetricsOverSeeds) {
  // The spacecraft turning by 30 deg in 2 s from an initial error, noise only (std 1e-4 per
  // quaternion component), 3 s: the time-varying prediction (`predicted.motion`) against the
  // metrics of `ofc simulate` over 8 seeds. chatter^2 is a mean of 600 squared increments per run;
  // its standard error over seeds is the spread of the 8 runs' chatter^2 / sqrt(8), and 4 of them
  // bound the mean. rms_att is dominated by the deterministic transient from the initial error
  // (noise adds ~1e-4 relative in quadrature), which the prediction carries in its nominal run:
  // 1% covers the trapezoid-free sampled mean (both average the same logged instants) and the noise.
  auto j = test::spacecraft_scenario();
  j["sensor"] = {{"noise_std", kSigma}, {"seed", 1}};
  const std::string check = write_scenario(j, "check.json");
  ASSERT_LE(test::run_ofc("check " + check + " --json " + path("check_out.json")).status, 1);
  const auto predicted = read_json("check_out.json")["predicted"];
  ASSERT_TRUE(predicted.contains("motion")) << predicted.dump(2);
  const double chatter = predicted["motion"]["chatter"].get<double>(), rms_att = predicted["motion"]["rms_att"].get<double>();
  std::vector<double> c2;
  double att = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    j["sensor"]["seed"] = seed;
    const std::string sc = write_scenario(j, "run.json");
    ASSERT_EQ(test::run_ofc("simulate " + sc + " --csv " + path("run.csv") + " --metrics " + path("m.json") + " -q").status, 0);
    const auto m = read_json("m.json");
    c2.push_back(std::pow(m["chatter"].get<double>(), 2));
    att += m["rms_att"].get<double>() / 8;
  }
  double mean = 0, var = 0;
  for (double x : c2) mean += x / 8;
  for (double x : c2) var += (x - mean) * (x - mean) / 7;
  EXPECT_NEAR(mean, chatter * chatter, 4.0 * std::sqrt(var / 8)) << "simulated " << std::sqrt(mean) << ", predicted " << chatter;
  EXPECT_NEAR(att, rms_att, 0.01 * att);
  std::cout << "[ measured ] along the run: simulated chatter " << std::sqrt(mean) << " (standard error of chatter^2 over seeds "
            << std::sqrt(var / 8) / mean << " relative), predicted " << chatter << "; rms_att simulated " << att << ", predicted "
            << rms_att << "\n";
}

}  // namespace
}  // namespace ofc::stability
