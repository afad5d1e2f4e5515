#pragma once
/// Spatial (Plücker) vectors in base-frame coordinates about the base origin, Featherstone's
/// notation: motion [w; v], force [n; f]. Shared by the chain algorithms (crba.cpp, rnea.cpp,
/// aba.cpp). Hand-written rather than taken from a library:
/// these five lines of algebra are all ofc needs, and Pinocchio or RBDL would be a dependency for
/// them (KDL, which Debian has, is the tests' independent oracle and must stay independent).
#include "math/eigen_order.hpp"
#include "math/types.hpp"

namespace ofc::systems {

/// Rigid-body inertia about the BASE origin, in base-frame axes: mass, first moment h = m c and
/// the rotational inertia Ibar about the origin. Adding two of them gives the composite body.
struct LinkSpatialInertia {
  double m = 0.0;                    ///< [kg]
  Vector3d h = Vector3d::Zero();     ///< m * centre of mass [kg m]
  Matrix3d Ibar = Matrix3d::Zero();  ///< inertia about the base origin [kg m^2]
};

inline LinkSpatialInertia operator+(const LinkSpatialInertia& a, const LinkSpatialInertia& b) {
  return LinkSpatialInertia{a.m + b.m, a.h + b.h, a.Ibar + b.Ibar};
}

namespace plucker {

inline Vector6d spatial(const Vector3d& top, const Vector3d& bottom) {
  Vector6d s;
  s.head<3>() = top;
  s.tail<3>() = bottom;
  return s;
}

/// I s for a motion vector s = [w; v]: [Ibar w + h x v; m v - h x w].
inline Vector6d apply(const LinkSpatialInertia& I, const Vector6d& s) {
  const Vector3d w = s.head<3>();
  const Vector3d v = s.tail<3>();
  return spatial(eigen_order::mul(I.Ibar, w) + I.h.cross(v), I.m * v - I.h.cross(w));  // Ibar w: Eigen's bits, inlined
}

/// Motion cross product a x b (the derivative of b carried by motion a).
inline Vector6d cross_motion(const Vector6d& a, const Vector6d& b) {
  const Vector3d aw = a.head<3>();
  const Vector3d av = a.tail<3>();
  const Vector3d bw = b.head<3>();
  const Vector3d bv = b.tail<3>();
  return spatial(aw.cross(bw), aw.cross(bv) + av.cross(bw));
}

/// Force cross product v x* f.
inline Vector6d cross_force(const Vector6d& v, const Vector6d& f) {
  const Vector3d w = v.head<3>();
  const Vector3d u = v.tail<3>();
  const Vector3d n = f.head<3>();
  const Vector3d fl = f.tail<3>();
  return spatial(w.cross(n) + u.cross(fl), w.cross(fl));
}

}  // namespace plucker
}  // namespace ofc::systems
