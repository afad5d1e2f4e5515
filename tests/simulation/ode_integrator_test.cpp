#include "simulation/ode_integrator.hpp"
#include "support/integrator_methods.hpp"

#include <arkode/arkode_butcher_erk.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <typeinfo>

namespace ofc::simulation {
namespace {

// The user data of every RHS below: counts calls, records the latest t evaluated, holds an input.
struct Probe {
  long calls = 0;
  double t_max = -std::numeric_limits<double>::infinity();
  double u = 0.0;
  void hit(double t) {
    ++calls;
    t_max = std::max(t_max, t);
  }
};

// Damped oscillator x'' + 0.4 x' + 4 x = 0, i.e. y' = A y with A = [[0, 1], [-4, -0.4]].
void oscillator(double t, const double* y, double* yd, void* user) {
  static_cast<Probe*>(user)->hit(t);
  yd[0] = y[1];
  yd[1] = -4.0 * y[0] - 0.4 * y[1];
}
constexpr double kY0[2] = {1.0, 0.0};

// Closed form from y(0) = (1, 0): with a = 0.2 and w = sqrt(4 - a^2),
// x = e^{-at} (cos wt + (a/w) sin wt), x' = -(4/w) e^{-at} sin wt.
std::array<double, 2> exact(double t) {
  const double a = 0.2, w = std::sqrt(4.0 - a * a), e = std::exp(-a * t);
  return {e * (std::cos(w * t) + a / w * std::sin(w * t)), -4.0 / w * e * std::sin(w * t)};
}

void held_input(double t, const double* y, double* yd, void* user) {  // y' = -y + u, u held
  static_cast<Probe*>(user)->hit(t);
  yd[0] = -y[0] + static_cast<Probe*>(user)->u;
}
void riccati(double, const double* y, double* yd, void*) { yd[0] = y[0] * y[0]; }  // y = 1/(1-t)
void nan_after_one(double t, const double* y, double* yd, void*) {
  yd[0] = t < 1.0 ? -y[0] : std::numeric_limits<double>::quiet_NaN();
}
void throws_boom(double t, const double* y, double* yd, void* user) {
  if (t > 0.3) {
    ++static_cast<Probe*>(user)->calls;  // counts the throwing calls only
    throw std::runtime_error("boom");
  }
  yd[0] = -y[0];
}

double max_error(const std::array<double, 2>& y, const std::array<double, 2>& ref) {
  return std::max(std::abs(y[0] - ref[0]), std::abs(y[1] - ref[1]));
}

// Starts the oscillator at (t0, y0) and returns y(t_end).
std::array<double, 2> solve(OdeIntegrator& ode, double t_end, double t0 = 0.0, const double* y0 = kY0) {
  std::array<double, 2> y{};
  ode.reset(t0, y0);
  ode.advance_to(t_end, y.data());
  return y;
}

// Global error bound. Each step keeps its local error below rtol |y| + atol (weighted RMS); the
// oscillator is damped, so errors are not amplified (|e^{At}| <= ~1.2), and they add up over a
// few hundred steps of which the conservative estimators keep the actual sum far smaller
// (measured: <= 7 rtol). 100 (rtol |y|max + atol) with |y|max = 2 holds with a 30x margin, yet a
// solver left at SUNDIALS' default rtol 1e-4 would miss it by orders of magnitude.
double bound(const IntegratorOptions& o) { return 100.0 * (o.rtol * 2.0 + o.atol); }

TEST(OdeIntegrator, MatchesTheDampedOscillatorClosedForm) {
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    auto error = [&c](double rtol, double atol) {
      const IntegratorOptions o{.method = c.method, .rtol = rtol, .atol = atol};
      Probe p;
      OdeIntegrator ode(2, oscillator, &p, o);
      const double err = max_error(solve(ode, 5.0), exact(5.0));
      EXPECT_LE(err, bound(o)) << "rtol " << rtol;
      return err;
    };
    EXPECT_LT(error(1e-8, 1e-10), error(1e-5, 1e-7)) << "a tighter tolerance must give a smaller error";
  }
}

TEST(OdeIntegrator, SplittingAnAdvanceAgreesAndStopsExactly) {
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    const IntegratorOptions o{.method = c.method};
    Probe p1, p2;
    OdeIntegrator one(2, oscillator, &p1, o), two(2, oscillator, &p2, o);
    const auto a = solve(one, 1.0), half = solve(two, 0.5);
    std::array<double, 2> b{};
    // The stop time is honoured: f is never evaluated past t_stop (without it, CVODE steps
    // beyond tout and interpolates back).
    EXPECT_LE(p2.t_max, 0.5);
    EXPECT_EQ(two.time(), 0.5);
    EXPECT_LE(max_error(half, exact(0.5)), bound(o));
    two.advance_to(1.0, b.data());
    EXPECT_LE(std::max(p1.t_max, p2.t_max), 1.0);
    // Both runs are within bound of the same exact value, hence within 2 bound of each other.
    EXPECT_LE(max_error(a, b), 2.0 * bound(o));
    EXPECT_LE(max_error(b, exact(1.0)), bound(o));
  }
}

