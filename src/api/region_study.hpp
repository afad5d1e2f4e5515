#pragma once
/// `region` as a library call, shared by the CLI (src/cli/region.cpp) and the Python module
/// (src/python/): the scenario's problem built once, Theorem 1's Omega_rho (B15)-(B16) beside it,
/// the seeded directions of zeta(0) (33), then the radii along them and along a 2-D slice
/// (campaign::radii_along). The front ends validate their own arguments and print or convert
/// the report (io::region_texts).
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "io/campaign_results.hpp"
#include "scenario/assembly.hpp"

namespace ofc::api {

struct RegionRequest {
  int directions = 16;
  std::optional<std::uint64_t> seed;  ///< default: the scenario's sensor.seed
  double tolerance = 1e-2, resolution = 0.05, min_scale = 1e-3, max_scale = 10.0;
  std::optional<double> t_final;  ///< > 0: overrides simulation.t_final of every run
  int slice_directions = 16;      ///< 0: no slice
  int jobs = 1;
};

class RegionStudy {
 public:
  /// Throws InputError for a scenario that is not output feedback or cannot be built.
  RegionStudy(scenario::Scenario sc, const std::string& scenario_file, const RegionRequest& request);

  /// 4p: the dimension of zeta, for the front end's check of a slice's components.
  int dimension() const { return static_cast<int>(report_.labels.size()); }
  /// The slice's components, 0-based, distinct and below dimension() (the front end checks them);
  /// default: e_d[1] against sigma_d[1].
  void set_slice(int i, int j) { report_.slice_i = i, report_.slice_j = j; }
  double t_final() const { return instance_.options.t_final; }
  const scenario::Scenario& scenario() const { return sc_; }
  const io::RegionReport& report() const { return report_; }

  /// The directions, then the slice (`on_slice` when it starts). `on_run` after every run (any
  /// thread), `on_direction` after every direction (the calling thread). False when `stop` cut
  /// it short (the report is then incomplete: write nothing).
  bool run(const std::atomic<bool>& stop, std::function<void()> on_run = {}, std::function<void(long)> on_direction = {},
           const std::function<void()>& on_slice = {});

 private:
  scenario::Scenario sc_;
  scenario::Problem problem_;
  scenario::Instance instance_;
  int slice_directions_ = 0;
  io::RegionReport report_;
};

}  // namespace ofc::api
