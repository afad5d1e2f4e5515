#pragma once
/// The per-run terms of a RobotChain (the Data beside the chain's Model, as Pinocchio splits
/// them): everything the algorithms of kinematics.hpp, crba.hpp and rnea.hpp compute at one
/// configuration q, in base-frame Plücker coordinates about the base origin
/// (systems/spatial_algebra.hpp). A caller-owned value of fixed size (kMaxJoints, no heap,
/// about 20 kB): one per thread, re-filled at every evaluation.
#include <array>

#include "math/types.hpp"
#include "systems/robot_chain.hpp"
#include "systems/spatial_algebra.hpp"

namespace ofc::systems {

/// How much `crba` computes.
enum class DynamicsLevel {
  mass_gravity,  ///< kinematics, link inertias, M_q (and g_q, C_q qdot after): the plant's needs
  derivatives,   ///< additionally dM_q/dq_i (i = 1..n): needed by christoffel(t, a) (controller)
};

/// 6 x n Jacobian, fixed capacity.
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;

struct ChainTerms {
  int n = 0;
  JointVec q;  ///< the configuration these terms belong to [rad]
  // -- kinematics (kinematics.hpp) --
  std::array<Matrix3d, kMaxJoints + 1> R{};  ///< R[j] rotation of joint j's frame (j = 1..n; R[0] = I)
  std::array<Vector3d, kMaxJoints + 1> o{};  ///< o[j] its origin, a point of joint j's axis [m]
  std::array<Vector3d, kMaxJoints> z{};      ///< z[j-1] = base-frame unit axis of joint j
  Matrix3d R_ee = Matrix3d::Identity();      ///< end-effector rotation in the base frame
  Vector3d p_ee = Vector3d::Zero();          ///< end-effector position [m]
  ChainJacobian J_geometric;                 ///< [linear (m/rad); angular (1)], base frame, at p_ee
  ChainJacobian J;                           ///< operational-space J = blockdiag(I, R_ee^T) J_geometric
  std::array<Vector6d, kMaxJoints> S{};      ///< joint axes as spatial motion vectors [z_j; o_j x z_j]
  // -- inertias (crba.hpp) --
  std::array<LinkSpatialInertia, kMaxJoints> link{};       ///< link j alone, about the base origin
  std::array<LinkSpatialInertia, kMaxJoints> composite{};  ///< links j..n together
  JointMat M_q;                                            ///< joint-space inertia incl. rotor inertias [kg m^2], SPD
  JointVec g_q;                                            ///< gravity torque [N m] (rnea.hpp's gravity_torque)
  std::array<JointMat, kMaxJoints> dM_q{};                 ///< dM_q/dq_i [kg m^2/rad] (level derivatives)
  DynamicsLevel level = DynamicsLevel::mass_gravity;       ///< what crba computed
};

}  // namespace ofc::systems
