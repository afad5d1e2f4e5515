// The noise stream is part of the contract (docs/model.md §3: the same scenario gives the same result with
// any compiler). The generator is std::mt19937_64, whose output the standard fixes; the uniform
// (53 top bits + half an ulp, in (0, 1)) and the normal transform (Marsaglia's polar method, u f
// first, then the spare v f) are written out in the README. Here the stream is recomputed from
// scratch: by a Mersenne Twister written out in this file (checked against the standard's value),
// by the documented transform, and against golden values computed by a separate Python
// implementation of the same three steps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sensors/noise.hpp"
#include "sensors/sensor.hpp"

namespace ofc::sensors {
namespace {

/// MT19937-64 as published by Matsumoto and Nishimura (mt19937-64.c), independent of <random>.
class ReferenceMt64 {
 public:
  explicit ReferenceMt64(std::uint64_t seed = 5489u) {
    mt_[0] = seed;
    for (int i = 1; i < kN; ++i) mt_[i] = 6364136223846793005ULL * (mt_[i - 1] ^ (mt_[i - 1] >> 62)) + i;
  }
  std::uint64_t operator()() {
    if (i_ >= kN) {
      for (int i = 0; i < kN; ++i) {
        const std::uint64_t x = (mt_[i] & 0xFFFFFFFF80000000ULL) | (mt_[(i + 1) % kN] & 0x7FFFFFFFULL);
        mt_[i] = mt_[(i + kM) % kN] ^ (x >> 1) ^ ((x & 1u) ? 0xB5026F5AA96619E9ULL : 0u);
      }
      i_ = 0;
    }
    std::uint64_t x = mt_[i_++];
    x ^= (x >> 29) & 0x5555555555555555ULL;
    x ^= (x << 17) & 0x71D67FFFEDA60000ULL;
    x ^= (x << 37) & 0xFFF7EEE000000000ULL;
    x ^= x >> 43;
    return x;
  }

 private:
  static constexpr int kN = 312, kM = 156;
  std::array<std::uint64_t, kN> mt_{};
  int i_ = kN;
};

/// The documented transform applied to raw 64-bit outputs: the first n standard normals.
template <class Engine>
std::vector<double> documented_normals(Engine& rng, int n) {
  std::vector<double> out;
  while (static_cast<int>(out.size()) < n) {
    double u, v, s;
    do {
      u = 2.0 * ((static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53) - 1.0;
      v = 2.0 * ((static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53) - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    out.push_back(u * f);
    out.push_back(v * f);
  }
  out.resize(n);
  return out;
}

TEST(NoiseStream, ReferenceTwisterIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-seeded mt19937_64 is 9981545732273789042; the
  // written-out twister reproduces it and the library's engine output for output, for two seeds.
  ReferenceMt64 ref;
  for (int k = 0; k < 9999; ++k) ref();
  EXPECT_EQ(ref(), 9981545732273789042ull);
  for (std::uint64_t seed : {0ull, 1ull, 123456789ull}) {
    ReferenceMt64 a(seed);
    std::mt19937_64 b(seed);
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(a(), b()) << "seed " << seed << " output " << k;
  }
}

TEST(NoiseStream, GaussianNoiseIsTheDocumentedTransformOfTheRawOutputs) {
  // Same arithmetic in the same order on the same 64-bit integers: bit-identical (EXPECT_EQ),
  // over 1000 normals (about 1270 raw outputs, with the polar method's rejections).
  for (std::uint64_t seed : {0ull, 1ull, 42ull}) {
    ReferenceMt64 rng(seed);
    const std::vector<double> expected = documented_normals(rng, 1000);
    GaussianNoise g(seed);
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(g.next(), expected[k]) << "seed " << seed << " sample " << k;
  }
}

TEST(NoiseStream, FirstSamplesMatchGoldenValuesFromAnIndependentImplementation) {
  // Printed (repr, 17 significant digits) by a Python implementation of mt19937-64 (checked
  // against 9981545732273789042) with the same uniform and polar transform, seeds 0 and 1. Python
  // used the platform's log and sqrt: sqrt is correctly rounded everywhere, log within an ulp or
  // so, which moves a sample by a few 1e-16 relative; 1e-15 relative asserted.
  const std::vector<std::pair<std::uint64_t, std::array<double, 6>>> golden = {
      {0,
       {-0.4813233719983676, 0.10191855551453802, 0.0649879533388655, -0.6806030325635434, 1.8863239328876757,
        -1.0961189116175771}},
      {1,
       {-0.039399956754155335, -0.38683176162104016, -0.24894784633514483, 0.6868236391793247, -0.054646852321371536,
        -0.7951462437094922}}};
  for (const auto& [seed, values] : golden) {
    GaussianNoise g(seed);
    for (double x : values) EXPECT_NEAR(g.next(), x, 1e-15 * std::abs(x)) << "seed " << seed;
  }
}

TEST(NoiseStream, SensorDrawsOneNormalPerNoisyChannelInChannelOrder) {
  // Three noisy channels, no quantiser, true value 0: the measurements are sigma_i times the
  // documented normals, channel by channel within a sample, sample after sample (exact: 0 + s n).
  const std::array<double, 3> sigma = {1e-3, 2.0, 0.5};
  Sensor s({{sigma[0], 0, -1, 1}, {sigma[1], 0, -1, 1}, {sigma[2], 0, -1, 1}}, 7);
  ReferenceMt64 rng(7);
  const std::vector<double> n = documented_normals(rng, 30);
  const double zero[3] = {0, 0, 0};
  for (int k = 0; k < 10; ++k) {
    double y[3];
    s.measure(zero, y);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(y[i], sigma[i] * n[3 * k + i]) << "sample " << k << " channel " << i;
  }
}

TEST(NoiseStream, BandLimitedWhiteNoiseHasVariancePOverTAndNoMemory) {
  // docs/model.md §3: a noise power spectral density P at period T gives independent samples of variance
  // P / T. N = 200000 samples of one channel (P = 1e-12, T = 5 ms: sigma = 1.41e-5). Statistical
  // bounds at ~4-5 standard deviations, so that a correct generator fails with probability < 1e-4
  // per check while a wrong scale (e.g. P instead of P / T, or sqrt(P T)) or a correlated stream
  // fails by orders of magnitude: mean std sigma / sqrt(N); variance std sigma^2 sqrt(2 / N);
  // the lag-j autocorrelation of white noise has std 1 / sqrt(N), bound 4.5 / sqrt(N) = 0.01.
  const double P = 1e-12, T = 0.005, sigma = std::sqrt(P / T);
  Sensor s({{sigma, 0, -1, 1}}, 11);
  const int N = 200000;
  std::vector<double> x(N);
  const double zero = 0.0;
  for (int k = 0; k < N; ++k) s.measure(&zero, &x[k]);
  double mean = 0;
  for (double v : x) mean += v;
  mean /= N;
  double var = 0;
  for (double v : x) var += (v - mean) * (v - mean);
  var /= N - 1;
  EXPECT_NEAR(mean, 0.0, 5 * sigma / std::sqrt(N));
  EXPECT_NEAR(var, P / T, 5 * (P / T) * std::sqrt(2.0 / N));
  for (int lag = 1; lag <= 5; ++lag) {
    double c = 0;
    for (int k = lag; k < N; ++k) c += (x[k] - mean) * (x[k - lag] - mean);
    const double rho = c / ((N - lag) * var);
    EXPECT_LT(std::abs(rho), 4.5 / std::sqrt(N)) << "lag " << lag;
  }
}

}  // namespace
}  // namespace ofc::sensors
