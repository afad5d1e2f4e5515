#pragma once
/// The runs of a sweep, by index, without materialising them: run i is parameter set
/// point(i) = i / seeds, replicated once per seed (i % seeds), docs/reference/sweep.md. A grid's point p is read
/// off p in the mixed radix of the value lists (last key fastest); Monte Carlo draws are made
/// once at construction from their seed, in run order and then in the file's parameter order,
/// with the compiler-independent generator of the sensors (mt19937_64 + written-out transforms).
#include <string>
#include <vector>

#include "campaign/sweep_spec.hpp"

namespace ofc::campaign {

class SweepPlan {
 public:
  explicit SweepPlan(const SweepSpec& spec);

  long point_count() const { return points_; }
  long run_count() const { return points_ * seed_count(); }
  long seed_count() const { return spec_->seeds.empty() ? 1 : static_cast<long>(spec_->seeds.size()); }
  long point_of(long run) const { return run / seed_count(); }

  /// The dotted paths that vary, in column order (`sensor.seed` last when `seeds` is given).
  const std::vector<std::string>& paths() const { return paths_; }
  /// The overrides of run `run`, one per path (in `paths()` order; a `list` point that leaves a
  /// path out has `set` false there).
  std::vector<Override> overrides(long run) const;
  /// Where in the sweep file run `run`'s value of path k comes from, for error messages.
  std::string source_key(long run, std::size_t k) const;

 private:
  const SweepSpec* spec_;
  long points_ = 0;
  std::vector<std::string> paths_;
  std::vector<double> draws_;  ///< monte_carlo: runs x parameters
};

}  // namespace ofc::campaign
