#pragma once
/// The one check of a body's inertia (Property 1 for one body) that scenario and robot files,
/// knobs and the rigid-body model share.
#include <Eigen/Cholesky>

#include "math/types.hpp"

namespace ofc {

/// Finite, symmetric (to 1e-12 relative) and positive definite (a Cholesky factor exists).
inline bool symmetric_positive_definite(const Matrix3d& I) {
  if (!I.allFinite() || (I - I.transpose()).norm() > 1e-12 * I.norm()) return false;
  return Eigen::LLT<Matrix3d>(I).info() == Eigen::Success;
}

}  // namespace ofc
