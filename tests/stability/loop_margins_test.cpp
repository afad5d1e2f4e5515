// Classical, disk and exact delay margins of discrete loops against closed forms and independent
// routes: a double integrator with a PD law under ZOH (margins solved by hand), and the textbook
// loop L = 25 / (s^3 + 10 s^2 + 10 s + 10) discretised by ZOH here, whose continuous-time margins
// (gain 3.6 at 3.162 rad/s, phase 29.11 deg at 1.784 rad/s, delay 0.2847 s, disk 0.4581) the
// discrete ones approach as T -> 0.
//
// Deliberate breaks seen failing (each compiled into a copy of the library, 2026-12-24):
//  - z = -1 left out of the phase crossings: DoubleIntegratorPdUnderZoh (its gain margin is there);
//  - the phase margin's sign flipped, -(arg L + 180): DoubleIntegratorPdUnderZoh, DoubleIntegratorExact
//    (through the classical delay it is compared with), TextbookLoop;
//  - the gain crossing not refined, taken at the grid point after it (off by one): DoubleIntegratorPdUnderZoh,
//    TextbookLoop, RefinedResultsDoNotDependOnTheGrid;
//  - the phase crossing not refined (the grid point after it): RefinedResultsDoNotDependOnTheGrid;
//  - the skew's sign flipped in the disk's lower gain: DiskGeometry;
//  - the fractional delay's first piece Psi(r) without Phi(T - r): DoubleIntegratorExactDelayMargin.
#include "stability/loop_margins.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "stability/delay_margin_exact.hpp"
#include "stability/input_loop.hpp"

