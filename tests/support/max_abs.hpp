#pragma once
/// The largest absolute entry of a matrix or matrix expression: the norm the model
/// cross-checks (KDL, finite differences) compare in.
#include <Eigen/Core>

namespace ofc::test {

template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

}  // namespace ofc::test
