#include "systems/aba.hpp"

#include "systems/crba.hpp"
#include "systems/kinematics.hpp"

namespace ofc::systems {

using namespace plucker;

namespace {

/// A LinkSpatialInertia as the 6x6 matrix acting on [w; v]: [Ibar, S(h); S(h)^T, m I] (the
/// written-out form of plucker::apply), so that articulated inertias can be accumulated.
Matrix6d as_matrix(const LinkSpatialInertia& I) {
  Matrix3d Sh;
  Sh << 0.0, -I.h.z(), I.h.y(), I.h.z(), 0.0, -I.h.x(), -I.h.y(), I.h.x(), 0.0;
  Matrix6d M;
  M.topLeftCorner<3, 3>() = I.Ibar;
  M.topRightCorner<3, 3>() = Sh;
  M.bottomLeftCorner<3, 3>() = Sh.transpose();
  M.bottomRightCorner<3, 3>() = I.m * Matrix3d::Identity();
  return M;
}

}  // namespace

JointVec aba(const RobotChain& chain, const JointVec& q, const JointVec& qdot, const JointVec& tau, ChainTerms& t) {
  kinematics(chain, q, t);
  link_inertias(chain, t);
  const int n = t.n;
  std::array<Vector6d, kMaxJoints> c, pA, U;
  std::array<Matrix6d, kMaxJoints> IA;
  std::array<double, kMaxJoints> D, u;
  // Pass 1 (base to tip).
  Vector6d v = Vector6d::Zero();
  for (int i = 0; i < n; ++i) {
    IA[i] = as_matrix(t.link[i]);
    v += t.S[i] * qdot[i];
    c[i] = cross_motion(v, t.S[i]) * qdot[i];
    pA[i] = cross_force(v, IA[i] * v);
  }
  // Pass 2 (tip to base): what joint i's subtree presents to its parent once joint i is free.
  for (int i = n - 1; i >= 0; --i) {
    U[i].noalias() = IA[i] * t.S[i];
    D[i] = t.S[i].dot(U[i]) + chain.rotor_inertia[i];
    u[i] = tau[i] - t.S[i].dot(pA[i]);
    if (i == 0) break;
    const Matrix6d Ia = IA[i] - U[i] * U[i].transpose() / D[i];
    IA[i - 1] += Ia;
    pA[i - 1] += pA[i] + Ia * c[i] + U[i] * (u[i] / D[i]);
  }
  // Pass 3 (base to tip).
  Vector6d a = spatial(Vector3d::Zero(), -chain.gravity);
  JointVec qddot(n);
  for (int i = 0; i < n; ++i) {
    a += c[i];
    qddot[i] = (u[i] - U[i].dot(a)) / D[i];
    a += t.S[i] * qddot[i];
  }
  return qddot;
}

}  // namespace ofc::systems
