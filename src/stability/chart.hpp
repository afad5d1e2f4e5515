#pragma once
/// The chart of the closed loop's state manifold and the central-difference Jacobian in it, shared
/// by the linearisation (linearisation.cpp) and the noise prediction along the motion
/// (noise_prediction.cpp). Internal to src/stability.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "math/quaternion.hpp"

namespace ofc::stability::detail {

inline Quaternion quaternion_at(const double* w) { return Quaternion::from_vector(Eigen::Map<const Eigen::Vector4d>(w)); }

/// Exp: the unit quaternion of the rotation vector d, {cos(|d|/2), sin(|d|/2) d/|d|}.
inline Quaternion exp_map(const Vector3d& d) {
  const double a = d.norm();
  if (a == 0.0) return Quaternion::identity();
  return {std::cos(0.5 * a), std::sin(0.5 * a) / a * d};
}

/// Log: the rotation vector of q, taken in the hemisphere eta >= 0.
inline Vector3d log_map(Quaternion q) {
  if (q.eta < 0.0) q = -q;
  const double n = q.eps.norm();
  if (n == 0.0) return Vector3d::Zero();
  return 2.0 * std::atan2(n, q.eta) / n * q.eps;
}

/// A chart of w = [s; xc] about a base point w0: Euclidean coordinates, except that each unit
/// quaternion block Q (4 entries) has the 3 coordinates d of Q = Q0 * Exp(d).
class Chart {
 public:
  Chart(int size, std::vector<int> quaternion_offsets) : size_(size), q_(std::move(quaternion_offsets)) {
    std::sort(q_.begin(), q_.end());
    dim_ = size_ - static_cast<int>(q_.size());
  }
  int dim() const { return dim_; }

  void retract(const double* w0, const Eigen::VectorXd& d, double* w) const {
    walk([&](int i, int k) { w[i] = w0[i] + d(k); },
         [&](int i, int k) {
           const Quaternion Q = quaternion_at(w0 + i) * exp_map(d.segment<3>(k));
           Eigen::Map<Eigen::Vector4d>(w + i) = Q.to_vector();
         });
  }
  Eigen::VectorXd local(const double* w0, const double* w) const {
    Eigen::VectorXd d(dim_);
    walk([&](int i, int k) { d(k) = w[i] - w0[i]; },
         [&](int i, int k) { d.segment<3>(k) = log_map(quaternion_at(w0 + i).inverse() * quaternion_at(w + i).normalized()); });
    return d;
  }
  /// The chart velocity at w0 of a state moving with w_dot at a point near w0: d_dot = 2 vec(Q0^-1 * Q_dot),
  /// the body-frame rate. Used only where w_dot = O(|w - w0|) (about an equilibrium), so that
  /// evaluating the chart's derivative at w0 rather than at w costs O(|w - w0|^2), which the
  /// central difference cancels.
  Eigen::VectorXd rate(const double* w0, const double* w_dot) const {
    Eigen::VectorXd d(dim_);
    walk([&](int i, int k) { d(k) = w_dot[i]; },
         [&](int i, int k) { d.segment<3>(k) = 2.0 * (quaternion_at(w0 + i).inverse() * quaternion_at(w_dot + i)).eps; });
    return d;
  }

 private:
  template <class Euclidean, class Rotation>
  void walk(Euclidean euclidean, Rotation rotation) const {
    std::size_t next = 0;
    for (int i = 0, k = 0; i < size_;) {
      if (next < q_.size() && q_[next] == i) {
        rotation(i, k);
        i += 4, k += 3, ++next;
      } else {
        euclidean(i, k);
        ++i, ++k;
      }
    }
  }
  int size_, dim_;
  std::vector<int> q_;
};

/// Central differences of a map from the chart at w0: column j = (g(w0 + h e_j) - g(w0 - h e_j)) / 2h.
/// (g may have any number of rows.)
template <class Map>
Eigen::MatrixXd jacobian(const Chart& chart, const std::vector<double>& w0, double h, Map&& g) {
  const int m = chart.dim();
  Eigen::MatrixXd J;
  std::vector<double> wp(w0.size()), wm(w0.size());
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd d = Eigen::VectorXd::Unit(m, j) * h;
    chart.retract(w0.data(), d, wp.data());
    chart.retract(w0.data(), -d, wm.data());
    const Eigen::VectorXd col = (g(wp) - g(wm)) / (2.0 * h);
    if (j == 0) J.resize(col.size(), m);
    J.col(j) = col;
  }
  return J;
}

}  // namespace ofc::stability::detail
