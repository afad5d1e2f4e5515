#include "systems/robot_chain.hpp"

#include <cmath>
#include <string>

namespace ofc::systems {

JointVec chain_friction_torque(const JointVec& qdot, const ChainFriction& f) {
  JointVec tau(qdot.size());
  for (int j = 0; j < qdot.size(); ++j) {
    const double x = qdot[j] / f.vs[j];
    const double level = f.Fc[j] + (f.Fs[j] - f.Fc[j]) * std::exp(-x * x);
    tau[j] = f.Fv[j] * qdot[j] + level * std::tanh(qdot[j] / f.eps[j]);
  }
  return tau;
}

ChainFriction chain_friction(const Friction& f) {
  return {JointVec(f.Fv), JointVec(f.Fc), JointVec(f.Fs), JointVec(f.vs), JointVec(f.eps)};
}

RobotChain chain_from_dh(const RobotModel& model) {
  RobotChain c;
  c.name = model.name;
  c.gravity = model.gravity;
  Matrix3d R_prev = Matrix3d::Identity();  // fixed part of the previous DH row
  Vector3d p_prev = Vector3d::Zero();
  for (int i = 0; i < kArmJoints; ++i) {
    const DHRow& r = model.dh[i];
    // T_{i-1,i} = Rz(q_i) B_i with B_i = Rz(theta0) Tz(d) Tx(a) Rx(alpha) (Rz(q) and Rz(theta0) commute).
    const double ct = std::cos(r.theta0), st = std::sin(r.theta0);
    const double ca = std::cos(r.alpha), sa = std::sin(r.alpha);
    Matrix3d B;
    B << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
    const Vector3d b(r.a * ct, r.a * st, r.d);
    ChainJoint j;
    j.name = "joint " + std::to_string(i + 1);
    j.link = "link " + std::to_string(i + 1);
    j.R = R_prev;
    j.p = p_prev;
    j.axis = Vector3d::UnitZ();
    // Link i is given in DH frame i = (joint i's frame) * B_i.
    const LinkInertial& li = model.links[i];
    j.inertial.m = li.m;
    j.inertial.com = b + B * li.com;
    j.inertial.I = B * li.I * B.transpose();
    j.lower = model.limits.lower[i];
    j.upper = model.limits.upper[i];
    c.joints.push_back(j);
    R_prev = B;
    p_prev = b;
  }
  c.R_tip = R_prev;
  c.p_tip = p_prev;
  c.rotor_inertia = model.rotor_inertia;
  c.friction = chain_friction(model.friction);
  c.q_rest = model.q_rest;
  return c;
}

}  // namespace ofc::systems
