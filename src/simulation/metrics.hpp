#pragma once
/// Run metrics of docs/reference/outputs.md: RMS and maximum of ||x~_d|| and of the stacked eps~_d over the logged
/// instants, and `chatter` = sqrt(mean over successive control samples of ||c_k - c_k-1||^2) of
/// the actuator command c; `final_pos`, `final_att` = ||x~_d|| and ||eps~_d|| at the last logged
/// instant (whether the run settled).
#include <cmath>
#include <limits>

#include "math/types.hpp"

namespace ofc::simulation {

struct Metrics {
  bool has_position = false;
  double rms_pos = 0.0, max_pos = 0.0;
  double rms_att = 0.0, max_att = 0.0;
  double chatter = 0.0;
  double final_pos = 0.0, final_att = 0.0;
  double max_command = 0.0;      ///< max over control samples of ||c_k||_inf (tune's max_command constraint)
  bool has_actuator = false;     ///< an `actuator` block: the two below are defined
  double saturated = 0.0;        ///< fraction of control samples with any channel clamped (limit or rate limit)
  double chatter_applied = 0.0;  ///< `chatter` of the applied commands c_0, c_1, .. (clamped, rate limited) in
                                 ///< the order they act; the zero before t_0 + d is not one of them
};

/// Accumulates the metrics sample by sample (no storage).
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(bool has_position) { m_.has_position = has_position; }
  /// One logged instant: ||x~_d|| and ||eps~_d||.
  void add_tracking(double pos_error_norm, double att_error_norm);
  /// One control sample's actuator command.
  void add_command(const double* c, int size);
  /// One control sample's applied command c_k (the sample's command after the clamp and the rate
  /// limit, whenever it acts) and whether the actuator changed any channel of it.
  void add_applied(const double* a, int size, bool clamped);
  Metrics result() const;

 private:
  Metrics m_;
  double sum_pos2_ = 0.0, sum_att2_ = 0.0, sum_dc2_ = 0.0;
  long n_rows_ = 0, n_diffs_ = 0;
  double c_prev_[kMaxP] = {};
  bool have_prev_ = false;
  double sum_da2_ = 0.0, a_prev_[kMaxP] = {};
  long n_applied_ = 0, n_clamped_ = 0;
};

}  // namespace ofc::simulation
