#pragma once
/// The recursive Newton-Euler algorithm for a RobotChain (Featherstone, Rigid Body Dynamics
/// Algorithms, 2008, Table 5.1) in base-frame Plücker coordinates about the base origin: the
/// inverse dynamics of the joint-space model (docs/model.md §1.1)
///   tau = M_q(q) qddot + C_q(q, qdot) qdot + g_q(q)        (friction is the caller's)
/// and its two parts the model needs separately, C_q qdot (qddot = 0, no gravity) and g_q.
///
/// Every function reads the kinematics and link inertias of t (crba.hpp at any level). In the
/// fixed base frame joint j's axis S_j is fixed in bodies j-1 and j, so its rate is v_j x S_j;
/// body j's force is the rate of its momentum, I_j a_j + v_j x* I_j v_j, and joint j transmits
/// the sum over bodies j..n. Gravity enters as the base accelerating at -g.
#include "systems/chain_terms.hpp"

namespace ofc::systems {

/// tau = M_q qddot + C_q qdot + g_q at t.q (rotor inertias included) [N m].
JointVec rnea(const RobotChain& chain, const ChainTerms& t, const JointVec& qdot, const JointVec& qddot);

/// C_q(q, qdot) qdot: the recursion with qddot = 0 and no gravity [N m].
JointVec coriolis_torque(const ChainTerms& t, const JointVec& qdot);

/// g_q(q) = dU/dq: the recursion at rest (qdot = qddot = 0). Every body then accelerates at -g,
/// so the force joint i transmits is the composite inertia Ic_i applied to [0; -g], the weight of
/// links i..n at their joint COM: g_i = -S_i . [h_i x g; m_i g] with t.composite [N m].
JointVec gravity_torque(const RobotChain& chain, const ChainTerms& t);

}  // namespace ofc::systems
