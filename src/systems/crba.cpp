#include "systems/crba.hpp"

#include <cassert>

#include "math/eigen_order.hpp"

#include "systems/kinematics.hpp"

namespace ofc::systems {

using namespace plucker;

void link_inertias(const RobotChain& chain, ChainTerms& t) {
  const int n = t.n;
  for (int l = 0; l < n; ++l) {
    // Link l is rigid with joint l's frame: COM and inertia into the base frame, then the
    // parallel-axis theorem to the base origin.
    const LinkInertial& li = chain.joints[l].inertial;
    const Matrix3d& R = t.R[l + 1];
    const Vector3d c = t.o[l + 1] + eigen_order::mul(R, li.com);
    LinkSpatialInertia& s = t.link[l];
    s.m = li.m;
    s.h = li.m * c;
    s.Ibar = eigen_order::mul_transposed(eigen_order::mul(R, li.I), R);  // R I R^T, Eigen's bits inlined
    s.Ibar += li.m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
}

void crba(const RobotChain& chain, const JointVec& q, ChainTerms& t, DynamicsLevel level) {
  kinematics(chain, q, t);
  crba_at_frames(chain, t, level);
}

void crba_at_frames(const RobotChain& chain, ChainTerms& t, DynamicsLevel level) {
  const int n = chain.n();
  t.level = level;
  link_inertias(chain, t);
  t.composite[n - 1] = t.link[n - 1];
  for (int l = n - 2; l >= 0; --l) t.composite[l] = t.composite[l + 1] + t.link[l];

  // For i <= j, joint j moves bodies j..n (composite inertia Ic_j) with unit twist S_j, and joint
  // i sees the momentum Ic_j S_j through S_i, so M_ij = S_i . Ic_j S_j. IS[k][j] = Ic_k S_j
  // (j <= k); the diagonal serves M_q, the rest only the derivatives below.
  std::array<std::array<Vector6d, kMaxJoints>, kMaxJoints> IS;
  t.M_q.resize(n, n);
  for (int j = 0; j < n; ++j) IS[j][j] = apply(t.composite[j], t.S[j]);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      t.M_q(i, j) = t.S[i].dot(IS[j][j]);
      t.M_q(j, i) = t.M_q(i, j);
    }
    t.M_q(j, j) += chain.rotor_inertia[j];
  }
  if (level != DynamicsLevel::derivatives) return;

  // Exact dM_ij/dq_k (i <= j). Turning joint k moves bodies k..n rigidly with twist S_k, so
  // dS_i/dq_k = S_k x S_i for k < i (0 otherwise) and dIc/dq_k = S_k x* Ic - Ic S_k x for the
  // part of Ic that lies beyond joint k. Substituting into M_ij = S_i . Ic_j S_j and using
  // u . (m x* f) = (u x m) . f:
  //   k <= i      : everything M_ij involves moves rigidly, a scalar invariant: 0;
  //   i < k <= j  : (S_i x S_k) . Ic_j S_j;
  //   j < k       : (S_i x S_k) . Ic_k S_j + (S_j x S_k) . Ic_k S_i.
  // The rotor terms are constant and drop out.
  for (int k = 1; k < n; ++k)
    for (int j = 0; j < k; ++j) IS[k][j] = apply(t.composite[k], t.S[j]);
  std::array<std::array<Vector6d, kMaxJoints>, kMaxJoints> X;  // X[i][k] = S_i x S_k, i < k
  for (int i = 0; i < n; ++i)
    for (int k = i + 1; k < n; ++k) X[i][k] = cross_motion(t.S[i], t.S[k]);
  for (int k = 0; k < n; ++k) {
    JointMat& D = t.dM_q[k];
    D.resize(n, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i <= j; ++i) {
        double v = 0.0;
        if (k > j) {
          v = X[i][k].dot(IS[k][j]) + X[j][k].dot(IS[k][i]);
        } else if (k > i) {
          v = X[i][k].dot(IS[j][j]);
        }
        D(i, j) = v;
        D(j, i) = v;
      }
    }
  }
}

JointMat mass_matrix_dot(const ChainTerms& t, const JointVec& qdot) {
  assert(t.level == DynamicsLevel::derivatives);
  JointMat Md = JointMat::Zero(t.n, t.n);
  for (int i = 0; i < t.n; ++i) Md += qdot[i] * t.dM_q[i];
  return Md;
}

JointMat christoffel(const ChainTerms& t, const JointVec& a) {
  assert(t.level == DynamicsLevel::derivatives);
  // sum_i G_kij a_i splits into 1/2 (sum_i a_i dM/dq_i + W - W^T) with column j of W equal to
  // (dM/dq_j) a: the second Christoffel term is W_kj, the third (by symmetry of M) W_jk.
  JointMat W(t.n, t.n);
  for (int j = 0; j < t.n; ++j) W.col(j).noalias() = t.dM_q[j] * a;
  JointMat C = mass_matrix_dot(t, a);
  C += W;
  C -= W.transpose();
  C *= 0.5;
  return C;
}

}  // namespace ofc::systems
