#pragma once
/// Seeded Gaussian white noise that gives the same numbers with every compiler.
///
/// std::mt19937_64's output sequence is fixed by the C++ standard, but std::normal_distribution's
/// algorithm is not (libstdc++ and libc++ differ), so the uniform and normal transforms are
/// written out here: 53-bit uniforms in (0, 1) and Marsaglia's polar method.
#include <cstdint>
#include <random>

namespace ofc::sensors {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : rng_(seed) {}
  /// A standard normal sample.
  double next();
  /// A uniform sample in the open interval (0, 1).
  double uniform();

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace ofc::sensors
