#include "systems/robot_kinematics.hpp"

#include <cmath>

namespace ofc::systems {

RobotKinematics::RobotKinematics(const std::array<DHRow, kArmJoints>& dh) : dh_(dh) {
  // alpha is constant: its sine and cosine are paid once, not per evaluation.
  for (int i = 0; i < kArmJoints; ++i) {
    cos_alpha_[i] = std::cos(dh_[i].alpha);
    sin_alpha_[i] = std::sin(dh_[i].alpha);
  }
}

void RobotKinematics::evaluate(const Vector6d& q, KinematicTerms& kin) const {
  kin.q = q;
  kin.R[0].setIdentity();
  kin.o[0].setZero();
  for (int i = 0; i < kArmJoints; ++i) {
    const double theta = q[i] + dh_[i].theta0;
    const double ct = std::cos(theta);
    const double st = std::sin(theta);
    const double ca = cos_alpha_[i];
    const double sa = sin_alpha_[i];
    // Rz(theta) Tz(d) Tx(a) Rx(alpha), written out: rotation Rz Rx, translation [a ct, a st, d].
    Matrix3d A;
    A << ct, -st * ca, st * sa,
         st, ct * ca, -ct * sa,
         0.0, sa, ca;
    const Vector3d t(dh_[i].a * ct, dh_[i].a * st, dh_[i].d);
    kin.o[i + 1] = kin.o[i] + kin.R[i] * t;
    kin.R[i + 1] = kin.R[i] * A;
  }
  const Vector3d& p = kin.p();
  for (int j = 0; j < kArmJoints; ++j) {
    // Joint j+1 turns about z_j through o_j: a unit rate moves the flange by z x (p - o).
    const Vector3d z = kin.axis(j);
    kin.J_geometric.block<3, 1>(0, j) = z.cross(p - kin.o[j]);
    kin.J_geometric.block<3, 1>(3, j) = z;
  }
  kin.J.topRows<3>() = kin.J_geometric.topRows<3>();
  kin.J.bottomRows<3>().noalias() = kin.R_ee().transpose() * kin.J_geometric.bottomRows<3>();
}

Matrix6d RobotKinematics::Jdot_geometric(const KinematicTerms& kin, const Vector6d& qdot) {
  // Velocities of the frames along qdot: w_j of frame j, odot_j of its origin. The axis z_j is
  // fixed in frame j, so zdot_j = w_j x z_j, and odot follows the chain of lever arms.
  std::array<Vector3d, kArmJoints + 1> w;
  std::array<Vector3d, kArmJoints + 1> odot;
  w[0].setZero();
  odot[0].setZero();
  for (int i = 0; i < kArmJoints; ++i) {
    w[i + 1] = w[i] + kin.axis(i) * qdot[i];
    odot[i + 1] = odot[i] + w[i + 1].cross(kin.o[i + 1] - kin.o[i]);
  }
  const Vector3d& p = kin.p();
  const Vector3d& pdot = odot[kArmJoints];
  Matrix6d Jd;
  for (int j = 0; j < kArmJoints; ++j) {
    const Vector3d z = kin.axis(j);
    const Vector3d zdot = w[j].cross(z);
    Jd.block<3, 1>(0, j) = zdot.cross(p - kin.o[j]) + z.cross(pdot - odot[j]);
    Jd.block<3, 1>(3, j) = zdot;
  }
  return Jd;
}

Matrix6d RobotKinematics::Jdot(const KinematicTerms& kin, const Vector6d& qdot) {
  // J_w = R^T Jg_w, Rdot = S(w) R  =>  d/dt J_w = R^T (d/dt Jg_w - S(w) Jg_w).
  Matrix6d Jd = Jdot_geometric(kin, qdot);
  const auto Jw = kin.J_geometric.bottomRows<3>();
  const Vector3d w = Jw * qdot;
  Eigen::Matrix<double, 3, 6> rate = Jd.bottomRows<3>();
  for (int j = 0; j < kArmJoints; ++j) rate.col(j) -= w.cross(Jw.col(j));
  Jd.bottomRows<3>().noalias() = kin.R_ee().transpose() * rate;
  return Jd;
}

void RobotKinematics::forward_kinematics(const Vector6d& q, Vector3d& p, Matrix3d& R) const {
  KinematicTerms kin;
  evaluate(q, kin);
  p = kin.p();
  R = kin.R_ee();
}

Matrix6d RobotKinematics::J(const Vector6d& q) const {
  KinematicTerms kin;
  evaluate(q, kin);
  return kin.J;
}

Matrix6d RobotKinematics::J_geometric(const Vector6d& q) const {
  KinematicTerms kin;
  evaluate(q, kin);
  return kin.J_geometric;
}

Matrix6d RobotKinematics::Jdot(const Vector6d& q, const Vector6d& qdot) const {
  KinematicTerms kin;
  evaluate(q, kin);
  return Jdot(kin, qdot);
}

}  // namespace ofc::systems
