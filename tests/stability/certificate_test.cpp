// `ofc certify` (stability/certificate.hpp) checked from routes independent of its own sums:
//  - the attaining sign sequence fed to the full loop (simulation::run with an exact sensor and
//    the trace added to the measurement, as `simulate --measurement-error`) drives its
//    coordinate to at least 0.9 of the l1 bound;
//  - runs at rest with the real sensor (noise + quantiser, many seeds) never leave the bound;
//  - the ellipsoid's bound is never below the l1 bound, on every system type;
//  - the certified region is inside the empirical one (no run from its boundary leaves it) and,
//    for the spacecraft, at least as large as Theorem 1's Omega_rho.
// Deliberate breaks seen failing: the trace not added in closed_loop.cpp's measure() and the l1
// bound scaled by 0.97 (each fails AdversarialTraceReachesTheBound...), the ellipsoid's radius
// r = beta / (1 - gamma) halved (EllipsoidNeverBelowL1..., through its invariance check) (these
// three by the certify branch); on 2026-12-24, each compiled into a copy of the library: the map's
// B (the measurement error's Jacobian, the sampled hold's input matrix) halved (Adversarial...,
// RegionIsInside...), the remainder left out of the region's contraction test (RegionIsInside...:
// runs from the boundary of the too-large level leave it), the quantiser's q/2 left out of the
// error box (RunsAtRest...: the spacecraft's runs reach 1.43 of that bound). RunsAtRest does not see
// a box of q/4 + K sigma (the runs reach about 0.25 of the true bound: a worst case over the box is
// far above what noise does), nor did it have to: the closed form and the adversarial trace pin it.
#include "stability/certificate.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "io/scenario.hpp"
#include "scenario/assembly.hpp"
#include "sensors/sensor.hpp"
#include "stability/analysis.hpp"
#include "support/scenarios.hpp"

