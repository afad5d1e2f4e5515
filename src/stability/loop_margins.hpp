#pragma once
/// Classical and disk margins of one scalar discrete return ratio L(e^{j w T}), w in (0, pi/T]
/// (docs/reference/loop.md), the loop closed by negative feedback and stable as given:
///  - gain margins: the factors k < 1 (low) and k > 1 (high) nearest 1 at which 1 + k L has a
///    zero on the unit circle, i.e. -1/k = L at a phase crossing (L real negative), from the
///    crossings inside the grid (Im L changes sign with Re L < 0) and the two ends where L is
///    real (z = -1 at w = pi/T; z = 1 when L is finite there);
///  - phase margin: 180 deg + arg L at the gain crossing (|L| = 1) with the smallest |margin|;
///  - classical delay margin: the minimum over all gain crossings w_c of PM_c / w_c, PM_c in
///    [0, 2 pi): the smallest continuous delay e^{-j w tau} that moves a crossing onto -1 (an
///    estimate for a sampled loop: the exact one is delay_margin_exact.hpp);
///  - disk margin for skew sigma: alpha = 1 / max_w |S + (sigma - 1)/2|, S = 1 / (1 + L); the loop
///    stays stable for every factor (1 + (1 - sigma)/2 delta) / (1 - (1 + sigma)/2 delta),
///    |delta| < alpha, which includes the gains [gamma_min, gamma_max] and the phases +/- phi.
/// Every crossing found between grid points is refined by bisection to 1e-13 relative in w, and the
/// disk peak by golden-section search between the grid points beside the largest local maxima,
/// so that the margins do not depend on the grid once it resolves the crossings.
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ofc::stability {

/// Log-spaced frequencies [rad/s] from w_min to pi/T (the last exactly pi/T), `points` of them.
std::vector<double> frequency_grid(double T, double w_min, int points);

/// The disk of skew sigma and size alpha (|sigma| <= 1): its gain interval and phase.
struct DiskGeometry {
  double gain_min = 0;
  std::optional<double> gain_max;  ///< none: the disk contains every gain above gain_min
  double phase = 0;                ///< [deg] in [0, 180]
};
DiskGeometry disk_geometry(double alpha, double skew);

/// A margin value, or why there is none.
struct MarginValue {
  std::optional<double> value;
  double frequency = 0;  ///< [rad/s] where it is attained
  std::string reason;    ///< when there is no value
};

struct ChannelMargins {
  MarginValue gain_low, gain_high;                           ///< factors
  MarginValue phase;                                         ///< [deg]
  MarginValue delay;                                         ///< [s]
  double disk_alpha = 0, disk_frequency = 0, disk_peak = 0;  ///< disk_peak = max |S + (sigma - 1)/2|
  DiskGeometry disk;
  std::vector<double> gain_crossings;   ///< [rad/s] |L| = 1
  std::vector<double> phase_crossings;  ///< [rad/s] L real negative (the ends included)
};

using ScalarResponse = std::function<std::complex<double>(double w)>;

/// The margins of L over `grid` (frequency_grid's, ascending, ending at pi/T), with L(z = 1)
/// `at_dc` when finite (nullopt: a pole at z = 1, L unbounded as w -> 0).
ChannelMargins channel_margins(const ScalarResponse& L, const std::vector<double>& grid,
                               std::optional<std::complex<double>> at_dc, double skew);

/// Brent-free helpers shared with the all-channel disk margin: the argmax of a function of w on
/// [a, b] by golden-section search to a relative 1e-10 in w.
double golden_maximum(const std::function<double(double)>& f, double a, double b);

}  // namespace ofc::stability
