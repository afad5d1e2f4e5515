#pragma once
/// `ofc region`: how far the closed loop really converges, along directions of the initial
/// closed-loop state zeta(0) (33), beside Theorem 1's estimate Omega_rho (B15)-(B16).
///
/// zeta(0) = s d with d a unit vector of R^{4p} in the coordinates in which (B16) measures
/// ||zeta|| (sigma_d, e_d, sigma_e, e_e; tracking and estimation parts both), so a radius here and
/// Omega_rho's radius rho sqrt(c_m / c_M) are the same kind of number. A scale s converges when
/// the run from campaign::set_initial_zeta's state ends `ok` with ||x~_d||, ||eps~_d|| (final_pos,
/// final_att) and the estimation error ||e_e|| at t_final all below `tolerance`. Along each
/// direction the largest converging scale is bracketed by bisection on a log scale between
/// `min_scale` and the direction's ceiling min(max_scale, attitude limit |eps~| = 1), until
/// hi / lo <= 1 + resolution; the radius is lo (a scale that converged), and the reason kept is
/// that of hi (the smallest scale seen to fail). Bisection assumes the converging set is
/// star-shaped along each direction; where it is not, the radius is one boundary crossing.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scenario/assembly.hpp"

namespace ofc::campaign {

struct RegionOptions {
  double tolerance = 1e-2;   ///< on final ||x~_d|| [m], ||eps~_d|| and ||e_e|| at t_final
  double resolution = 0.05;  ///< relative: stop when hi / lo <= 1 + resolution
  double min_scale = 1e-3;   ///< smallest scale tried (must converge, else radius 0)
  double max_scale = 10.0;   ///< largest scale tried (a ceiling: `capped` when it converges)
  int jobs = 1;
  std::function<void()> on_run;            ///< progress: after each run, on a worker thread (must be thread-safe)
  std::function<void(long)> on_direction;  ///< progress: direction k done, on the calling thread, in order
};

/// One direction's answer.
struct RegionRadius {
  double radius = 0;    ///< largest scale found to converge (0: not even min_scale)
  bool capped = false;  ///< the ceiling itself converged (max_scale or |eps~| = 1)
  std::string reason;   ///< capped: which ceiling; else why the smallest failing scale failed
  int runs = 0;         ///< simulations made
};

/// Did the run from zeta(0) converge? `reason` says why not (empty when it did).
struct Convergence {
  bool converged = false;
  std::string reason;
};

Convergence converges_from(const scenario::Problem& problem, const scenario::Instance& instance, const std::vector<double>& zeta,
                           double tolerance);

/// `count` unit vectors of R^K, uniform on the sphere (normalised standard Gaussians from
/// sensors::GaussianNoise, so the same on every compiler), from `seed`.
std::vector<std::vector<double>> sphere_directions(int K, int count, std::uint64_t seed);

/// Unit directions in the plane of components i, j (0-based) at angles 2 pi k / count.
std::vector<std::vector<double>> slice_directions(int K, int i, int j, int count);

RegionRadius radius_along(const scenario::Problem& problem, const scenario::Instance& instance,
                          const std::vector<double>& direction, const RegionOptions& options);

/// radius_along for each direction on options.jobs threads; results in direction order, the
/// same for any number of threads. Stops starting new directions when `stop` is set (the
/// result is then shorter).
std::vector<RegionRadius> radii_along(const scenario::Problem& problem, const scenario::Instance& instance,
                                      const std::vector<std::vector<double>>& directions, const RegionOptions& options,
                                      const std::atomic<bool>& stop);

/// min / median (mean of the middle two for an even count) / max of the radii.
struct RadiusSummary {
  double min = 0, median = 0, max = 0;
};
RadiusSummary summarise(const std::vector<RegionRadius>& radii);

}  // namespace ofc::campaign
