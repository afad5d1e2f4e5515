#pragma once
/// `margins` as a library call, shared by the CLI (src/cli/margins.cpp) and the Python module
/// (src/python/): the nominal run, each stress alone to the value at which the run stops meeting
/// the tracking bound (campaign::margins), and the linearisation's sampling-period and delay
/// limits beside them. The front ends validate their own arguments and print or convert the
/// report (io::margins_texts).
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/campaign_results.hpp"

namespace ofc::api {

struct MarginsRequest {
  double rms_factor = 2.0;
  int seeds = 3;  ///< the scenario's sensor seed and the next ones
  double resolution = 0.05;
  double max_factor = 64.0;
  std::optional<double> t_final;      ///< > 0: overrides simulation.t_final of every run
  std::vector<std::string> stresses;  ///< only these (campaign::parse_stress_choice); empty: all
  int jobs = 1;
};

class MarginsStudy {
 public:
  /// Builds the stressed scenario's options and makes the nominal run. Throws InputError.
  MarginsStudy(scenario::Scenario sc, const std::string& scenario_file, const MarginsRequest& request);

  const scenario::Scenario& scenario() const { return sc_; }
  const io::MarginsReport& report() const { return report_; }
  bool nominal_ok() const { return report_.nominal.status == "ok"; }
  std::size_t stress_count() const;

  /// Every stress (`on_step` after each value, any thread), then the linearised limits. False
  /// when `stop` cut it short (write nothing). Call only when nominal_ok().
  bool run(const std::atomic<bool>& stop, std::function<void(const std::string& stress, double value)> on_step = {});

 private:
  scenario::Scenario sc_;
  io::MarginsReport report_;
};

}  // namespace ofc::api
