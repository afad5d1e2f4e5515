#pragma once
/// Forward dynamics of a RobotChain by the composite-rigid-body route, the plant's RHS:
///   qddot = M_q^-1 (tau - C_q(q, qdot) qdot - g_q(q))
/// with M_q from crba.hpp (level mass_gravity), the bias from rnea.hpp and a Cholesky solve.
/// Friction is the caller's: pass tau - tau_f(qdot) as `tau` [N m].
///
/// aba.hpp computes the same qddot in O(n) without forming M_q; the simulation keeps this route
/// because its numbers are the ones every golden output was made with (docs/architecture.md,
/// "The arm"), and the two agree to round-off (tests/systems/aba_test.cpp).
#include "systems/chain_terms.hpp"

namespace ofc::systems {

/// qddot [rad/s^2].
JointVec forward_dynamics(const RobotChain& chain, const JointVec& q, const JointVec& qdot, const JointVec& tau);

}  // namespace ofc::systems
