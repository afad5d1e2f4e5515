#pragma once
/// Linear-algebra types of ofc.
///
/// The class R^n x SO(3)^l has p = n + 3l velocity coordinates, known only at run time. The
/// generic vectors and matrices are Eigen types with a dynamic size and a fixed *maximum* size,
/// so that they live on the stack: the per-sample controller step and the RHS never touch the
/// heap. kMaxP bounds p (4 translating bodies, 8 attitude-only bodies, or the 6-DOF arm).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ofc {

inline constexpr int kMaxP = 24;      ///< largest p = n + 3l supported
inline constexpr int kMaxL = 8;       ///< largest number of attitude bodies l
inline constexpr int kMaxState = 64;  ///< largest plant-state size (coordinates + velocities)

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxP, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxP, kMaxP>;
using StateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxState, 1>;

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

}  // namespace ofc
