#include "stability/loop_margins.hpp"

#include <algorithm>
#include <cmath>

namespace ofc::stability {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The root of g in [a, b] (g(a), g(b) of opposite signs) by bisection to 1e-13 relative in w:
/// g is smooth but may be steep, and bisection cannot leave the bracket.
double bisect(const std::function<double(double)>& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 200 && b - a > 1e-13 * b; ++i) {
    const double m = 0.5 * (a + b), gm = g(m);
    if ((gm < 0) == (ga < 0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

std::vector<double> frequency_grid(double T, double w_min, int points) {
  const double w_max = kPi / T;
  std::vector<double> w(std::max(points, 2));
  const double a = std::log(w_min), b = std::log(w_max);
  for (std::size_t k = 0; k < w.size(); ++k)
    w[k] = std::exp(a + (b - a) * static_cast<double>(k) / static_cast<double>(w.size() - 1));
  w.back() = w_max;
  return w;
}

DiskGeometry disk_geometry(double alpha, double sigma) {
  DiskGeometry g;
  g.gain_min = std::max(0.0, (2.0 - alpha * (1.0 - sigma)) / (2.0 + alpha * (1.0 + sigma)));
  const double den = 2.0 - alpha * (1.0 + sigma);
  if (den > 0) g.gain_max = (2.0 + alpha * (1.0 - sigma)) / den;
  // |delta(e^{j phi})|^2 = 8 (1 - cos phi) / ((1 - s)^2 + (1 + s)^2 + 2 (1 - s^2) cos phi) grows with
  // phi on [0, pi] for |s| <= 1; it equals alpha^2 at cos phi = (4 - a^2 (1 + s^2)) / (4 + a^2 (1 - s^2)).
  const double a2 = alpha * alpha;
  const double c = (4.0 - a2 * (1.0 + sigma * sigma)) / (4.0 + a2 * (1.0 - sigma * sigma));
  g.phase = c <= -1.0 ? 180.0 : std::acos(std::min(1.0, c)) * 180.0 / kPi;
  return g;
}

double golden_maximum(const std::function<double(double)>& f, double a, double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 200 && b - a > 1e-10 * b; ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2, f1 = f2;
      x2 = a + r * (b - a), f2 = f(x2);
    } else {
      b = x2;
      x2 = x1, f2 = f1;
      x1 = b - r * (b - a), f1 = f(x1);
    }
  }
  // The ends are candidates too (a peak at pi/T, where the response is real and turns back).
  double best = f1 >= f2 ? x1 : x2, fb = std::max(f1, f2);
  if (f(a) > fb) best = a, fb = f(a);
  if (f(b) > fb) best = b;
  return best;
}

ChannelMargins channel_margins(const ScalarResponse& L, const std::vector<double>& w, std::optional<std::complex<double>> at_dc,
                               double sigma) {
  ChannelMargins m;
  const std::size_t N = w.size();
  std::vector<std::complex<double>> g(N);
  for (std::size_t k = 0; k < N; ++k) g[k] = L(w[k]);
  g.back() = {g.back().real(), 0.0};  // z = -1: L is real (a real state space)

  // Phase crossings: L real negative. Inside the grid where Im L changes sign on Re L < 0; at the
  // ends where L is real.
  std::vector<std::pair<double, double>> critical;  // (frequency, gain factor -1/L)
  auto add_phase = [&](double wc, double re) {
    if (!(re < 0) || !std::isfinite(re)) return;
    m.phase_crossings.push_back(wc);
    critical.emplace_back(wc, -1.0 / re);
  };
  if (at_dc && std::isfinite(std::abs(*at_dc))) add_phase(0.0, at_dc->real());
  for (std::size_t k = 0; k + 1 < N; ++k) {
    if (!(g[k].imag() * g[k + 1].imag() < 0)) continue;
    const double wc = bisect([&](double x) { return L(x).imag(); }, w[k], w[k + 1]);
    const std::complex<double> lc = L(wc);
    // A sign change through a pole (|L| large on both sides) is not a crossing: at the root |L| is finite.
    if (std::abs(lc) < 1e3 * std::max(std::abs(g[k]), std::abs(g[k + 1]))) add_phase(wc, lc.real());
  }
  add_phase(w.back(), g.back().real());
  m.gain_low.reason = "no phase crossing with |L| > 1: the loop stays stable as the gain goes down to 0";
  m.gain_high.reason = "no phase crossing with |L| < 1: the loop stays stable as the gain grows without bound";
  for (const auto& [wc, k] : critical) {
    if (k < 1.0 && (!m.gain_low.value || k > *m.gain_low.value)) m.gain_low = {k, wc, {}};
    if (k > 1.0 && (!m.gain_high.value || k < *m.gain_high.value)) m.gain_high = {k, wc, {}};
  }

  // Gain crossings |L| = 1, phase and delay margins.
  for (std::size_t k = 0; k + 1 < N; ++k) {
    const double a = std::abs(g[k]) - 1.0, b = std::abs(g[k + 1]) - 1.0;
    if (a == 0.0) m.gain_crossings.push_back(w[k]);
    else if (a * b < 0)
      m.gain_crossings.push_back(bisect([&](double x) { return std::log(std::abs(L(x))); }, w[k], w[k + 1]));
  }
  if (std::abs(g.back()) == 1.0) m.gain_crossings.push_back(w.back());
  if (m.gain_crossings.empty()) {
    // Two whole literals, not a concatenation: gcc 12's -Warray-bounds false positive on
    // std::string operator+ (the same as the test targets turn off) fails the -Werror build.
    m.phase.reason = std::abs(g.front()) > 1.0 ? "no gain crossing (|L| > 1 over the whole band (0, pi/T])"
                                               : "no gain crossing (|L| < 1 over the whole band (0, pi/T])";
    m.delay.reason = m.phase.reason;
  }
  for (double wc : m.gain_crossings) {
    const double arg = std::arg(L(wc));  // (-pi, pi]
    double pm = arg + kPi;               // (0, 2 pi]
    if (pm > kPi) pm -= 2.0 * kPi;       // (-pi, pi]
    if (!m.phase.value || std::abs(pm * 180.0 / kPi) < std::abs(*m.phase.value)) m.phase = {pm * 180.0 / kPi, wc, {}};
    const double lag = pm < 0 ? pm + 2.0 * kPi : pm;  // the phase a delay must add, in [0, 2 pi)
    const double tau = lag / wc;
    if (!m.delay.value || tau < *m.delay.value) m.delay = {tau, wc, {}};
  }

  // Disk margin: the peak of |S + (sigma - 1)/2| on the grid, refined about the three largest local maxima.
  auto disk = [&](double x) { return std::abs(1.0 / (1.0 + L(x)) + 0.5 * (sigma - 1.0)); };
  std::vector<double> d(N);
  for (std::size_t k = 0; k < N; ++k) d[k] = std::abs(1.0 / (1.0 + g[k]) + 0.5 * (sigma - 1.0));
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < N; ++k)
    if ((k == 0 || d[k] >= d[k - 1]) && (k + 1 == N || d[k] >= d[k + 1])) peaks.push_back(k);
  std::sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
  if (peaks.size() > 3) peaks.resize(3);
  m.disk_peak = -1;
  for (std::size_t k : peaks) {
    const double x = golden_maximum(disk, w[k == 0 ? 0 : k - 1], w[std::min(N - 1, k + 1)]);
    const double v = x == w.back() ? d.back() : disk(x);
    if (v > m.disk_peak) m.disk_peak = v, m.disk_frequency = x;
  }
  m.disk_alpha = 1.0 / m.disk_peak;
  m.disk = disk_geometry(m.disk_alpha, sigma);
  return m;
}

}  // namespace ofc::stability
