// Cost of the sampled-data pattern: reset at the input jump, then advance over one 5 ms sample,
// for a 7-state rigid-body attitude problem (quaternion + body rates, torque held constant).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "simulation/ode_integrator.hpp"

namespace {

using ofc::simulation::IntegratorOptions;
using ofc::simulation::Method;
using ofc::simulation::OdeIntegrator;

struct Torque {
  std::array<double, 3> u{};
};

// q' = 1/2 q * (0, w), J w' = -w x J w + u, with J = diag(10, 12, 8) kg m^2.
void attitude(double, const double* y, double* yd, void* user) {
  const auto& u = static_cast<const Torque*>(user)->u;
  const double q0 = y[0], q1 = y[1], q2 = y[2], q3 = y[3], w1 = y[4], w2 = y[5], w3 = y[6];
  constexpr double J1 = 10.0, J2 = 12.0, J3 = 8.0;
  yd[0] = 0.5 * (-q1 * w1 - q2 * w2 - q3 * w3);
  yd[1] = 0.5 * (q0 * w1 + q2 * w3 - q3 * w2);
  yd[2] = 0.5 * (q0 * w2 + q3 * w1 - q1 * w3);
  yd[3] = 0.5 * (q0 * w3 + q1 * w2 - q2 * w1);
  yd[4] = ((J2 - J3) * w2 * w3 + u[0]) / J1;
  yd[5] = ((J3 - J1) * w3 * w1 + u[1]) / J2;
  yd[6] = ((J1 - J2) * w1 * w2 + u[2]) / J3;
}

IntegratorOptions options_for(const benchmark::State& state) {
  IntegratorOptions o;
  o.method = static_cast<Method>(state.range(0));
  o.rtol = 1e-8;
  o.atol = 1e-10;
  return o;
}

// One closed-loop sample: a new (PD-like) torque, reset at the jump, advance 5 ms.
void BM_ResetAndAdvance5ms(benchmark::State& state) {
  Torque torque;
  OdeIntegrator ode(7, attitude, &torque, options_for(state));
  std::array<double, 7> y{1.0, 0.0, 0.0, 0.0, 0.05, -0.02, 0.03};
  const double T = 0.005;
  double t = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 3; ++i) torque.u[i] = -2.0 * y[1 + i] - 5.0 * y[4 + i];
    ode.reset(t, y.data());
    ode.advance_to(t + T, y.data());
    t += T;
    benchmark::DoNotOptimize(y);
  }
  const auto s = ode.stats();
  state.counters["steps/sample"] = static_cast<double>(s.steps) / static_cast<double>(s.reinits);
  state.counters["rhs/sample"] = static_cast<double>(s.rhs_evals) / static_cast<double>(s.reinits);
}
BENCHMARK(BM_ResetAndAdvance5ms)->DenseRange(0, 2)->ArgName("method");

// Creating and freeing every SUNDIALS object (one per simulation run).
void BM_ConstructAndDestroy(benchmark::State& state) {
  Torque torque;
  const IntegratorOptions o = options_for(state);
  for (auto _ : state) {
    OdeIntegrator ode(7, attitude, &torque, o);
    benchmark::DoNotOptimize(&ode);
  }
}
BENCHMARK(BM_ConstructAndDestroy)->DenseRange(0, 2)->ArgName("method");

}  // namespace
