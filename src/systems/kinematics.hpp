#pragma once
/// Forward kinematics of a RobotChain with its Jacobians and their time derivatives
/// (docs/model.md §1.1), for any number n of revolute joints.
///
/// Frames: F_0 = base; F_j = F_{j-1} [R_j, p_j] Rot(axis_j, q_j) (robot_chain.hpp); end effector
/// F_ee = F_n [R_tip, p_tip]. X = {p_ee, R_ee}; v = [pdot (base frame); w (end-effector frame)]
/// = J(q) qdot with J = blockdiag(I, R_ee^T) J_geometric, J_geometric's column j being
/// [z_j x (p_ee - o_j); z_j] (joint j turns about z_j through o_j).
#include "systems/chain_terms.hpp"

namespace ofc::systems {

/// Fill t's frames, end-effector pose, S_j, J_geometric and J at q (t.n = chain.n()):
/// frames() then jacobians().
void kinematics(const RobotChain& chain, const JointVec& q, ChainTerms& t);
/// The part of kinematics() that needs no Jacobian: t's frames R, o, z, the end-effector pose and
/// S_j at q (what the pose and the plant's dynamics read; J_geometric and J are left as they were).
void frames(const RobotChain& chain, const JointVec& q, ChainTerms& t);
/// J_geometric and J from t's frames (after frames()), the same values kinematics() gives.
void jacobians(ChainTerms& t);

/// d/dt J_geometric along qdot at t.q (exact, analytic; after kinematics) [m/s per rad; 1/s].
ChainJacobian jacobian_dot_geometric(const ChainTerms& t, const JointVec& qdot);
/// d/dt J along qdot at t.q: [d/dt Jv; R_ee^T (d/dt Jw - S(w) Jw)], w the base-frame angular
/// velocity of the end effector (after kinematics).
ChainJacobian jacobian_dot(const ChainTerms& t, const JointVec& qdot);

}  // namespace ofc::systems