TEST(OdeIntegrator, ResetRestartsExactlyLikeAFreshIntegrator) {
  const double y1[2] = {-0.3, 0.7};
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    Probe p1, p2;
    OdeIntegrator used(2, oscillator, &p1, {.method = c.method}), fresh(2, oscillator, &p2, {.method = c.method});
    solve(used, 3.0);
    // CVODE: a full re-initialisation (CVodeReInit) keeps no step-size or order history. ERK:
    // reset is ERKStepReset, which skips ERKStepReInit's table set-up; in SUNDIALS 6.4 it
    // restarts the step controller too (as ReInit does), so the arithmetic after it is the same
    // operation for operation: equal to the last bit, with an estimated and with a given first
    // step. (Should a later SUNDIALS keep controller history across ERKStepReset, relax the ERK
    // case to agreement within bound(): the header documents the same.)
    EXPECT_EQ(solve(used, 2.5, 1.0, y1), solve(fresh, 2.5, 1.0, y1));
    Probe p3;
    OdeIntegrator fresh2(2, oscillator, &p3, {.method = c.method});
    std::array<double, 2> a{}, b{};
    used.reset(2.5, y1, 0.01);
    fresh2.reset(2.5, y1, 0.01);
    used.advance_to(4.0, a.data());
    fresh2.advance_to(4.0, b.data());
    EXPECT_EQ(a, b);
    EXPECT_EQ(used.next_step(), fresh2.next_step());
  }
}

TEST(OdeIntegrator, ZeroOrderHoldLoopWithResetsMatchesTheExactSolution) {
  // y' = -y + u_k on [kT, (k+1)T): y_{k+1} = u_k + (y_k - u_k) e^{-T}, exactly. The map
  // contracts by e^{-T} per sample, so per-segment errors (<~ 10 rtol) do not accumulate.
  const double T = 0.1;
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    const IntegratorOptions o{.method = c.method};
    Probe p;
    OdeIntegrator ode(1, held_input, &p, o);
    double y = 1.0, ref = 1.0;
    for (int k = 0; k < 50; ++k) {
      p.u = (k % 2 == 0) ? 1.0 : -0.5;
      ode.reset(k * T, &y);
      ode.advance_to((k + 1) * T, &y);
      ref = p.u + (ref - p.u) * std::exp(-T);
      ASSERT_LE(p.t_max, (k + 1) * T) << "f evaluated past the input jump";
    }
    EXPECT_NEAR(y, ref, 100.0 * (o.rtol + o.atol));
    EXPECT_EQ(ode.stats().reinits, 50);
  }
}

TEST(OdeIntegrator, StatsAccumulateAcrossResetsAndMovesAndCountEveryRhsCall) {
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    Probe p;
    OdeIntegrator first(2, oscillator, &p, {.method = c.method});
    EXPECT_EQ(first.stats().steps, 0);
    OdeIntegrator ode = std::move(first);  // moving keeps the SUNDIALS objects and the counters
    IntegratorStats prev = ode.stats();
    std::array<double, 2> y{};
    for (int r = 0; r < 3; ++r) {
      ode.reset(0.0, kY0);
      EXPECT_EQ(ode.stats().reinits, r + 1);
      for (double t : {0.4, 0.8, 1.2}) {
        ode.advance_to(t, y.data());
        const IntegratorStats s = ode.stats();
        EXPECT_GT(s.steps, prev.steps);
        EXPECT_GE(s.rhs_evals - prev.rhs_evals, s.steps - prev.steps);  // >= 1 evaluation per step
        // SUNDIALS' counters (for BDF with the Jacobian's difference quotients) account for
        // every call the RHS saw, across re-initialisations.
        EXPECT_EQ(s.rhs_evals, p.calls);
        EXPECT_EQ(s.failures, 0);
        prev = s;
      }
    }
    EXPECT_LE(max_error(y, exact(1.2)), bound({}));
  }
}

