#pragma once
/// Reproducible random inputs for tests: std::mt19937_64 (its sequence is fixed by the standard)
/// with written-out transforms, so that every compiler draws the same test points.
#include <random>

#include "math/quaternion.hpp"

namespace ofc::test {

class Random {
 public:
  explicit Random(std::uint64_t seed = 42) : rng_(seed) {}
  double uniform(double lo = -1.0, double hi = 1.0) { return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53); }
  Vector3d vector3(double scale = 1.0) { return scale * Vector3d(uniform(), uniform(), uniform()); }
  Quaternion quaternion() {
    Eigen::Vector4d v;
    do v = Eigen::Vector4d(uniform(), uniform(), uniform(), uniform());
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return Quaternion::from_vector(v.normalized());
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace ofc::test
