// The numerical linearisation of the closed loop against linear models derived by hand.
#include "stability/linearisation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "support/hand_axis_model.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"

namespace ofc::stability {
namespace {

using Complex = std::complex<double>;

/// The paper's spacecraft with the exact model (the controller knows the inertia) and no sensor.
nlohmann::json exact_spacecraft(double period) {
  auto j = test::spacecraft_scenario();
  j.erase("controller_model");
  j.erase("sensor");
  j["sampling"]["period"] = period;
  return j;
}

Linearisation linearise_scenario(const nlohmann::json& j) {
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  return linearise(st);
}

/// Per principal axis of inertia m, about the rest motion with eps ~ theta/2, eps_dot = w~/2,
/// eta ~ 1 and e_de ~ e_d - e_e, the error dynamics (31)-(32) become linear:
///   2 e_d' = s_d - lambda_d (e_d - e_e),        2 e_e' = s_e - lambda_e e_e,
///   m s_d' = -k_v s_d - k_p e_d + k_v s_e,      m s_e' = -(l_v/2 - k_v) s_e - l_p e_e - k_v s_d.
/// (C(X, v) is quadratic in the velocities and drops out; A(eta~_e, eps~_e) ~ I/2 on attitudes.)
std::vector<Complex> hand_eigenvalues(double m, double kp, double kv, double ld, double lp, double lv, double le) {
  Eigen::Matrix4d A;
  A << -ld / 2, ld / 2, 0.5, 0, 0, -le / 2, 0, 0.5, -kp / m, 0, -kv / m, kv / m, 0, -lp / m, -kv / m, -(lv / 2 - kv) / m;
  const Eigen::Vector4cd ev = Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
  return {ev.data(), ev.data() + 4};
}

/// Greedy matching distance between two spectra of equal size.
double spectrum_distance(std::vector<Complex> a, std::vector<Complex> b) {
  double worst = 0;
  for (const Complex& x : a) {
    auto it = std::min_element(b.begin(), b.end(),
                               [&](const Complex& p, const Complex& q) { return std::abs(p - x) < std::abs(q - x); });
    worst = std::max(worst, std::abs(*it - x));
    b.erase(it);
  }
  return worst;
}

TEST(StabilityLinearisation, ContinuousSpectrumMatchesTheHandDerivedPerAxisModel) {
  // 12 chart coordinates (plant 3 + 3, observer z 3 + Q_e 3): the four eigenvalues per axis of
  // inertia {1, 0.63, 0.85}. Central differences with h = 1e-6 on gains of O(1e3): truncation
  // O(h^2) and round-off O(1e-16 * 1e3 / h) = 1e-7 per entry; the eigenvalues (largest |lambda|
  // about 80 1/s) agree to 1e-6 relative.
  const Linearisation lin = linearise_scenario(exact_spacecraft(0.0));
  ASSERT_EQ(lin.dimension, 12);
  EXPECT_FALSE(lin.sampled);
  EXPECT_LT(lin.residual, 1e-9);
  std::vector<Complex> expected;
  for (double m : {1.0, 0.63, 0.85}) {
    const auto ev = hand_eigenvalues(m, 1600, 35, 0.01, 2400, 120, 0.01);
    expected.insert(expected.end(), ev.begin(), ev.end());
  }
  double largest = 0;
  for (const Complex& z : expected) largest = std::max(largest, std::abs(z));
  EXPECT_LT(spectrum_distance(lin.eigenvalues, expected), 1e-6 * largest);
  double max_re = -1e300;
  for (const Complex& z : expected) max_re = std::max(max_re, z.real());
  EXPECT_NEAR(lin.max_real_part, max_re, 1e-6 * largest);
  // The chart leaves no neutral direction (a unit quaternion's norm would give eigenvalue 0).
  for (const Complex& z : lin.eigenvalues) EXPECT_GT(std::abs(z), 1.0);
}

TEST(StabilityLinearisation, PassivityWithTrueVelocityMatchesItsLinearModel) {
  // The same code path with another controller (state size 0): the law (37) with v^ = v and an
  // exact model gives M sigma' + K_v sigma + K_p e_d = 0 and 2 e_d' = sigma - lambda_d e_d per axis.
  auto j = exact_spacecraft(0.0);
  j["controller"] = {{"type", "passivity"}, {"velocity", "true"}, {"Kp", 1600}, {"Kv", 35}, {"Lambda_d", 0.01}};
  const Linearisation lin = linearise_scenario(j);
  ASSERT_EQ(lin.dimension, 6);
  std::vector<Complex> expected;
  for (double m : {1.0, 0.63, 0.85}) {
    Eigen::Matrix2d A;
    A << -0.005, 0.5, -1600 / m, -35 / m;
    const Eigen::Vector2cd ev = Eigen::EigenSolver<Eigen::Matrix2d>(A).eigenvalues();
    expected.push_back(ev(0));
    expected.push_back(ev(1));
  }
  EXPECT_LT(spectrum_distance(lin.eigenvalues, expected), 1e-6 * 60.0);
}

TEST(StabilityLinearisation, SampledMultipliersTendToTheExponentialOfTheContinuousRate) {
  // The one-sample map at T: the plant is integrated exactly (ZOH) and the observer by forward
  // Euler, whose multiplier 1 + lambda T + O(T^2) differs from exp(lambda T) by O((lambda T)^2).
  // So ln(spectral radius) / T -> max Re(lambda) with an error below |lambda_s|^2 T, lambda_s the
  // slowest eigenvalue (-7.79 +/- 15.8i here), and first order in T: dividing T by 10 divides it by ~10.
  const Linearisation cont = linearise_scenario(exact_spacecraft(0.0));
  const double lambda2 = std::norm(cont.eigenvalues.front());
  double previous_error = 0;
  for (double T : {1e-3, 1e-4}) {
    const Linearisation lin = linearise_scenario(exact_spacecraft(T));
    ASSERT_TRUE(lin.sampled);
    EXPECT_EQ(lin.period, T);
    ASSERT_EQ(lin.multipliers.size(), 12u);
    const double error = std::abs(std::log(lin.spectral_radius) / T - cont.max_real_part);
    EXPECT_LT(error, lambda2 * T) << "T = " << T;
    if (previous_error > 0) {
      EXPECT_NEAR(previous_error / error, 10.0, 2.0);
    }
    previous_error = error;
  }
}

TEST(StabilityLinearisation, HandSampledModelIsTheContinuousHandModelAsTGoesToZero) {
  // The derivation check of the sampled per-axis model below: its continuous-time counterpart
  // (same rows, without the sampling) has the spectrum of the (31)-(32) model above, which was
  // derived from the error equations instead of the control law. Both are 4x4 eigenproblems of
  // O(1e3) entries: 1e-9 relative.
  for (double m : {1.0, 0.63, 0.85}) {
    const test::AxisGains g{1600, 35, 0.01, 2400, 120, 0.01};
    const Eigen::Matrix4d A = test::hand_axis_continuous(m, m, g);
    const Eigen::Vector4cd ev = Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
    const auto expected = hand_eigenvalues(m, 1600, 35, 0.01, 2400, 120, 0.01);
    EXPECT_LT(spectrum_distance({ev.data(), ev.data() + 4}, expected), 1e-9 * 100.0) << "m = " << m;
  }
}

TEST(StabilityLinearisation, SampledMultipliersMatchTheHandDerivedPerAxisMap) {
  // The one-sample map of the code (finite differences of the SUNDIALS-integrated loop) against
  // the per-axis map built by hand (test::hand_axis_sampled: exact ZOH plant, forward-Euler
  // observer), for the exact model and for the paper's 40% inertia error (which keeps the axes
  // decoupled: the model inertia is 1.4 times the plant's on each principal axis), on both sides
  // of the stability boundary. Phi's entries carry the integrator's error divided by the
  // difference step (1e-12 / 1e-6 = 1e-6, LinearisationOptions); multipliers of a non-normal
  // matrix can amplify that, so 1e-5 on each multiplier, against radii that differ from 1 by
  // > 1e-3 where the sign of (radius - 1) is asserted below.
  for (const double factor : {1.0, 1.4}) {
    for (const double T : {0.005, 0.02, 0.025}) {
      SCOPED_TRACE("model/plant inertia " + std::to_string(factor) + ", T = " + std::to_string(T));
      auto j = exact_spacecraft(T);
      if (factor != 1.0) j["controller_model"] = test::spacecraft_scenario()["controller_model"];
      const Linearisation lin = linearise_scenario(j);
      ASSERT_EQ(lin.multipliers.size(), 12u);
      std::vector<Complex> expected;
      for (double m : {1.0, 0.63, 0.85}) {
        const Eigen::Vector4cd mu =
            Eigen::EigenSolver<Eigen::Matrix4d>(test::hand_axis_sampled(m, factor * m, {1600, 35, 0.01, 2400, 120, 0.01}, T))
                .eigenvalues();
        expected.insert(expected.end(), mu.data(), mu.data() + 4);
      }
      EXPECT_LT(spectrum_distance(lin.multipliers, expected), 1e-5);
      EXPECT_NEAR(lin.spectral_radius, test::hand_spectral_radius(factor, T), 1e-5);
    }
  }
}

TEST(StabilityLinearisation, PaperSpacecraftLosesStabilityWhereTheHandModelSays) {
  // The paper's configuration (40% inertia error in the controller's model): the period T* at
  // which the hand model's spectral radius crosses 1 is found by bisection here (to 1e-9 s); the
  // code's linearisation must be stable 5% below T* and unstable 5% above it (where the hand
  // radius differs from 1 by > 1e-3, see the check, far beyond the 1e-5 agreement above). The
  // paper's own T = 5 ms lies well inside. The residual at the equilibrium is round-off.
  // (Hand values: T* = 17.58 ms; radius 0.977 at 0.95 T*, 1.025 at 1.05 T*; with the exact model
  // T* = 20.40 ms, so the model error lowers the usable period.)
  const double T_star = test::critical_period(1.4);
  EXPECT_GT(T_star, 0.005);
  auto j = test::spacecraft_scenario();
  const Linearisation paper = linearise_scenario(j);
  EXPECT_LT(paper.residual, 1e-9);
  EXPECT_LT(paper.max_real_part, 0.0);
  EXPECT_LT(paper.spectral_radius, 1.0);
  for (const double f : {0.95, 1.05}) {
    const double T = f * T_star;
    const double hand = test::hand_spectral_radius(1.4, T);
    EXPECT_GT(std::abs(hand - 1.0), 1e-3) << "T = " << T;
    j["sampling"]["period"] = T;
    const Linearisation lin = linearise_scenario(j);
    if (f < 1) {
      EXPECT_LT(lin.spectral_radius, 1.0) << "T = " << T;
    } else {
      EXPECT_GT(lin.spectral_radius, 1.0) << "T = " << T;
    }
  }
}

/// A law that exists on samples only (the passivity law with a difference quotient) has no
/// continuous-time right-hand side: its equilibrium is the one-sample map's fixed point. With a
/// gravity model error (the Panda's link 4 30% heavier than the controller believes) the nominal
/// rest is not one: the arm sags until K_p e_d balances the error. At the point found the plant
/// itself must be in static equilibrium under the command held there, its state derivative zero:
/// a physical condition, not the Newton residual. Tolerance: the fixed point is accepted at
/// ||F(w*) - w*|| <= 1e-8 over T = 1 ms, i.e. accelerations up to ~1e-5 rad/s^2; 1e-4 is allowed,
/// against accelerations of order 1 rad/s^2 at the nominal rest. Seen failing with the Newton
/// steps taken out (w* left at the nominal rest): the accelerations are 0.66-3.0 rad/s^2 and the
/// offset 0.
TEST(StabilityLinearisation, DifferenceLawsEquilibriumIsTheStaticBalanceOfThePlantUnderModelError) {
  const std::string robot = test::source_file("configs/robots/panda.urdf");
  std::string urdf = test::read_text(robot);
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) at = urdf.find("<mass value=\"", at) + 1;  // link 4's mass
  at += std::string("mass value=\"").size();
  const std::size_t end = urdf.find('"', at);
  urdf.replace(at, end - at, std::to_string(std::stod(urdf.substr(at, end - at)) / 1.3));
  const std::filesystem::path believed =
      std::filesystem::temp_directory_path() / ("ofc_linearisation_panda_" + std::to_string(::getpid()) + ".urdf");
  test::write_text(believed.string(), urdf);
  nlohmann::json j = nlohmann::json::parse(test::read_text(test::source_file("configs/panda_joint_passivity_difference.json")));
  j["system"]["model"] = robot;
  j["controller_model"] = {{"model", believed.string()}};
  j.erase("sensor");
  scenario::Setup st = scenario::build_setup(test::scenario_from(j));
  InputSensitivity in;
  const Linearisation lin = linearise(st, {}, nullptr, &in);
  std::filesystem::remove(believed);
  EXPECT_FALSE(lin.continuous_form);
  EXPECT_TRUE(lin.eigenvalues.empty());
  EXPECT_LT(lin.spectral_radius, 1.0);
  const systems::MechanicalSystem& plant = *st.plant;
  const int ns = plant.state_size(), n = plant.layout().n;
  ASSERT_GE(static_cast<int>(lin.equilibrium.size()), ns);
  std::vector<double> s_dot(ns);
  plant.rhs(lin.t_eq, lin.equilibrium.data(), in.c_eq.data(), s_dot.data());
  for (int i = 0; i < ns; ++i) EXPECT_LT(std::abs(s_dot[i]), 1e-4) << "state " << i;
  // and it is not the nominal rest: the arm sags from the desired end pose.
  trajectory::DesiredState d;
  st.motion->evaluate(lin.t_eq, d);
  double offset = 0;
  for (int i = 0; i < n; ++i) offset = std::max(offset, std::abs(lin.equilibrium[i] - d.X_d.x(i)));
  EXPECT_GT(offset, 1e-4);
}

}  // namespace
}  // namespace ofc::stability
