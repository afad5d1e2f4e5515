// `ofc region`'s library: the initial state from zeta(0) (33) and the radius search.
//  1. set_initial_zeta is the inverse of the code's forward map zeta = [sigma_d; e_d; sigma_e;
//     e_e] (controllers::closed_loop_state through the observer's own init, as `check` computes
//     zeta(0)): for random zeta on the spacecraft and the arm, component by component;
//  2. on a linear closed loop (the translational loop of `rigid_bodies` with the attitude held)
//     every direction converges at any scale, so the radius is the configured bound; and since
//     the final error is then linear in the scale, the radius found under a finite tolerance is
//     tolerance / (final error at scale 1), within the stated resolution;
//  3. the radius is a scale at which a separate run converges, and the next scale up (x (1 +
//     resolution)) one where it does not; the same radii for 1 and 2 threads.
#include <gtest/gtest.h>

#include "stability/conditions.hpp"

#include <cmath>
#include <random>

#include "campaign/region.hpp"
#include "campaign/region_initial_state.hpp"
#include "controllers/lyapunov.hpp"
#include "controllers/output_feedback.hpp"
#include "io/scenario.hpp"
#include "support/scenarios.hpp"

namespace ofc::campaign {
namespace {

using nlohmann::json;

/// zeta (33) at t = 0 of a setup, by the forward map `check` uses (stability::initial_zeta).
std::vector<double> forward_zeta(simulation::Setup& setup) {
  const Vec z = stability::initial_zeta(setup);
  return {z.data(), z.data() + z.size()};
}

void expect_round_trip(const io::Scenario& sc, double scale, int count) {
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance nominal = simulation::build_instance(sc, p);
  const int K = 4 * p.plant->layout().p();
  const auto dirs = sphere_directions(K, count, 7);
  for (const auto& d : dirs) {
    std::vector<double> zeta(d);
    for (double& x : zeta) x *= scale;
    simulation::Instance in = nominal;
    const InitialStateError e = set_initial_zeta(p, in, zeta);
    ASSERT_TRUE(e.ok()) << e.reason;
    simulation::Setup st = simulation::make_setup(p, in);
    const std::vector<double> back = forward_zeta(st);
    ASSERT_EQ(back.size(), zeta.size());
    // The inverse kinematics solves the pose to 1e-10; every other step is exact algebra.
    for (int k = 0; k < K; ++k) EXPECT_NEAR(back[k], zeta[k], 1e-8) << "component " << k + 1;
  }
}

TEST(RegionInitialState, IsTheInverseOfTheForwardMapOnTheSpacecraft) {
  // Scale 0.8: attitude blocks of norm up to 0.8 (rotations up to 106 degrees), velocities up to 0.8.
  expect_round_trip(test::scenario_from(test::spacecraft_scenario()), 0.8, 20);
}

TEST(RegionInitialState, IsTheInverseOfTheForwardMapOnTheArm) {
  // The arm's pose through inverse kinematics from its rest joints; 5 cm / 0.05 rad scale.
  const io::Scenario sc = io::load_scenario(std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json");
  expect_round_trip(sc, 0.05, 5);
}

TEST(RegionInitialState, RefusesRotationsBeyondPiAndSaysWhy) {
  const io::Scenario sc = test::scenario_from(test::spacecraft_scenario());
  const simulation::Problem p = simulation::build_problem(sc);
  simulation::Instance in = simulation::build_instance(sc, p);
  std::vector<double> zeta(12, 0.0);
  zeta[3] = 0.8, zeta[4] = 0.7;  // |eps~_d| = 1.063
  const StateVec before = in.s0;
  const InitialStateError e = set_initial_zeta(p, in, zeta);
  EXPECT_NE(e.reason.find("|eps~_d|"), std::string::npos) << e.reason;
  EXPECT_EQ(in.s0, before);
  // attitude_scale_limit: the scale at which the larger attitude block reaches norm 1.
  std::vector<double> d(12, 0.0);
  d[3] = 0.6, d[9] = 0.8;  // e_d block norm 0.6, e_e block norm 0.8
  EXPECT_DOUBLE_EQ(attitude_scale_limit(p.plant->layout(), d), 1.25);
}

/// One free body with translation, attitude held (no rotation commanded), continuous time and
/// exact measurements: the translational closed loop is linear (M = m I, no Coriolis or gravity
/// on positions, A = I on the position part of (25)).
json linear_translation(double t_final) {
  json j = json::parse(R"({
    "name": "linear_translation",
    "system": { "type": "rigid_bodies", "translation": true, "bodies": [ { "inertia": [1.0, 0.63, 0.85], "mass": 2.0 } ] },
    "trajectory": { "duration": 1.0,
      "attitude": [ { "start": [1, 0, 0, 0], "axis": [0, 0, 1], "angle": 0.0 } ],
      "position": { "start": [0, 0, 0], "displacement": [1.0, 0.5, -0.3] } },
    "controller": { "type": "output_feedback",
      "Kp": { "position": 40, "attitude": 1600 }, "Kv": { "position": 20, "attitude": 35 },
      "Lambda_d": { "position": 1, "attitude": 0.01 },
      "Lp": { "position": 80, "attitude": 2400 }, "Lv": { "position": 40, "attitude": 120 },
      "Lambda_e": { "position": 2, "attitude": 0.01 } },
    "simulation": { "rtol": 1e-10, "atol": 1e-12, "log_period": 0.01 }
  })");
  j["simulation"]["t_final"] = t_final;
  return j;
}

/// Directions in the position components of the four blocks of zeta (p = 6: entries 0-2 of each).
std::vector<std::vector<double>> translational_directions(int count) {
  std::vector<std::vector<double>> out;
  for (const auto& d12 : sphere_directions(12, count, 3)) {
    std::vector<double> d(24, 0.0);
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k) d[6 * b + k] = d12[3 * b + k];
    out.push_back(d);
  }
  return out;
}

TEST(Region, LinearLoopConvergesToTheConfiguredBoundInEveryDirection) {
  const io::Scenario sc = test::scenario_from(linear_translation(12.0));
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance in = simulation::build_instance(sc, p);
  RegionOptions opt;
  opt.max_scale = 5.0;
  opt.tolerance = 1e-2;
  for (const auto& d : translational_directions(4)) {
    const RegionRadius r = radius_along(p, in, d, opt);
    EXPECT_EQ(r.radius, 5.0) << r.reason;
    EXPECT_TRUE(r.capped);
    EXPECT_EQ(r.reason, "max_scale");
  }
}

TEST(Region, LinearLoopRadiusIsToleranceOverTheUnitScaleError) {
  // Short runs (3 s): the final error is linear in the scale, e(s) = s e(1), and a tight
  // tolerance (1e-5) puts the answer inside the search interval.
  // The criterion e(s) < tol then holds exactly for s < tol / e(1), where e(1) is the largest of
  // final ||x~_d||, ||eps~_d|| (zero here) and ||e_e||, read from one separate run at scale 1.
  const io::Scenario sc = test::scenario_from(linear_translation(3.0));
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance nominal = simulation::build_instance(sc, p);
  RegionOptions opt;
  opt.tolerance = 1e-5;
  opt.resolution = 0.02;
  opt.min_scale = 1e-4;
  opt.max_scale = 10.0;
  for (const auto& d : translational_directions(3)) {
    simulation::Instance in = nominal;
    ASSERT_TRUE(set_initial_zeta(p, in, d).ok());
    const simulation::RunResult run = simulation::run(p, in);
    ASSERT_TRUE(run.ok());
    const auto& cols = run.columns;
    const std::size_t last = (run.row_count() - 1) * cols.size();
    double e_e = 0;
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k].rfind("ee_", 0) == 0) e_e += run.data[last + k] * run.data[last + k];
    const double e1 = std::max({run.metrics.final_pos, run.metrics.final_att, std::sqrt(e_e)});
    const double expected = opt.tolerance / e1;
    // The answer must lie inside the search interval, a decade from either end.
    ASSERT_GT(expected, 10 * opt.min_scale);
    ASSERT_LT(expected, 0.1 * opt.max_scale);
    const RegionRadius r = radius_along(p, nominal, d, opt);
    EXPECT_FALSE(r.capped) << r.reason;
    // radius = lo of the final bracket: lo <= expected < hi = lo (1 + resolution). Slack 1e-6:
    // the runs are linear in the scale only up to the integrator's error (atol 1e-12 against
    // final errors ~1e-5, i.e. ~1e-7 relative).
    EXPECT_LE(r.radius, expected * (1 + 1e-6));
    EXPECT_GT(r.radius * (1 + opt.resolution), expected * (1 - 1e-6));
    EXPECT_NE(r.reason.find(">= tolerance"), std::string::npos) << r.reason;
  }
}

