// Cost per call of the arm's algorithms (systems/kinematics, crba, rnea, aba, forward_dynamics)
// on the DH arm's joint list: the plant RHS terms (M_q, C_q(q, qd) qd, g_q), the two forward
// dynamics routes, the controller terms (dM/dq, Christoffel C_q(q, a), J, Jdot) and kinematics
// alone. Times are ns per call.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "io/robot_file.hpp"
#include "systems/aba.hpp"
#include "systems/crba.hpp"
#include "systems/forward_dynamics.hpp"
#include "systems/kinematics.hpp"
#include "systems/rnea.hpp"

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR is set by CMake (paths come from the build, never from a literal)"
#endif

namespace {

using ofc::Vector6d;
using ofc::systems::ChainTerms;
using ofc::systems::DynamicsLevel;
using ofc::systems::JointVec;
using ofc::systems::RobotChain;
namespace sys = ofc::systems;

/// The DH arm as the simulation holds it: its joint list, converted from the table at load time.
const RobotChain& arm() {
  static const RobotChain chain =
      *ofc::io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json").chain;
  return chain;
}

/// crba at `level`, then g_q: what the systems' evaluate does.
void evaluate(const Vector6d& q, ChainTerms& t, DynamicsLevel level = DynamicsLevel::derivatives) {
  sys::crba(arm(), JointVec(q), t, level);
  t.g_q = sys::gravity_torque(arm(), t);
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
  ChainTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    evaluate(q, terms, DynamicsLevel::mass_gravity);
    JointVec h = sys::coriolis_torque(terms, JointVec(qd)) + terms.g_q;
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_PlantTerms);

// Plant forward dynamics, the two routes: M_q by CRBA solved by Cholesky (forward_dynamics.hpp,
// what the plant RHS uses) against the articulated-body algorithm (aba.hpp). Same torques.
void BM_ForwardDynamicsMassMatrixSolve(benchmark::State& state) {
  const JointVec tau = JointVec::Constant(6, 10.0);
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    JointVec qdd = sys::forward_dynamics(arm(), JointVec(q), JointVec(qd), tau);
    benchmark::DoNotOptimize(qdd);
  });
}
BENCHMARK(BM_ForwardDynamicsMassMatrixSolve);

void BM_ForwardDynamicsAba(benchmark::State& state) {
  ChainTerms work;
  const JointVec tau = JointVec::Constant(6, 10.0);
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    JointVec qdd = sys::aba(arm(), JointVec(q), JointVec(qd), tau, work);
    benchmark::DoNotOptimize(qdd);
  });
}
BENCHMARK(BM_ForwardDynamicsAba);

// The same through the exact Christoffel matrix: evaluate with dM/dq, then C_q(q, qd) qd + g_q.
void BM_EvaluateChristoffelCqd(benchmark::State& state) {
  ChainTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    evaluate(q, terms);
    JointVec h = sys::christoffel(terms, JointVec(qd)) * JointVec(qd) + terms.g_q;
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_EvaluateChristoffelCqd);

// Controller: everything at q (M_q, dM/dq, g_q, J) plus C_q(q, a) and Jdot(q, a).
void BM_ControllerTerms(benchmark::State& state) {
  ChainTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d& qd) {
    evaluate(q, terms);
    sys::JointMat C = sys::christoffel(terms, JointVec(qd));
    sys::ChainJacobian Jd = sys::jacobian_dot(terms, JointVec(qd));
    benchmark::DoNotOptimize(C);
    benchmark::DoNotOptimize(Jd);
  });
}
BENCHMARK(BM_ControllerTerms);

void BM_EvaluateFull(benchmark::State& state) {
  ChainTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    evaluate(q, terms);
    benchmark::DoNotOptimize(terms.dM_q);
  });
}
BENCHMARK(BM_EvaluateFull);

void BM_EvaluateMassGravity(benchmark::State& state) {
  ChainTerms terms;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    evaluate(q, terms, DynamicsLevel::mass_gravity);
    benchmark::DoNotOptimize(terms.M_q);
  });
}
BENCHMARK(BM_EvaluateMassGravity);

// Follow-ups at one fixed configuration: the velocity-dependent parts alone.
void BM_RneaCqd(benchmark::State& state) {
  ChainTerms terms;
  evaluate(inputs().q[0], terms, DynamicsLevel::mass_gravity);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    JointVec h = sys::coriolis_torque(terms, JointVec(qd));
    benchmark::DoNotOptimize(h);
  });
}
BENCHMARK(BM_RneaCqd);

void BM_ChristoffelMatrix(benchmark::State& state) {
  ChainTerms terms;
  evaluate(inputs().q[0], terms);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    sys::JointMat C = sys::christoffel(terms, JointVec(qd));
    benchmark::DoNotOptimize(C);
  });
}
BENCHMARK(BM_ChristoffelMatrix);

// Forward kinematics and both Jacobians.
void BM_KinematicsFkJ(benchmark::State& state) {
  ChainTerms kin;
  cycle(state, [&](const Vector6d& q, const Vector6d&) {
    sys::kinematics(arm(), JointVec(q), kin);
    benchmark::DoNotOptimize(kin.J);
  });
}
BENCHMARK(BM_KinematicsFkJ);

void BM_Jdot(benchmark::State& state) {
  ChainTerms kin;
  sys::kinematics(arm(), JointVec(inputs().q[0]), kin);
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    sys::ChainJacobian Jd = sys::jacobian_dot(kin, JointVec(qd));
    benchmark::DoNotOptimize(Jd);
  });
}
BENCHMARK(BM_Jdot);

void BM_FrictionTorque(benchmark::State& state) {
  cycle(state, [&](const Vector6d&, const Vector6d& qd) {
    JointVec tau = sys::chain_friction_torque(JointVec(qd), arm().friction);
    benchmark::DoNotOptimize(tau);
  });
}
BENCHMARK(BM_FrictionTorque);

}  // namespace
