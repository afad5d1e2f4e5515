// Sensors (docs/model.md §3): mid-tread quantisation, seeded Gaussian noise with the stated variance.
#include "sensors/sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ofc::sensors {
namespace {

TEST(Quantise, MidTreadStepsAndClamping) {
  // 12 bits over [-1, 1]: q = 2 / 4096. Zero is a level (mid-tread); values round to the
  // nearest level; beyond the range they clamp.
  const double q = 2.0 / 4096.0;
  EXPECT_EQ(quantise(0.0, 12, -1, 1), 0.0);
  EXPECT_EQ(quantise(0.49 * q, 12, -1, 1), 0.0);
  EXPECT_DOUBLE_EQ(quantise(0.51 * q, 12, -1, 1), q);
  EXPECT_DOUBLE_EQ(quantise(-1.7 * q, 12, -1, 1), -2 * q);
  EXPECT_EQ(quantise(1.5, 12, -1, 1), 1.0);
  EXPECT_EQ(quantise(-3.0, 12, -1, 1), -1.0);
  EXPECT_EQ(quantise(0.123456789, 0, -1, 1), 0.123456789);  // bits = 0: no quantiser
  // The error never exceeds half a step inside the range.
  for (double x = -0.999; x < 0.999; x += 0.00123) EXPECT_LE(std::abs(quantise(x, 12, -1, 1) - x), 0.5 * q + 1e-17);
}

TEST(GaussianNoise, GeneratorIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is 9981545732273789042.
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ull);
  // Our normal transform draws from that engine: same seed, same numbers; another seed, others.
  GaussianNoise a(5), b(5), c(6);
  for (int k = 0; k < 100; ++k) {
    const double x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(GaussianNoise, MomentsOfAStandardNormal) {
  // N = 200000 samples: the sample mean has std 1/sqrt(N) = 0.0022, the sample variance std
  // sqrt(2/N) = 0.0032, the fourth moment (3) std sqrt(96/N) = 0.022; 5 sigma bounds.
  GaussianNoise g(123);
  const int N = 200000;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int k = 0; k < N; ++k) {
    const double x = g.next();
    s1 += x, s2 += x * x, s4 += x * x * x * x;
  }
  EXPECT_NEAR(s1 / N, 0.0, 0.011);
  EXPECT_NEAR(s2 / N, 1.0, 0.016);
  EXPECT_NEAR(s4 / N, 3.0, 0.11);
}

TEST(Sensor, NoiseStdAndQuantisationPerChannel) {
  // Channel 0: noise only, sigma = 0.01; channel 1: 4 bits over [0, 8] (q = 0.5), no noise.
  Sensor s({{0.01, 0, -1, 1}, {0.0, 4, 0.0, 8.0}}, 9);
  const double y[2] = {0.3, 2.7};
  double sum = 0, sum2 = 0;
  const int N = 20000;
  for (int k = 0; k < N; ++k) {
    double m[2];
    s.measure(y, m);
    EXPECT_EQ(m[1], 2.5);
    sum += m[0] - 0.3, sum2 += (m[0] - 0.3) * (m[0] - 0.3);
  }
  EXPECT_NEAR(std::sqrt(sum2 / N), 0.01, 0.01 * 5 * std::sqrt(0.5 / N));  // std of the sample std: sigma / sqrt(2N)
  EXPECT_NEAR(sum / N, 0.0, 5 * 0.01 / std::sqrt(N));
}

}  // namespace
}  // namespace ofc::sensors