/// The spacecraft of the paper, short run, exact sensor: cheap for the search tests.
io::Scenario short_spacecraft() {
  auto j = test::spacecraft_scenario();
  j.erase("sensor");
  j["simulation"]["t_final"] = 2.5;
  return test::scenario_from(j);
}

TEST(Region, RadiusConvergesInASeparateRunAndTheNextScaleDoesNot) {
  const io::Scenario sc = short_spacecraft();
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance nominal = simulation::build_instance(sc, p);
  RegionOptions opt;
  opt.resolution = 0.1;
  const auto dirs = sphere_directions(12, 3, 11);
  for (const auto& d : dirs) {
    const RegionRadius r = radius_along(p, nominal, d, opt);
    ASSERT_GT(r.radius, 0.0) << r.reason;
    // A separate run, judged here from its metrics and last row (not by converges_from).
    auto converges = [&](double s) {
      std::vector<double> zeta(d);
      for (double& x : zeta) x *= s;
      simulation::Instance in = nominal;
      if (!set_initial_zeta(p, in, zeta).ok()) return false;
      const simulation::RunResult run = simulation::run(p, in);
      if (!run.ok()) return false;
      const std::size_t last = (run.row_count() - 1) * run.columns.size();
      double e_e = 0;
      for (std::size_t k = 0; k < run.columns.size(); ++k)
        if (run.columns[k].rfind("ee_", 0) == 0) e_e += std::pow(run.data[last + k], 2);
      return run.metrics.final_att < opt.tolerance && std::sqrt(e_e) < opt.tolerance;
    };
    EXPECT_TRUE(converges(r.radius));
    if (!r.capped) {  // braces: gtest's EXPECT is an if-else (-Wdangling-else)
      EXPECT_FALSE(converges(r.radius * (1 + opt.resolution))) << r.reason;
    }
  }
}

