#pragma once
/// A measurement error trace for `simulate --measurement-error FILE` (docs/reference/certify.md):
/// values w_k added to the sensor's output at control sample k, after quantisation and before the
/// measured quaternion is re-normalised, so that a certificate's attaining sequence can be fed to
/// the full loop. Samples without a row get 0.
#include <cstddef>
#include <vector>

namespace ofc::simulation {

struct MeasurementErrorTrace {
  int channels = 0;            ///< values per row: the measurement's channels
  std::vector<long> samples;   ///< control sample index k of each row, strictly increasing
  std::vector<double> values;  ///< row-major, `channels` per row

  /// The row of sample k, or nullptr; `cursor` (start at 0) makes a run's lookups O(1) each,
  /// for k increasing.
  const double* at(long k, std::size_t& cursor) const {
    while (cursor < samples.size() && samples[cursor] < k) ++cursor;
    if (cursor < samples.size() && samples[cursor] == k) return values.data() + cursor * static_cast<std::size_t>(channels);
    return nullptr;
  }
};

}  // namespace ofc::simulation
