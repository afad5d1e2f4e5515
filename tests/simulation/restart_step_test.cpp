// OdeIntegrator::restart_step and the restart path of a sampled-data loop: a linear plant under
// a zero-order-hold input, whose exact discretisation is closed form, integrated sample by
// sample through reset(t_k, y_k, restart_step()) as simulation::run does.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "simulation/ode_integrator.hpp"
#include "support/integrator_methods.hpp"

namespace ofc::simulation {
namespace {

// y0' = -a y0 + u0;  y1' = w y2,  y2' = -w y1 + u1, the input u held over each period.
constexpr double kA = 2.0, kW = 10.0, kT = 0.05;
struct Held {
  double u[2] = {0.0, 0.0};
  long calls = 0;
};
void zoh_plant(double, const double* y, double* yd, void* user) {
  auto* h = static_cast<Held*>(user);
  ++h->calls;
  yd[0] = -kA * y[0] + h->u[0];
  yd[1] = kW * y[2];
  yd[2] = -kW * y[1] + h->u[1];
}
// The sampled control law, the same for the integrated loop and the exact one.
void zoh_law(long k, const double* y, double* u) {
  u[0] = 1.0 - 0.5 * y[0];
  u[1] = -5.0 * y[2] + std::cos(0.3 * static_cast<double>(k));  // an exogenous part: jumps of varied size
}
// One period exactly: y0+ = e^{-aT} y0 + (1 - e^{-aT})/a u0; with c = cos wT, s = sin wT,
// (y1, y2)+ = [[c, s], [-s, c]] (y1, y2) + u1 ((1 - c)/w, s/w) (rotation plus the forced
// response towards the equilibrium (u1/w, 0)).
void zoh_exact(const double* y, const double* u, double* out) {
  const double e = std::exp(-kA * kT), c = std::cos(kW * kT), s = std::sin(kW * kT);
  out[0] = e * y[0] + (1.0 - e) / kA * u[0];
  out[1] = c * y[1] + s * y[2] + u[1] * (1.0 - c) / kW;
  out[2] = -s * y[1] + c * y[2] + u[1] * s / kW;
}

struct LoopResult {
  double error = 0.0;  // largest |y - y_exact| over every sample and entry
  double y_max = 0.0;  // largest |y_exact|
  long rhs = 0;
};

// K samples from y = (0, 0.3, 0); `hinted`: each reset is given restart_step() of the interval
// just finished (simulation::run's path), otherwise 0 (SUNDIALS estimates every first step).
LoopResult zoh_loop(const IntegratorOptions& o, bool hinted, int K = 60) {
  Held h;
  OdeIntegrator ode(3, zoh_plant, &h, o);
  std::array<double, 3> y{0.0, 0.3, 0.0}, ref = y, next{};
  LoopResult r;
  for (long k = 0; k < K; ++k) {
    zoh_law(k, ref.data(), h.u);
    zoh_exact(ref.data(), h.u, next.data());
    ref = next;
    zoh_law(k, y.data(), h.u);
    ode.reset(static_cast<double>(k) * kT, y.data(), hinted ? std::min(ode.restart_step(), kT) : 0.0);
    ode.advance_to(static_cast<double>(k + 1) * kT, y.data());
    for (int i = 0; i < 3; ++i) {
      r.error = std::max(r.error, std::abs(y[i] - ref[i]));
      r.y_max = std::max(r.y_max, std::abs(ref[i]));
    }
  }
  r.rhs = ode.stats().rhs_evals;
  return r;
}

TEST(RestartStep, ZeroOrderHoldLoopMatchesItsExactDiscretisation) {
  // The tolerance: each sample's local error stays within ~10 (rtol |y| + atol) (the error test
  // bounds the weighted RMS local error per step by 1, a few steps per sample), and the exact
  // closed loop contracts: y0 by e^{-aT} - 0.5 (1 - e^{-aT})/a = 0.86 per sample, the rotation
  // block [[c, s - 5 (1 - c)/w], [-s, c - 5 s/w]] has complex eigenvalues of modulus
  // sqrt(det) = 0.87, so errors add up to at most ~1/(1 - 0.87) ~ 8 samples' worth (a factor 2
  // more for the non-normal transient): 200 (rtol |y|max + atol) in all. SUNDIALS' default
  // rtol 1e-4 in place of ours would miss it by orders of magnitude.
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      const IntegratorOptions o{.method = c.method, .rtol = rtol, .atol = rtol * 1e-2};
      const LoopResult hinted = zoh_loop(o, true), estimated = zoh_loop(o, false);
      const double bound = 200.0 * (o.rtol * hinted.y_max + o.atol);
      EXPECT_LE(hinted.error, bound) << "rtol " << rtol;
      EXPECT_LE(estimated.error, bound) << "rtol " << rtol;
      // The hint replaces SUNDIALS' first-step estimate (CVODE's cvHin: two RHS calls per
      // restart): at the configs' rtol 1e-8 the hinted loop saves at least one RHS call per
      // sample. Not at every tolerance: at rtol 1e-10 CVODE Adams took 2625 RHS calls hinted
      // against 2559 estimated (its cost is the benchmarks' to show, not this test's). Seen
      // failing with restart_step() returning 0 for CVODE (the hint unused).
      if (rtol == 1e-8) {
        EXPECT_LE(hinted.rhs, estimated.rhs - 60);
      }
    }
  }
}