TEST(OdeIntegrator, HigherErkOrderNeedsFewerRhsEvaluations) {
  // For order q the step size scales as tol^{1/(q+1)}: at rtol 1e-6 the order-2 Heun-Euler pair
  // needs ~(1e6)^{1/3} = 100 steps per unit of error scale against ~(1e6)^{1/5} = 16 for order 4,
  // a ratio its 2 stages (against 5) cannot make up. Measured: ~2450 against ~260 per unit time.
  auto evals_over_10 = [](int q) {  // both over the same 10 time units: totals compare per unit time
    const IntegratorOptions o{.method = Method::arkode_erk, .erk_order = q, .rtol = 1e-6, .atol = 1e-9};
    Probe p;
    OdeIntegrator ode(2, oscillator, &p, o);
    EXPECT_LE(max_error(solve(ode, 10.0), exact(10.0)), bound(o)) << "order " << q;
    return ode.stats().rhs_evals;
  };
  const long order2 = evals_over_10(2), order4 = evals_over_10(4);
  EXPECT_LT(order4, order2) << "order 4: " << order4 << ", order 2: " << order2;
}

// Every named ARKODE table with an embedding is tolerance proportional: at rtol 1e-8 its error is
// below that at rtol 1e-5 by orders of magnitude, and within 1e4 (2 rtol + atol). The bound is
// looser than bound() above: tables whose embedding is of order 2 (ARK324L2SA, 1.3e3 tol measured)
// exceed 100 tol on this 10-unit run. The name
// selects that table: at rtol 1e-6 the order-2 Heun-Euler pair needs many more RHS calls than the
// order-5 Dormand-Prince pair (as in the test above), and the order-4 default gives another count.
TEST(OdeIntegrator, NamedErkTablesAreToleranceProportionalAndAreTheOnesUsed) {
  struct Run {
    double error;
    long rhs;
  };
  auto run = [](const std::string& table, double rtol) {
    const IntegratorOptions o{.method = Method::arkode_erk, .erk_table = table, .rtol = rtol, .atol = rtol * 1e-2};
    Probe p;
    OdeIntegrator ode(2, oscillator, &p, o);
    return Run{max_error(solve(ode, 10.0), exact(10.0)), ode.stats().rhs_evals};
  };
  for (const std::string& name : erk_table_names()) {
    if (name == "ARKODE_KNOTH_WOLKE_3_3") continue;  // no embedding: rejected below
    // Measured with SUNDIALS 6.4: its error does not fall with rtol here (3.9e-5 at 1e-8 against
    // 1.2e-5 at 1e-5); accepted as ARKODE ships it, not recommended (docs/arm_speed.md).
    if (name == "ARKODE_SAYFY_ABURUB_6_3_4") continue;
    SCOPED_TRACE(name);
    const Run tight = run(name, 1e-8), loose = run(name, 1e-5);
    EXPECT_LE(tight.error, 1e4 * (2.0 * 1e-8 + 1e-10));
    EXPECT_LT(tight.error, 1e-2 * loose.error);
  }
  const long heun = run("ARKODE_HEUN_EULER_2_1_2", 1e-6).rhs, dp = run("ARKODE_DORMAND_PRINCE_7_4_5", 1e-6).rhs;
  EXPECT_GT(heun, 3 * dp) << "Heun-Euler " << heun << ", Dormand-Prince " << dp;
  EXPECT_NE(dp, run("", 1e-6).rhs);  // "" = the order-4 default (Zonneveld)
  Probe p;
  for (const char* bad : {"ARKODE_RK4", "ARKODE_KNOTH_WOLKE_3_3"})
    EXPECT_THROW(OdeIntegrator(2, oscillator, &p, {.method = Method::arkode_erk, .erk_table = bad}), std::invalid_argument)
        << bad;
  // The list is ARKODE_ERKTableID in order (the integrator maps a name to its position).
  EXPECT_EQ(erk_table_names().size(), static_cast<std::size_t>(ARKODE_MAX_ERK_NUM - ARKODE_MIN_ERK_NUM + 1));
}

TEST(OdeIntegrator, RethrowsTheRhsExceptionUnchanged) {
  const double y0 = 1.0;
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    Probe p;
    OdeIntegrator ode(1, throws_boom, &p, {.method = c.method});
    ode.reset(0.0, &y0);
    double y = 0.0;
    try {
      ode.advance_to(1.0, &y);
      ADD_FAILURE() << "no exception";
    } catch (const std::exception& e) {
      EXPECT_EQ(typeid(e), typeid(std::runtime_error));  // not wrapped in an IntegrationError
      EXPECT_STREQ(e.what(), "boom");
    }
    // The first throw ends the advance: the RHS is not called again (CVODE's fixed-point
    // iteration would otherwise retry ever smaller steps up to t = 0.3).
    EXPECT_EQ(p.calls, 1);
    EXPECT_EQ(ode.stats().failures, 1);
    EXPECT_THROW(ode.advance_to(1.0, &y), std::logic_error);  // a failure requires a reset
    ode.reset(0.0, &y0);
    ode.advance_to(0.3, &y);
    EXPECT_NEAR(y, std::exp(-0.3), 1e-6);
  }
}

