#include "sensors/noise.hpp"

#include <cmath>

namespace ofc::sensors {

double GaussianNoise::uniform() {
  // Top 53 bits, shifted by half an ulp so that 0 and 1 are never returned.
  return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
}

double GaussianNoise::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {  // Marsaglia polar method: a point uniform in the unit disc, then a radial transform
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

}  // namespace ofc::sensors
