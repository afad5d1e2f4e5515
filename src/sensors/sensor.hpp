#pragma once
/// Measurement of the plant's coordinates y, channel by channel (docs/model.md §3):
///   y_meas = quantise(y + n),  n ~ N(0, sigma^2), sigma^2 = P / T for a noise power spectral
///   density P at sampling period T (a band-limited white-noise block), or a given sigma;
///   quantise(x) = lo + round((x - lo) / q) q clamped to [lo, hi], q = (hi - lo) / 2^bits (mid-tread).
#include <cstdint>
#include <vector>

#include "sensors/noise.hpp"

namespace ofc::sensors {

struct ChannelSpec {
  double noise_std = 0.0;  ///< [channel unit] standard deviation per sample; 0 = no noise
  int bits = 0;            ///< 0 = no quantisation
  double lo = -1.0, hi = 1.0;
};

/// Mid-tread quantiser with clamping.
double quantise(double x, int bits, double lo, double hi);

class Sensor {
 public:
  Sensor(std::vector<ChannelSpec> channels, std::uint64_t seed);
  int channel_count() const { return static_cast<int>(channels_.size()); }
  const ChannelSpec& channel(int i) const { return channels_[i]; }
  /// One sample of every channel, in channel order (the noise sequence is part of the contract).
  void measure(const double* y_true, double* y_meas);

 private:
  std::vector<ChannelSpec> channels_;
  GaussianNoise noise_;
};

}  // namespace ofc::sensors