TEST(Region, SameRadiiForAnyNumberOfThreads) {
  const io::Scenario sc = short_spacecraft();
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance in = simulation::build_instance(sc, p);
  RegionOptions opt;
  opt.resolution = 0.2;
  const auto dirs = sphere_directions(12, 4, 5);
  std::atomic<bool> stop{false};
  opt.jobs = 1;
  const auto one = radii_along(p, in, dirs, opt, stop);
  opt.jobs = 2;
  const auto two = radii_along(p, in, dirs, opt, stop);
  ASSERT_EQ(one.size(), dirs.size());
  ASSERT_EQ(two.size(), dirs.size());
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    EXPECT_EQ(one[k].radius, two[k].radius);
    EXPECT_EQ(one[k].reason, two[k].reason);
  }
}

TEST(Region, DirectionsAreSeededUnitVectorsSpreadOverTheSphere) {
  const auto a = sphere_directions(12, 2000, 42), b = sphere_directions(12, 2000, 42), c = sphere_directions(12, 2000, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Uniform on the sphere of R^K: E[d_k^2] = 1/K; the sample mean over 2000 has a standard
  // deviation sqrt(Var(d_k^2) / 2000) = sqrt(2 (K - 1) / (K^2 (K + 2)) / 2000) = 0.0025 for K = 12;
  // and E[d_k] = 0, sd 1/sqrt(12 * 2000) = 0.0065. Five standard deviations each.
  for (int k = 0; k < 12; ++k) {
    double m1 = 0, m2 = 0;
    for (const auto& d : a) m1 += d[k], m2 += d[k] * d[k];
    EXPECT_NEAR(m2 / 2000, 1.0 / 12, 5 * 0.0025);
    EXPECT_NEAR(m1 / 2000, 0.0, 5 * 0.0065);
  }
  for (const auto& d : a) {
    double n = 0;
    for (double x : d) n += x * x;
    EXPECT_NEAR(n, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace ofc::campaign