TEST(RestartStep, IsZeroWithoutAFinishedIntervalAndOwnedByEachIntegrator) {
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    const IntegratorOptions o{.method = c.method};
    Held h;
    OdeIntegrator ode(3, zoh_plant, &h, o);
    const double y0[3] = {0.0, 0.3, 0.0};
    EXPECT_EQ(ode.restart_step(), 0.0);  // nothing integrated yet
    ode.reset(0.0, y0);
    EXPECT_EQ(ode.restart_step(), 0.0);  // a reset leaves no finished interval
    double y[3];
    h.u[0] = 1.0;
    ode.advance_to(kT, y);
    const double hint = ode.restart_step();
    EXPECT_GT(hint, 0.0);
    EXPECT_LT(hint, kT);  // an order-1 step at rtol 1e-8 is well below the 50 ms period
    // A second integrator on the same problem does not see the first one's state: its run is
    // the first one's, bit for bit, whatever the first did since (no shared or global state).
    Held h2;
    OdeIntegrator other(3, zoh_plant, &h2, o);
    other.reset(0.0, y0);
    h2.u[0] = 1.0;
    double y2[3];
    other.advance_to(kT, y2);
    EXPECT_EQ(other.restart_step(), hint);
    EXPECT_TRUE(std::equal(y, y + 3, y2));
    // After a reset with the estimate (h0 = 0), the run is that of a fresh integrator, however
    // the used one got there (the hint is only ever passed explicitly).
    ode.reset(kT, y, hint);
    ode.advance_to(2 * kT, y);
    Held h3;
    OdeIntegrator fresh(3, zoh_plant, &h3, o);
    h3.u[0] = h.u[0];
    double a[3], b[3];
    ode.reset(0.5, y0);
    fresh.reset(0.5, y0);
    ode.advance_to(0.5 + kT, a);
    fresh.advance_to(0.5 + kT, b);
    EXPECT_TRUE(std::equal(a, a + 3, b));
  }
}

// y' = -1e5 (y - u): after a jump in u, y'' = 1e10 (u - y).
void fast_lag(double, const double* y, double* yd, void* user) {
  auto* h = static_cast<Held*>(user);
  ++h->calls;
  yd[0] = -1e5 * (y[0] - h->u[0]);
}

TEST(RestartStep, AGivenFirstStepCvodeCannotUseFallsBackToTheEstimate) {
  // From rest (y = u = 0: y'' = 0) the input jumps to 1: a first step of the whole period is
  // 1e5 times what the fixed-point corrector converges with and, at atol 1e-20, ~1e13 times
  // the order-1 step the error test accepts, more than CVODE's ten convergence failures (a
  // quarter each) and seven error-test failures (a tenth at least) can cut. advance_to then
  // integrates the interval again with SUNDIALS' estimate: the same numbers, to the last bit,
  // as a fresh integrator reset with h0 = 0. Seen failing (CV_ERR_FAILURE thrown) with the
  // fall-back removed from advance_to.
  for (Method m : {Method::cvode_adams, Method::cvode_bdf}) {
    const IntegratorOptions o{.method = m, .rtol = 1e-8, .atol = 1e-20};
    Held h1, h2;
    OdeIntegrator given(1, fast_lag, &h1, o), estimated(1, fast_lag, &h2, o);
    const double y0 = 0.0;
    double a = 0.0, b = 0.0;
    h1.u[0] = h2.u[0] = 1.0;
    given.reset(0.0, &y0, 0.01);
    estimated.reset(0.0, &y0);
    ASSERT_NO_THROW(given.advance_to(0.01, &a));
    estimated.advance_to(0.01, &b);
    EXPECT_EQ(a, b);
    EXPECT_NEAR(a, 1.0, 100.0 * o.rtol);  // exactly 1 - e^{-1000}; 100 rtol as in bound()
    // Every RHS call is counted, the failed attempt's included.
    EXPECT_EQ(given.stats().rhs_evals, h1.calls);
    EXPECT_GT(given.stats().rhs_evals, estimated.stats().rhs_evals);
  }
}

}  // namespace
}  // namespace ofc::simulation