namespace ofc::stability {
namespace {

constexpr double kPi = 3.14159265358979323846;

ChannelMargins siso_margins(const DiscreteLoop& loop, int points, double skew = 0.0, double w_min = 1e-4) {
  return channel_margins([&](double w) { return response_at(loop, w)(0, 0); }, frequency_grid(loop.T, w_min, points),
                         std::nullopt, skew);
}

// ---- the double integrator x'' = u with u = -(kp x + kd v) held over each sample -------------------

constexpr double kT_di = 0.1, kKp = 1.0, kKd = 1.5;

DiscreteLoop double_integrator_loop() {
  DiscreteLoop L;
  L.A.resize(2, 2);
  L.A << 1, kT_di, 0, 1;
  L.B.resize(2, 1);
  L.B << kT_di * kT_di / 2, kT_di;
  L.C.resize(1, 2);
  L.C << kKp, kKd;
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.T = kT_di;
  return L;
}

/// L(z) = (a z + b) / (z - 1)^2 with a = kp T^2/2 + kd T, b = kp T^2/2 - kd T (by hand from the ZOH model).
std::complex<double> di_response(double theta) {
  const double a = kKp * kT_di * kT_di / 2 + kKd * kT_di, b = kKp * kT_di * kT_di / 2 - kKd * kT_di;
  const std::complex<double> z = std::polar(1.0, theta);
  return (a * z + b) / ((z - 1.0) * (z - 1.0));
}

TEST(LoopMargins, DoubleIntegratorPdUnderZohMatchesTheClosedForms) {
  const ChannelMargins m = siso_margins(double_integrator_loop(), 2000);
  // Jury on z^2 + (k a - 2) z + (1 + k b): stable iff k < 2 / (kd T) (the root at z = -1), for every k > 0 below.
  ASSERT_TRUE(m.gain_high.value);
  EXPECT_NEAR(*m.gain_high.value, 2.0 / (kKd * kT_di), 1e-9);
  EXPECT_NEAR(m.gain_high.frequency, kPi / kT_di, 1e-9);
  EXPECT_FALSE(m.gain_low.value);
  EXPECT_FALSE(m.gain_low.reason.empty());
  // |a z + b|^2 = |z - 1|^4 on z = e^{j theta}: 4 c^2 - (8 + 2ab) c + 4 - a^2 - b^2 = 0, c = cos theta.
  const double a = kKp * kT_di * kT_di / 2 + kKd * kT_di, b = kKp * kT_di * kT_di / 2 - kKd * kT_di;
  const double qa = 4, qb = -(8 + 2 * a * b), qc = 4 - a * a - b * b;
  double c = (-qb - std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  if (!(c >= -1 && c <= 1)) c = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  const double theta = std::acos(c), wc = theta / kT_di;
  // 180 deg + arg L = arg(a z + b) - theta (arg(z - 1) = (theta + pi)/2).
  const double pm = std::atan2(a * std::sin(theta), a * std::cos(theta) + b) - theta;
  ASSERT_EQ(m.gain_crossings.size(), 1u);
  ASSERT_TRUE(m.phase.value);
  EXPECT_NEAR(m.phase.frequency, wc, 1e-9 * wc);
  EXPECT_NEAR(*m.phase.value, pm * 180 / kPi, 1e-8);
  ASSERT_TRUE(m.delay.value);
  EXPECT_NEAR(*m.delay.value, pm / wc, 1e-9);
  // Disk margin: brute force over 2e6 points of theta (the peak's error O(dtheta^2) ~ 1e-12).
  double peak = 0;
  for (int k = 1; k <= 2000000; ++k) peak = std::max(peak, std::abs(1.0 / (1.0 + di_response(kPi * k / 2e6)) - 0.5));
  EXPECT_NEAR(m.disk_alpha, 1.0 / peak, 1e-8 / peak);
}

/// The double integrator with the command delayed by d = mT + r, by hand (x'' = c held in pieces):
/// state [x, v, in flight oldest first]; over [0, r) the oldest, over [r, T) the next (or this sample's).
double di_delayed_radius(double d) {
  const long m = static_cast<long>(std::floor(d / kT_di));
  const double r = d - m * kT_di, s = kT_di - r;
  const int nb = static_cast<int>(r > 0 ? m + 1 : m), n = 2 + nb;
  Eigen::MatrixXd seq = Eigen::MatrixXd::Zero(nb + 1, n);
  for (int i = 0; i < nb; ++i) seq(i, 2 + i) = 1;
  seq(nb, 0) = -kKp, seq(nb, 1) = -kKd;
  const Eigen::RowVectorXd a_old = r > 0 ? Eigen::RowVectorXd(seq.row(0)) : Eigen::RowVectorXd::Zero(n);
  const Eigen::RowVectorXd a_new = seq.row(r > 0 ? 1 : 0);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P(0, 0) = 1, P(0, 1) = kT_di, P(1, 1) = 1;
  P.row(0) += (r * r / 2 + r * s) * a_old + s * s / 2 * a_new;
  P.row(1) += r * a_old + s * a_new;
  for (int i = 0; i < nb; ++i) P.row(2 + i) = seq.row(i + 1);
  return Eigen::EigenSolver<Eigen::MatrixXd>(P).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(LoopMargins, DoubleIntegratorExactDelayMarginIsWhereTheHandModelsRadiusReachesOne) {
  InputSensitivity in;
  in.Ap.resize(2, 2);
  in.Ap << 0, 1, 0, 0;
  in.Bp.resize(2, 1);
  in.Bp << 0, 1;
  const DiscreteLoop L = double_integrator_loop();
  in.A = L.A, in.B = L.B, in.C = -L.C;
  in.plant_dim = in.loop_dim = 2;
  in.period = kT_di;
  const ExactDelayMargin e = exact_delay_margin(in);
  ASSERT_TRUE(e.extra);
  EXPECT_NEAR(e.radius_nominal, di_delayed_radius(0.0), 1e-12);
  // The crossing lies inside a sample (r > 0), where the two pieces of the held command matter.
  EXPECT_GT(std::fmod(*e.extra, kT_di), 1e-3 * kT_di);
  EXPECT_LT(di_delayed_radius(*e.extra * (1 - 1e-6)), 1.0);
  EXPECT_GT(di_delayed_radius(*e.extra * (1 + 1e-6)), 1.0);
  // Beside the classical estimate: of the same order, not equal (the sampled loop is not L e^{-jw tau}).
  const ChannelMargins m = siso_margins(L, 2000);
  EXPECT_NEAR(*e.extra, *m.delay.value, 0.5 * *m.delay.value);
}

// ---- the textbook loop ------------------------------------------------------------------------------

/// Continuous L(s) = 25 / (s^3 + 10 s^2 + 10 s + 10), controllable canonical form.
void textbook(Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C) {
  A.setZero(3, 3);
  A(0, 1) = 1, A(1, 2) = 1;
  A.row(2) << -10, -10, -10;
  B.setZero(3, 1);
  B(2, 0) = 1;
  C.setZero(1, 3);
  C(0, 0) = 25;
}

/// ZOH: exp([[A, B], [0, 0]] T) = [[Ad, Bd], [0, I]].
DiscreteLoop textbook_zoh(double T) {
  Eigen::MatrixXd A, B, C;
  textbook(A, B, C);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(4, 4);
  Z.topLeftCorner(3, 3) = A * T;
  Z.topRightCorner(3, 1) = B * T;
  const Eigen::MatrixXd E = Z.exp();
  DiscreteLoop L;
  L.A = E.topLeftCorner(3, 3);
  L.B = E.topRightCorner(3, 1);
  L.C = C;
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.T = T;
  return L;
}

struct TextbookErrors {
  double gm, wpc, pm, wgc, dm, disk, exact;
};

TextbookErrors textbook_errors(double T, double T_exact) {
  const ChannelMargins m = siso_margins(textbook_zoh(T), 3000);
  EXPECT_TRUE(m.gain_high.value && m.phase.value && m.delay.value);
  EXPECT_FALSE(m.gain_low.value);  // the stable open loop: no phase crossing with |L| > 1
  // The loop as plant (L's states) and unity negative feedback c = -y, for the exact delay margin.
  InputSensitivity in;
  Eigen::MatrixXd A, B, C;
  textbook(A, B, C);
  const DiscreteLoop d = textbook_zoh(T_exact);
  in.Ap = A, in.Bp = B, in.A = d.A, in.B = d.B, in.C = -C;
  in.plant_dim = in.loop_dim = 3;
  in.period = T_exact;
  const ExactDelayMargin e = exact_delay_margin(in, 40.0);
  EXPECT_TRUE(e.extra);
  return {std::abs(*m.gain_high.value / 3.6 - 1),
          std::abs(m.gain_high.frequency / std::sqrt(10.0) - 1),
          std::abs(*m.phase.value / 29.11 - 1),
          std::abs(m.phase.frequency / 1.784 - 1),
          std::abs(*m.delay.value / 0.2847 - 1),
          std::abs(m.disk_alpha / 0.4581 - 1),
          std::abs((e.extra.value_or(0) + T_exact / 2) / 0.2847 - 1)};
}

TEST(LoopMargins, TextbookLoopApproachesItsContinuousMarginsAsTShrinks) {
  // The continuous values are given to 4 digits (relative 2e-4 at most); ZOH adds a lag of about
  // w T / 2, so at T = 1 ms the discrete margins differ by O(1e-3) relative: tolerance 3e-3, and a
  // few percent wrong in any margin fails. At T = 10 ms the lag is ten times larger: the errors must shrink.
  // The exact delay margin costs eigenvalues of 3 + d/T states per delay tried: at T = 10 ms and
  // 20 ms, where the sampled loop's margin is the continuous one less the hold's T/2 to O(T^2).
  const TextbookErrors fine = textbook_errors(1e-3, 1e-2), coarse = textbook_errors(1e-2, 2e-2);
  const char* names[] = {"gain margin", "its frequency", "phase margin", "its frequency", "delay margin", "disk margin"};
  const double errs[] = {fine.gm, fine.wpc, fine.pm, fine.wgc, fine.dm, fine.disk};
  // The gain margin is the most sensitive to the hold's lag: the continuous loop with e^{-s T/2}
  // has its phase crossing at 3.1552 rad/s and a gain margin of 3.5821, 0.50% below 3.6 (measured
  // here: 0.497%), so its tolerance is 6e-3; the other five 3e-3.
  for (int k = 0; k < 6; ++k) EXPECT_LT(errs[k], k == 0 ? 6e-3 : 3e-3) << names[k];
  // The exact delay margin at T = 10 ms, corrected by the hold's T/2: O(T^2) = 1e-4 s^2 left, a
  // relative 5e-3 at most (measured 5.0e-3 with the tolerance 3e-3, hence 8e-3; at T = 20 ms 4x that).
  EXPECT_LT(fine.exact, 8e-3);
  EXPECT_LT(fine.pm, coarse.pm);
  EXPECT_LT(fine.dm, coarse.dm);
  EXPECT_LT(fine.exact, coarse.exact);
}

TEST(LoopMargins, RefinedResultsDoNotDependOnTheGrid) {
  for (const DiscreteLoop& L : {textbook_zoh(1e-2), double_integrator_loop()}) {
    const ChannelMargins a = siso_margins(L, 200), b = siso_margins(L, 8000);
    auto same = [](const MarginValue& x, const MarginValue& y) {
      ASSERT_EQ(x.value.has_value(), y.value.has_value());
      if (!x.value) return;
      EXPECT_NEAR(*x.value, *y.value, 1e-6 * std::abs(*y.value));
      EXPECT_NEAR(x.frequency, y.frequency, 1e-6 * y.frequency);
    };
    same(a.gain_low, b.gain_low);
    same(a.gain_high, b.gain_high);
    same(a.phase, b.phase);
    same(a.delay, b.delay);
    EXPECT_NEAR(a.disk_alpha, b.disk_alpha, 1e-6 * b.disk_alpha);
    EXPECT_NEAR(a.disk_frequency, b.disk_frequency, 1e-4 * b.disk_frequency);  // a flat peak: w to sqrt(eps)
  }
}

TEST(LoopMargins, DiskGeometryOfTheStandardFamily) {
  // sigma = 0: gains [(2 - a)/(2 + a), (2 + a)/(2 - a)], phase 2 atan(a / 2) (Seiler, Packard, Gahinet 2020).
  const double a = 0.4581;
  const DiskGeometry g = disk_geometry(a, 0.0);
  EXPECT_NEAR(g.gain_min, (2 - a) / (2 + a), 1e-15);
  EXPECT_NEAR(*g.gain_max, (2 + a) / (2 - a), 1e-14);
  EXPECT_NEAR(g.phase, 2 * std::atan(a / 2) * 180 / kPi, 1e-12);
  // sigma = 1: f = 1 / (1 - delta): gains [1/(1 + a), 1/(1 - a)]; sigma = -1: f = 1 + delta: [1 - a, 1 + a].
  const DiskGeometry up = disk_geometry(a, 1.0), down = disk_geometry(a, -1.0);
  EXPECT_NEAR(up.gain_min, 1 / (1 + a), 1e-15);
  EXPECT_NEAR(*up.gain_max, 1 / (1 - a), 1e-14);
  EXPECT_NEAR(down.gain_min, 1 - a, 1e-15);
  EXPECT_NEAR(*down.gain_max, 1 + a, 1e-14);
  // sigma = -1: the phase where |e^{j phi} - 1| = a, 2 asin(a / 2).
  EXPECT_NEAR(down.phase, 2 * std::asin(a / 2) * 180 / kPi, 1e-10);
  EXPECT_FALSE(disk_geometry(1.5, 1.0).gain_max);  // 1 / (1 - delta) with |delta| up to 1.5 reaches infinity
}

}  // namespace
}  // namespace ofc::stability
