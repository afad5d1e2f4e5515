#include "systems/rnea.hpp"

namespace ofc::systems {

using namespace plucker;

JointVec rnea(const RobotChain& chain, const ChainTerms& t, const JointVec& qdot, const JointVec& qddot) {
  const int n = t.n;
  std::array<Vector6d, kMaxJoints> f;
  Vector6d v = Vector6d::Zero();
  Vector6d a = spatial(Vector3d::Zero(), -chain.gravity);
  for (int i = 0; i < n; ++i) {
    v += t.S[i] * qdot[i];
    a += t.S[i] * qddot[i] + cross_motion(v, t.S[i]) * qdot[i];
    f[i] = apply(t.link[i], a) + cross_force(v, apply(t.link[i], v));
  }
  JointVec tau(n);
  Vector6d F = Vector6d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    F += f[i];
    tau[i] = t.S[i].dot(F) + chain.rotor_inertia[i] * qddot[i];  // rotors: armature on qddot_i alone
  }
  return tau;
}

JointVec coriolis_torque(const ChainTerms& t, const JointVec& qdot) {
  const int n = t.n;
  std::array<Vector6d, kMaxJoints> f;
  Vector6d v = Vector6d::Zero(), acc = Vector6d::Zero();
  for (int i = 0; i < n; ++i) {
    v += t.S[i] * qdot[i];
    acc += cross_motion(v, t.S[i]) * qdot[i];
    f[i] = apply(t.link[i], acc) + cross_force(v, apply(t.link[i], v));
  }
  JointVec tau(n);
  Vector6d F = Vector6d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    F += f[i];
    tau[i] = t.S[i].dot(F);
  }
  return tau;
}

JointVec gravity_torque(const RobotChain& chain, const ChainTerms& t) {
  JointVec g_q(t.n);
  const Vector3d& gravity = chain.gravity;
  for (int i = 0; i < t.n; ++i) {
    const LinkSpatialInertia& c = t.composite[i];
    g_q[i] = -t.S[i].dot(spatial(c.h.cross(gravity), c.m * gravity));
  }
  return g_q;
}

}  // namespace ofc::systems
