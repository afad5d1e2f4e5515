#include "systems/kinematics.hpp"

#include <cmath>

#include "math/eigen_order.hpp"

namespace ofc::systems {

using namespace plucker;

namespace {

/// Rodrigues: rotation by angle about the unit axis k.
/// Entry by entry as Eigen's `Identity() + s * K + (1.0 - c) * (K * K)` (math/eigen_order.hpp: the
/// same bits, inlined).
Matrix3d rotation(const Vector3d& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), omc = 1.0 - c;
  Matrix3d K;
  K << 0.0, -k.z(), k.y(), k.z(), 0.0, -k.x(), -k.y(), k.x(), 0.0;
  const Matrix3d K2 = eigen_order::mul(K, K);
  Matrix3d R;
  for (int i = 0; i < 9; ++i) R.data()[i] = ((i % 4 == 0 ? 1.0 : 0.0) + s * K.data()[i]) + omc * K2.data()[i];
  return R;
}

}  // namespace

void frames(const RobotChain& chain, const JointVec& q, ChainTerms& t) {
  const int n = chain.n();
  t.n = n;
  t.q = q;
  t.R[0].setIdentity();
  t.o[0].setZero();
  for (int j = 0; j < n; ++j) {
    const ChainJoint& jt = chain.joints[j];
    // Eigen's products in its order, inlined (math/eigen_order.hpp): the same bits.
    t.o[j + 1] = t.o[j] + eigen_order::mul(t.R[j], jt.p);
    const Matrix3d Rorigin = eigen_order::mul(t.R[j], jt.R);
    t.R[j + 1] = eigen_order::mul(Rorigin, rotation(jt.axis, q[j]));
    t.z[j] = eigen_order::mul(Rorigin, jt.axis);  // = R[j+1] axis: the axis is invariant under its own rotation
  }
  t.R_ee = eigen_order::mul(t.R[n], chain.R_tip);
  t.p_ee = t.o[n] + eigen_order::mul(t.R[n], chain.p_tip);
  for (int j = 0; j < n; ++j) t.S[j] = spatial(t.z[j], t.o[j + 1].cross(t.z[j]));
}

void jacobians(ChainTerms& t) {
  const int n = t.n;
  t.J_geometric.resize(6, n);
  t.J.resize(6, n);
  for (int j = 0; j < n; ++j) {
    t.J_geometric.col(j).head<3>() = t.z[j].cross(t.p_ee - t.o[j + 1]);
    t.J_geometric.col(j).tail<3>() = t.z[j];
  }
  t.J.topRows<3>() = t.J_geometric.topRows<3>();
  t.J.bottomRows<3>().noalias() = t.R_ee.transpose() * t.J_geometric.bottomRows<3>();
}

void kinematics(const RobotChain& chain, const JointVec& q, ChainTerms& t) {
  frames(chain, q, t);
  jacobians(t);
}

ChainJacobian jacobian_dot_geometric(const ChainTerms& t, const JointVec& qdot) {
  // V = twist of the body before joint j (base-frame Plücker, about the base origin); the point a_j
  // = o[j+1] and the axis z_j are fixed in that body, so adot_j = v + w x a_j, zdot_j = w x z_j.
  const int n = t.n;
  ChainJacobian Jd(6, n);
  Vector6d V_tip = Vector6d::Zero();
  for (int i = 0; i < n; ++i) V_tip += t.S[i] * qdot[i];
  const Vector3d pdot = V_tip.tail<3>() + V_tip.head<3>().cross(t.p_ee);
  Vector6d V = Vector6d::Zero();
  for (int j = 0; j < n; ++j) {
    const Vector3d w = V.head<3>();
    const Vector3d adot = V.tail<3>() + w.cross(t.o[j + 1]);
    const Vector3d zdot = w.cross(t.z[j]);
    Jd.col(j).head<3>() = zdot.cross(t.p_ee - t.o[j + 1]) + t.z[j].cross(pdot - adot);
    Jd.col(j).tail<3>() = zdot;
    V += t.S[j] * qdot[j];
  }
  return Jd;
}

ChainJacobian jacobian_dot(const ChainTerms& t, const JointVec& qdot) {
  // J_w = R^T Jg_w, Rdot = S(w) R  =>  d/dt J_w = R^T (d/dt Jg_w - S(w) Jg_w).
  ChainJacobian Jd = jacobian_dot_geometric(t, qdot);
  const auto Jw = t.J_geometric.bottomRows<3>();
  const Vector3d w = Jw * qdot;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> rate = Jd.bottomRows<3>();
  for (int j = 0; j < t.n; ++j) rate.col(j) -= w.cross(Vector3d(Jw.col(j)));
  Jd.bottomRows<3>().noalias() = t.R_ee.transpose() * rate;
  return Jd;
}

}  // namespace ofc::systems
