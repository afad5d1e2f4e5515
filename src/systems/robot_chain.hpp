#pragma once
/// A serial arm of any number of revolute joints as a joint list (docs/reference/robot.md): per
/// joint the fixed transform from the previous joint's frame (its `<origin>`), the unit axis in
/// its own frame and the inertial data of the link it moves, in that frame. This is the form a
/// URDF gives, and the ONLY model of an arm in ofc: a DH robot file is a format that io converts
/// to a chain at load time (chain_from_dh); kinematics.hpp, crba.hpp, rnea.hpp and aba.hpp are
/// the algorithms over (RobotChain, ChainTerms). Plain values, read by the C exporter too.
///
/// Frames: F_0 = base; F_j = F_{j-1} * [R_j, p_j] * Rot(axis_j, q_j) (joint j's frame, rigid with
/// link j); end effector F_ee = F_n * [R_tip, p_tip].
#include <string>
#include <vector>

#include "math/types.hpp"
#include "systems/robot_model.hpp"

namespace ofc::systems {

inline constexpr int kMaxJoints = 12;  ///< longest chain supported (2n <= kMaxState, n <= kMaxP)

using JointVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using JointMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;

/// One revolute joint and the link it moves.
struct ChainJoint {
  std::string name;                      ///< joint name (URDF) or "joint i" (DH)
  std::string link;                      ///< child link name
  Matrix3d R = Matrix3d::Identity();     ///< rotation of the joint's origin in the previous frame
  Vector3d p = Vector3d::Zero();         ///< position of the joint's origin in the previous frame [m]
  Vector3d axis = Vector3d::UnitZ();     ///< unit rotation axis in the joint frame
  LinkInertial inertial;                 ///< link mass, COM and inertia about the COM, joint frame
  double lower = -1.0e9, upper = 1.0e9;  ///< joint limits [rad]
};

/// Plant friction per joint, as Friction (robot_model.hpp) but of any length.
struct ChainFriction {
  JointVec Fv, Fc, Fs, vs, eps;
  bool any() const { return Fv.any() || Fc.any() || Fs.any(); }
  static ChainFriction none(int n) {
    return {JointVec::Zero(n), JointVec::Zero(n), JointVec::Zero(n), JointVec::Ones(n), JointVec::Ones(n)};
  }
};

/// Everything the simulator knows about one arm given as a joint list.
struct RobotChain {
  std::string name;                              ///< free text
  std::vector<ChainJoint> joints;                ///< base to tip
  Matrix3d R_tip = Matrix3d::Identity();         ///< end-effector frame in the last joint's frame
  Vector3d p_tip = Vector3d::Zero();             ///< [m]
  Vector3d gravity = Vector3d(0.0, 0.0, -9.81);  ///< base frame [m/s^2]
  JointVec rotor_inertia;                        ///< reflected rotor inertias, added to diag(M_q) [kg m^2]
  ChainFriction friction;                        ///< plant friction
  JointVec q_rest;                               ///< rest (default initial) configuration [rad]
  int n() const { return static_cast<int>(joints.size()); }
};

/// The DH arm as a joint list: joint i's origin is the fixed part of DH row i-1
/// (Rz(theta0) Tz(d) Tx(a) Rx(alpha), identity for i = 1), its axis z, and link i's inertial
/// moved from DH frame i into joint i's frame; the tip is the fixed part of row 6.
RobotChain chain_from_dh(const RobotModel& model);

/// Per-joint friction of a DH model as a chain's.
ChainFriction chain_friction(const Friction& f);

/// Friction torque of the plant, joint by joint [N m]:
/// tau_f,j = Fv qd + (Fc + (Fs - Fc) exp(-(qd / vs)^2)) tanh(qd / eps).
JointVec chain_friction_torque(const JointVec& qdot, const ChainFriction& friction);

}  // namespace ofc::systems
