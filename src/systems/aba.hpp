#pragma once
/// The articulated-body algorithm for a RobotChain (Featherstone, Rigid Body Dynamics Algorithms,
/// 2008, Table 7.1): forward dynamics of the joint-space model (docs/model.md §1.1)
///   qddot = M_q^-1 (tau - C_q(q, qdot) qdot - g_q(q))
/// in O(n), without forming or factorising M_q. Friction is the caller's: pass tau - tau_f(qdot).
///
/// In base-frame Plücker coordinates about the base origin (as crba.hpp and rnea.hpp) the spatial
/// transforms between bodies are identities, so the three passes are plain sums: (1) base to tip,
/// twists v_j, velocity-product accelerations c_j = v_j x S_j qdot_j and bias forces
/// p_j = v_j x* I_j v_j; (2) tip to base, articulated inertias I^A_j and bias forces p^A_j, the
/// reflected rotor inertia adding to D_j = S_j . I^A_j S_j (Featherstone's armature); (3) base to
/// tip, accelerations from the base accelerating at -g. Allocation-free (fixed capacity kMaxJoints).
#include "systems/chain_terms.hpp"

namespace ofc::systems {

/// qddot [rad/s^2] at (q, qdot) under joint torques tau [N m]; `t` is the caller's workspace
/// (its kinematics and link inertias are re-filled; M_q is not formed).
JointVec aba(const RobotChain& chain, const JointVec& q, const JointVec& qdot, const JointVec& tau, ChainTerms& t);

}  // namespace ofc::systems