TEST(OdeIntegrator, BlowUpAndNanBecomeIntegrationErrorsNearTheSingularity) {
  // y' = y^2 from y(0) = 1 is 1/(1-t), which does not exist past t = 1; a NaN from t = 1 on is
  // the same situation for the error test. The steps shrink geometrically towards 1, so the time
  // reached when SUNDIALS gives up is very close to 1 (an explicit RK step may land just past the
  // pole, hence two-sided). max_steps = 20000 only shortens the final creep (500000 takes seconds).
  const double y0 = 1.0;
  for (const test::MethodCase& c : test::kMethodCases) {
    for (RhsFn f : {riccati, nan_after_one}) {
      SCOPED_TRACE(std::string(c.name) + (f == riccati ? " riccati" : " nan"));
      OdeIntegrator ode(1, f, nullptr, {.method = c.method, .max_steps = 20000});
      ode.reset(0.0, &y0);
      double y = 0.0;
      testing::internal::CaptureStderr();
      try {
        ode.advance_to(2.0, &y);
        ADD_FAILURE() << "no exception";
      } catch (const IntegrationError& e) {
        EXPECT_LT(e.flag(), 0);
        EXPECT_EQ(e.flag_name().rfind(c.method == Method::arkode_erk ? "ARK_" : "CV_", 0), 0u) << e.flag_name();
        EXPECT_NE(std::string(e.what()).find(e.flag_name()), std::string::npos);
        EXPECT_FALSE(e.solver_message().empty());
        EXPECT_NEAR(e.t(), 1.0, 1e-2);
      }
      EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "SUNDIALS printed to stderr";
      EXPECT_EQ(ode.stats().failures, 1);
    }
  }
}

TEST(OdeIntegrator, HonoursMaxStepsAndMaxStep) {
  for (const test::MethodCase& c : test::kMethodCases) {
    SCOPED_TRACE(c.name);
    Probe p;
    // 100 time units at rtol 1e-8 take well over SUNDIALS' default of 500 steps (measured
    // 1300-5900): the limit in force must be ours, 500000.
    OdeIntegrator ok(2, oscillator, &p, {.method = c.method});
    solve(ok, 100.0);
    EXPECT_GT(ok.stats().steps, 500);
    OdeIntegrator capped(2, oscillator, &p, {.method = c.method, .max_steps = 50});
    EXPECT_THROW(solve(capped, 100.0), IntegrationError);
    EXPECT_EQ(capped.stats().steps, 50);  // *_TOO_MUCH_WORK after exactly max_steps steps
    OdeIntegrator fine(2, oscillator, &p, {.method = c.method, .rtol = 1e-4, .atol = 1e-6, .max_step = 0.01});
    solve(fine, 1.0);
    EXPECT_GE(fine.stats().steps, 100);  // 1 time unit in steps of at most 0.01
  }
}

TEST(OdeIntegrator, RejectsInvalidConfigurations) {
  Probe p;
  auto erk = [](int q) { return IntegratorOptions{.method = Method::arkode_erk, .erk_order = q}; };
  for (int q : {-1, 0, 1, 7, 9}) EXPECT_THROW(OdeIntegrator(2, oscillator, &p, erk(q)), std::invalid_argument) << q;
  for (int q : {2, 3, 4, 5, 6, 8}) EXPECT_NO_THROW(OdeIntegrator(2, oscillator, &p, erk(q))) << q;
  EXPECT_THROW(OdeIntegrator(0, oscillator, &p, {.method = Method::cvode_adams}), std::invalid_argument);
  EXPECT_THROW(OdeIntegrator(2, nullptr, &p, {.method = Method::cvode_adams}), std::invalid_argument);
  const IntegratorOptions negative_rtol{.method = Method::cvode_bdf, .rtol = -1.0};
  EXPECT_THROW(OdeIntegrator(2, oscillator, &p, negative_rtol), std::invalid_argument);
  OdeIntegrator ode(2, oscillator, &p, {.method = Method::cvode_adams});
  double y[2];
  EXPECT_THROW(ode.advance_to(1.0, y), std::logic_error);  // never initialised
  ode.reset(1.0, kY0);
  EXPECT_THROW(ode.advance_to(0.5, y), std::invalid_argument);  // backwards
}

}  // namespace
}  // namespace ofc::simulation
