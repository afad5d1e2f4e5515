#pragma once
/// A robot file as read from `configs/robots/` (docs/reference/robot.md): a DH table of a 6R arm or
/// a URDF, and what both give the simulator. Plain values. The arm itself is always the joint list
/// `chain` (systems/robot_chain.hpp): io converts a DH table to it at load time (chain_from_dh),
/// and every algorithm (kinematics.hpp, crba.hpp, rnea.hpp, aba.hpp) reads only the chain.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "math/types.hpp"

namespace ofc::systems {

struct RobotChain;  // systems/robot_chain.hpp

inline constexpr int kArmJoints = 6;  ///< the arm is a 6R chain

/// One row of the standard (distal) Denavit-Hartenberg table:
/// T_{i-1,i} = Rz(q_i + theta0) Tz(d) Tx(a) Rx(alpha); joint i rotates about z_{i-1}.
struct DHRow {
  double a = 0.0;       ///< link length along x_i [m]
  double alpha = 0.0;   ///< link twist about x_i [rad]
  double d = 0.0;       ///< link offset along z_{i-1} [m]
  double theta0 = 0.0;  ///< joint-angle offset, theta_i = q_i + theta0 [rad]
};

/// Mass properties of link i, expressed in DH frame i.
struct LinkInertial {
  double m = 0.0;                   ///< mass [kg], > 0
  Vector3d com = Vector3d::Zero();  ///< centre of mass in DH frame i [m]
  Matrix3d I = Matrix3d::Zero();    ///< inertia about the COM, axes of DH frame i [kg m^2], SPD
};

/// Joint-side friction of the plant, per joint j:
/// tau_f,j = Fv qd + (Fc + (Fs - Fc) exp(-(qd / vs)^2)) tanh(qd / eps).
struct Friction {
  Vector6d Fv = Vector6d::Zero();          ///< viscous coefficient [N m s/rad], >= 0
  Vector6d Fc = Vector6d::Zero();          ///< Coulomb level [N m], >= 0
  Vector6d Fs = Vector6d::Zero();          ///< static (Stribeck peak) level [N m], >= 0
  Vector6d vs = Vector6d::Constant(1.0);   ///< Stribeck velocity [rad/s], > 0
  Vector6d eps = Vector6d::Constant(1.0);  ///< sign-smoothing velocity of tanh [rad/s], > 0
  /// Whether any joint has friction at all (vs and eps only shape it).
  bool any() const { return Fv.any() || Fc.any() || Fs.any(); }
};

/// Joint travel limits in DH joint coordinates.
struct JointLimits {
  Vector6d lower = Vector6d::Constant(-1.0e9);  ///< [rad]
  Vector6d upper = Vector6d::Constant(1.0e9);   ///< [rad]
};

/// Everything the simulator knows about one arm.
struct RobotModel {
  std::string name;                              ///< free text from the file
  std::array<DHRow, kArmJoints> dh{};            ///< DH rows 1..6 (index 0 = joint 1)
  std::array<LinkInertial, kArmJoints> links{};  ///< links 1..6 (index 0 = link 1)
  Vector3d gravity = Vector3d(0.0, 0.0, -9.81);  ///< gravitational acceleration, base frame [m/s^2]
  /// Drives' rotor inertias reflected to the joint side [kg m^2]; they add to diag(M_q), with no
  /// gyroscopic rotor terms.
  Vector6d rotor_inertia = Vector6d::Zero();
  Friction friction;                   ///< plant friction (the controller does not know it by default)
  Vector6d q_rest = Vector6d::Zero();  ///< rest (default initial) configuration [rad]
  JointLimits limits;                  ///< joint limits [rad]
  /// The arm as a joint list, set by io for every robot file: from a URDF (io/urdf_file.hpp, any
  /// length; `dh` and `links` then stay zero) or converted from the DH table (chain_from_dh, 6
  /// joints). With 6 joints the fields above (rotors, friction, rest pose, limits) hold the
  /// chain's values too, so that 6-joint overrides work alike.
  std::shared_ptr<const RobotChain> chain;
  std::vector<std::string> notes;  ///< the reader's warnings (ignored tags), for the user
};

}  // namespace ofc::systems
