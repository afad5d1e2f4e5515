// Cost per call of the arm model: the plant RHS terms (M_q, C_q(q, qd) qd, g_q), the controller
// terms (dM/dq, Christoffel C_q(q, a), J, Jdot) and kinematics alone. Times are ns per call.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "io/robot_file.hpp"
#include "systems/robot_dynamics.hpp"

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR is set by CMake (paths come from the build, never from a literal)"
#endif

namespace {

using ofc::Matrix6d;
using ofc::Vector6d;
using ofc::systems::DynamicsLevel;
using ofc::systems::DynamicTerms;
using ofc::systems::KinematicTerms;
using ofc::systems::RobotDynamics;

const RobotDynamics& arm() {
  static const RobotDynamics dynamics(
      ofc::io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json"));
  return dynamics;
}

/// A fixed pool of configurations and rates, cycled so that no call sees a constant input.
struct Inputs {
  static constexpr int kCount = 64;
  std::array<Vector6d, kCount> q, qdot;
  Inputs() {
    std::mt19937_64 rng(7);
    const auto u = [&](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
    for (int k = 0; k < kCount; ++k) {
      for (int i = 0; i < 6; ++i) {
        q[k][i] = u(-3.14, 3.14);
        qdot[k][i] = u(-2.0, 2.0);
      }
    }
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

/// Runs `body(q, qdot)` once per iteration, cycling through the input pool.
template <class Body>
void cycle(benchmark::State& state, Body&& body) {
  const Inputs& in = inputs();
  int k = 0;
  for (auto _ : state) {
    body(in.q[k], in.qdot[k]);
    k = (k + 1) % Inputs::kCount;
  }
}

// Plant RHS: M_q, g_q and C_q(q, qd) qd by RNEA (no dM/dq).
void BM_PlantTerms(benchmark::State& state) {
  DynamicTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    arm().evaluate(q, terms, DynamicsLevel::mass_gravity);
    Vector6d h = arm().C_q_qdot(terms, qd) + terms.g_q;
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_PlantTerms);

// Plant forward dynamics, the two routes: M_q formed and solved by Cholesky (the RHS before the
// articulated-body algorithm) against the ABA that the plant RHS now uses. Same torques.
void BM_ForwardDynamicsMassMatrixSolve(benchmark::State& state) {
  DynamicTerms terms;
  const Vector6d tau = Vector6d::Constant(10.0);
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    arm().evaluate(q, terms, DynamicsLevel::mass_gravity);
    Vector6d qdd = terms.M_q.llt().solve(tau - arm().C_q_qdot(terms, qd) - terms.g_q);
    benchmark::DoNotOptimize(qdd);
  });
}
BENCHMARK(BM_ForwardDynamicsMassMatrixSolve);

void BM_ForwardDynamicsAba(benchmark::State& state) {
  const Vector6d tau = Vector6d::Constant(10.0);
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    Vector6d qdd = arm().forward_dynamics(q, qd, tau - arm().tau_f(qd));
    benchmark::DoNotOptimize(qdd);
  });
}
BENCHMARK(BM_ForwardDynamicsAba);

// The same through the exact Christoffel matrix: evaluate with dM/dq, then C_q(q, qd) qd + g_q.
void BM_EvaluateChristoffelCqd(benchmark::State& state) {
  DynamicTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    arm().evaluate(q, terms);
    Vector6d h = RobotDynamics::C_q(terms, qd) * qd + terms.g_q;
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_EvaluateChristoffelCqd);

// Controller: everything at q (M_q, dM/dq, g_q, J) plus C_q(q, a) and Jdot(q, a).
void BM_ControllerTerms(benchmark::State& state) {
  DynamicTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    arm().evaluate(q, terms);
    Matrix6d C = RobotDynamics::C_q(terms, qd);
    Matrix6d Jd = RobotDynamics::Jdot(terms, qd);
    benchmark::DoNotOptimize(C);
    benchmark::DoNotOptimize(Jd);
  });
}
BENCHMARK(BM_ControllerTerms);

void BM_EvaluateFull(benchmark::State& state) {
  DynamicTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    arm().evaluate(q, terms);
    benchmark::DoNotOptimize(terms.dM_q);
  });
}
BENCHMARK(BM_EvaluateFull);

void BM_EvaluateMassGravity(benchmark::State& state) {
  DynamicTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    arm().evaluate(q, terms, DynamicsLevel::mass_gravity);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_EvaluateMassGravity);

// Follow-ups at one fixed configuration: the velocity-dependent parts alone.
void BM_RneaCqd(benchmark::State& state) {
  DynamicTerms terms;
  arm().evaluate(inputs().q[0], terms, DynamicsLevel::mass_gravity);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    Vector6d h = arm().C_q_qdot(terms, qd);
    benchmark::DoNotOptimize(h);
  });
}
BENCHMARK(BM_RneaCqd);

void BM_ChristoffelMatrix(benchmark::State& state) {
  DynamicTerms terms;
  arm().evaluate(inputs().q[0], terms);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    Matrix6d C = RobotDynamics::C_q(terms, qd);
    benchmark::DoNotOptimize(C);
  });
}
BENCHMARK(BM_ChristoffelMatrix);

// Forward kinematics and both Jacobians.
void BM_KinematicsFkJ(benchmark::State& state) {
  KinematicTerms kin;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    arm().kinematics().evaluate(q, kin);
    benchmark::DoNotOptimize(kin.J);
  });
}
BENCHMARK(BM_KinematicsFkJ);

void BM_Jdot(benchmark::State& state) {
  KinematicTerms kin;
  arm().kinematics().evaluate(inputs().q[0], kin);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    Matrix6d Jd = ofc::systems::RobotKinematics::Jdot(kin, qd);
    benchmark::DoNotOptimize(Jd);
  });
}
BENCHMARK(BM_Jdot);

void BM_FrictionTorque(benchmark::State& state) {
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    Vector6d tau = arm().tau_f(qd);
    benchmark::DoNotOptimize(tau);
  });
}
BENCHMARK(BM_FrictionTorque);

}  // namespace
