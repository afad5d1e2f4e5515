#include "sensors/sensor.hpp"

#include <algorithm>
#include <cmath>

namespace ofc::sensors {

double quantise(double x, int bits, double lo, double hi) {
  if (bits <= 0) return x;
  const double q = (hi - lo) / std::ldexp(1.0, bits);
  return std::clamp(lo + std::round((x - lo) / q) * q, lo, hi);
}

Sensor::Sensor(std::vector<ChannelSpec> channels, std::uint64_t seed) : channels_(std::move(channels)), noise_(seed) {}

void Sensor::measure(const double* y_true, double* y_meas) {
  for (int i = 0; i < channel_count(); ++i) {
    const ChannelSpec& c = channels_[i];
    const double n = c.noise_std > 0.0 ? c.noise_std * noise_.next() : 0.0;
    y_meas[i] = quantise(y_true[i] + n, c.bits, c.lo, c.hi);
  }
}

}  // namespace ofc::sensors