namespace ofc::stability {
namespace {

scenario::Scenario config(const std::string& name) { return io::load_scenario(OFC_SOURCE_DIR "/configs/" + name + ".json"); }

CertifyOptions linear_only() {
  CertifyOptions o;
  o.nonlinear = false;
  return o;
}

void expect_ellipsoid_not_below_l1(const Certificate& c, const std::string& what) {
  ASSERT_FALSE(c.bounds.empty()) << what;
  for (const auto& b : c.bounds) {
    EXPECT_GT(b.l1.bound, 0.0) << what << " " << coordinate_name(b);
    // The ellipsoid contains every state reachable from the fixed point, so its bound is at
    // least the attained partial sum; the l1 tail is below 1e-4 of it.
    EXPECT_GE(b.ellipsoid, b.l1.partial * (1 - 1e-9)) << what << " " << coordinate_name(b);
    EXPECT_GE(b.ellipsoid, b.l1.bound * (1 - 2e-4)) << what << " " << coordinate_name(b);
  }
}

/// The ellipsoid's invariance checked directly on the linear map: from points of its boundary
/// (principal axes and seeded random directions) with the box vertex that most increases
/// x'Px (w_i = wbar_i sign((B'PAx)_i)), x'Px <= 1 after one step.
void expect_linear_invariance(const Certificate& c, const std::string& what) {
  const Eigen::MatrixXd& P = c.ellipsoid.P;
  const int d = static_cast<int>(P.rows());
  const Eigen::MatrixXd Linv_t = Eigen::LLT<Eigen::MatrixXd>(P).matrixU().solve(Eigen::MatrixXd::Identity(d, d));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int p = 0; p < 2 * d + 40; ++p) {
    Eigen::VectorXd u(d);
    if (p < 2 * d) u = Eigen::VectorXd::Unit(d, p / 2) * (p % 2 ? -1.0 : 1.0);
    else {
      for (int i = 0; i < d; ++i) u(i) = normal(rng);
      u.normalize();
    }
    const Eigen::VectorXd x = Linv_t * u, Ax = c.model.A * x;
    const Eigen::VectorXd g = c.model.B.transpose() * P * Ax;
    Eigen::VectorXd w(g.size());
    for (int i = 0; i < g.size(); ++i) w(i) = g(i) < 0 ? -c.wbar(i) : c.wbar(i);
    const Eigen::VectorXd xn = Ax + c.model.B * w;
    EXPECT_LE(xn.dot(P * xn), 1 + 1e-9) << what << " direction " << p;
  }
}

TEST(Certificate, EllipsoidNeverBelowL1OnEverySystemTypeAndController) {
  for (const char* name : {"spacecraft_passivity_filter", "formation_two_spacecraft", "formation_two_spacecraft_passivity_filter",
                           "manipulator_output_feedback", "panda_joint_output_feedback", "panda_joint_passivity_difference",
                           "spacecraft_actuated"}) {
    const Certificate c = certify(config(name), linear_only());
    EXPECT_LT(c.model.spectral_radius, 1.0) << name;
    EXPECT_LT(c.model.residual, 1e-9) << name;
    expect_ellipsoid_not_below_l1(c, name);
    expect_linear_invariance(c, name);
  }
  // The actuator's delay is in the map: one command in flight (d = 2 ms < T = 5 ms), 3 more states.
  const Certificate d = certify(config("spacecraft_actuated"), linear_only());
  EXPECT_EQ(d.commands_in_flight, 1);
  EXPECT_EQ(d.model.A.rows(), 15);
}

/// Runs of the full one-sample map (the simulate code) from the fixed point with the real sensor:
/// the measurement error is quantise(y + n) - y, drawn by sensors::Sensor from `seeds` seeds.
/// Returns the largest |e_j - e_j*| / b_j seen.
double worst_ratio_at_rest(const scenario::Scenario& sc, const Certificate& c, int seeds, int samples) {
  scenario::Setup setup = scenario::build_setup(sc);
  OneSampleMap map(setup);
  std::vector<sensors::ChannelSpec> channels;
  for (int i = 0; i < setup.sensor->channel_count(); ++i) channels.push_back(setup.sensor->channel(i));
  const int nc = map.measurements();
  double worst = 0;
  for (int s = 1; s <= seeds; ++s) {
    sensors::Sensor sensor(channels, 1000 + s);
    std::vector<double> w = c.model.w, next;
    std::vector<double> y(nc), m(nc);
    for (int k = 0; k < samples; ++k) {
      sensor.measure(w.data(), y.data());
      for (int i = 0; i < nc; ++i) m[i] = y[i] - w[i];
      map.step(w, m.data(), next);
      w = next;
      const Eigen::VectorXd e = map.errors(w) - c.model.e;
      for (int j = 0; j < e.size(); ++j) worst = std::max(worst, std::abs(e(j)) / c.bounds[j].l1.bound);
    }
  }
  return worst;
}

TEST(Certificate, RunsAtRestOverManySeedsStayWithinTheBoundSpacecraftAndArm) {
  // The bound is a worst case over the box; noise at 4 sigma and a quantiser error of at most q/2
  // stay in it (a 4-sigma excursion has probability 6e-5 per sample and channel: over the 8000
  // channel-samples of the spacecraft's runs about one happens, and it moves the state by far less
  // than the margin seen).
  const scenario::Scenario sc = config("spacecraft_output_feedback");
  const Certificate c = certify(sc, linear_only());
  const double r = worst_ratio_at_rest(sc, c, 10, 200);
  EXPECT_LT(r, 1.0);
  EXPECT_GT(r, 0.05);  // the runs do move: the test is not vacuous
  const scenario::Scenario arm = config("manipulator_output_feedback");
  const Certificate ca = certify(arm, linear_only());
  const double ra = worst_ratio_at_rest(arm, ca, 2, 200);
  EXPECT_LT(ra, 1.0);
  EXPECT_GT(ra, 0.01);
}

TEST(Certificate, AdversarialTraceReachesTheBoundInTheFullLoopWithAnExactSensor) {
  const scenario::Scenario sc = config("spacecraft_output_feedback");
  const Certificate c = certify(sc, linear_only());
  const int j = c.worst;
  const Eigen::MatrixXd W = adversarial_sequence(c, j);
  // The trace from the first sample after the motion plus 60 samples of settling; the peak is
  // right after its last row. The same scenario without its sensor: the measurement is exact
  // plus the trace.
  const double T = c.period;
  const long first = static_cast<long>(std::ceil(c.rest_time / T)) + 60, peak = first + W.rows();
  nlohmann::json doc = test::spacecraft_scenario(peak * T);
  doc.erase("sensor");
  const scenario::Scenario exact = test::scenario_from(doc);
  simulation::MeasurementErrorTrace trace;
  trace.channels = static_cast<int>(W.cols());
  for (long k = 0; k < W.rows(); ++k) {
    trace.samples.push_back(first + k);
    for (int i = 0; i < W.cols(); ++i) trace.values.push_back(W(k, i));
  }
  scenario::Setup st = scenario::build_setup(exact);
  simulation::ClosedLoop loop = st.loop();
  loop.measurement_error = &trace;
  const simulation::RunResult r = simulation::run(loop, st.options);
  ASSERT_TRUE(r.ok()) << r.status;
  // The logged column of coordinate j: ed_(j+1) for x~_d, eps~_d (n = 0 here), ee_ after them.
  const int col = 1 + j;  // t, then ed_1..ed_p, then ee_1..ee_p
  const long row = peak;  // log_every = 1: row k is sample k
  const double e_peak = r.data[row * r.columns.size() + col] - c.model.e(j);
  const double e_before = r.data[first * r.columns.size() + col] - c.model.e(j);
  EXPECT_LT(std::abs(e_before), 0.02 * c.bounds[j].l1.bound);  // at rest when the trace starts
  EXPECT_GE(std::abs(e_peak), 0.9 * c.bounds[j].l1.bound);
  EXPECT_LE(std::abs(e_peak), c.bounds[j].l1.bound * 1.01);  // the linear bound, 1% for the nonlinear part
}

TEST(Certificate, RegionIsInsideTheEmpiricalOneAndAtLeastOmegaRho) {
  const scenario::Scenario sc = config("spacecraft_output_feedback");
  const Certificate c = certify(sc);
  ASSERT_TRUE(c.region && c.region->exists) << (c.region ? c.region->reason : "");
  ASSERT_TRUE(c.region_ellipsoid);
  const Analysis a = analyse(sc, {std::nullopt, false, false});
  ASSERT_TRUE(a.rho_max.exists);
  EXPECT_GE(c.region->radius, a.region.radius);
  // From points on the boundary {V = c} (principal axes and random directions), 400 samples of
  // the full map with box errors of random signs: V must never exceed c (invariance) and the
  // run must end inside {V <= mu / (1 - lambda)} enlarged by lambda^400 c.
  scenario::Setup setup = scenario::build_setup(sc);
  OneSampleMap map(setup);
  const Eigen::MatrixXd& P = c.region_ellipsoid->P;
  const int d = static_cast<int>(P.rows()), m = map.measurements();
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  const Eigen::MatrixXd Linv_t = llt.matrixU().solve(Eigen::MatrixXd::Identity(d, d));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const double level = c.region->level,
               final_level = c.region->mu / (1 - c.region->lambda) + std::pow(c.region->lambda, 400) * level;
  for (int p = 0; p < 2 * d + 8; ++p) {
    Eigen::VectorXd u(d);
    if (p < 2 * d) u = Eigen::VectorXd::Unit(d, p / 2) * (p % 2 ? -1.0 : 1.0);
    else {
      for (int i = 0; i < d; ++i) u(i) = normal(rng);
      u.normalize();
    }
    const Eigen::VectorXd x0 = std::sqrt(level) * (Linv_t * u);
    std::vector<double> w(c.model.w.size()), next;
    map.chart().retract(c.model.w.data(), x0, w.data());
    double V = 0;
    for (int k = 0; k < 400; ++k) {
      Eigen::VectorXd e(m);
      for (int i = 0; i < m; ++i) e(i) = (rng() & 1) ? c.wbar(i) : -c.wbar(i);
      map.step(w, e.data(), next);
      w = next;
      const Eigen::VectorXd x = map.chart().local(c.model.w.data(), w.data());
      V = x.dot(P * x);
      ASSERT_LE(V, level * (1 + 1e-9)) << "direction " << p << " sample " << k;
    }
    EXPECT_LE(V, final_level) << "direction " << p;
  }
}

}  // namespace
}  // namespace ofc::stability
