#pragma once
/// The composite-rigid-body algorithm for a RobotChain (docs/model.md §1.1): the joint-space
/// inertia M_q(q) of n revolute joints with its exact derivatives dM_q/dq_i, and from these the
/// Christoffel-symbol factorisation of the velocity terms,
///   C_q(q, a)_kj = sum_i G_kij a_i,  G_kij = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k),
/// so that Mdot_q - 2 C_q(q, qdot) is skew (Property 2) and C_q(q, a) b = C_q(q, b) a.
///
/// In base-frame Plücker coordinates about the base origin every link's inertia is a
/// LinkSpatialInertia and joint j's motion the fixed-frame twist S_j (kinematics.hpp), so that
/// M_ij = S_i . Ic_j S_j (i <= j, Ic_j = links j..n) and its derivatives are closed-form.
#include "systems/chain_terms.hpp"

namespace ofc::systems {

/// Each link's inertia about the base origin in base-frame axes (t.link) from t's frames
/// (after kinematics): the COM and inertia rotated into the base frame, then the parallel-axis
/// theorem.
void link_inertias(const RobotChain& chain, ChainTerms& t);

/// Kinematics (kinematics.hpp), link and composite inertias and M_q at q (rotor inertias on the
/// diagonal); at level derivatives also dM_q/dq_i. g_q is rnea.hpp's gravity_torque.
void crba(const RobotChain& chain, const JointVec& q, ChainTerms& t, DynamicsLevel level = DynamicsLevel::derivatives);
/// The same after t's frames are filled (kinematics.hpp's frames() or kinematics()): what a plant
/// that needs no Jacobian calls (forward_dynamics.hpp), saving J's cost.
void crba_at_frames(const RobotChain& chain, ChainTerms& t, DynamicsLevel level);

/// d/dt M_q along qdot = sum_i qdot_i dM_q/dq_i (after crba at level derivatives).
JointMat mass_matrix_dot(const ChainTerms& t, const JointVec& qdot);

/// The Christoffel matrix C_q(q, a) [kg m^2/rad, so that C_q(q, a) b is in N m for a, b in
/// rad/s] (after crba at level derivatives).
JointMat christoffel(const ChainTerms& t, const JointVec& a);

}  // namespace ofc::systems
