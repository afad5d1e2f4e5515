#include "campaign/sweep_plan.hpp"

#include <algorithm>
#include <cmath>

#include "sensors/noise.hpp"

namespace ofc::campaign {

using Mode = SweepSpec::Mode;

SweepPlan::SweepPlan(const SweepSpec& spec) : spec_(&spec) {
  switch (spec.mode) {
    case Mode::grid:
      points_ = 1;
      for (const auto& [path, values] : spec.grid) {
        points_ *= static_cast<long>(values.size());
        paths_.push_back(path);
      }
      break;
    case Mode::list:
      points_ = static_cast<long>(spec.list.size());
      for (const auto& point : spec.list)
        for (const auto& o : point)
          if (std::find(paths_.begin(), paths_.end(), o.path) == paths_.end()) paths_.push_back(o.path);
      break;
    case Mode::monte_carlo: {
      points_ = spec.mc_runs;
      for (const auto& p : spec.mc_parameters) paths_.push_back(p.first);
      sensors::GaussianNoise rng(spec.mc_seed);
      draws_.reserve(static_cast<std::size_t>(points_) * spec.mc_parameters.size());
      for (long r = 0; r < points_; ++r)
        for (const auto& [path, d] : spec.mc_parameters) {
          double x = 0;
          switch (d.kind) {
            case Distribution::Kind::uniform:
              x = d.a + (d.b - d.a) * rng.uniform();
              break;
            case Distribution::Kind::log_uniform:
              x = std::exp(std::log(d.a) + (std::log(d.b) - std::log(d.a)) * rng.uniform());
              break;
            case Distribution::Kind::normal:
              x = d.a + d.b * rng.next();
              break;
          }
          draws_.push_back(x);
        }
      break;
    }
  }
  if (!spec.seeds.empty()) paths_.push_back("sensor.seed");
}

std::vector<Override> SweepPlan::overrides(long run) const {
  const long p = point_of(run);
  std::vector<Override> out;
  switch (spec_->mode) {
    case Mode::grid: {
      long rest = p;
      out.resize(spec_->grid.size());
      for (std::size_t k = spec_->grid.size(); k-- > 0;) {  // last key fastest
        const auto& [path, values] = spec_->grid[k];
        const long n = static_cast<long>(values.size());
        out[k] = {path, values[static_cast<std::size_t>(rest % n)], true};
        rest /= n;
      }
      break;
    }
    case Mode::list:
      for (const auto& path : paths_) {
        if (path == "sensor.seed" && !spec_->seeds.empty()) continue;
        const auto& point = spec_->list[static_cast<std::size_t>(p)];
        const auto it = std::find_if(point.begin(), point.end(), [&](const Override& o) { return o.path == path; });
        out.push_back(it == point.end() ? Override{path, {}, false} : *it);
      }
      break;
    case Mode::monte_carlo: {
      const std::size_t m = spec_->mc_parameters.size();
      for (std::size_t k = 0; k < m; ++k)
        out.push_back({spec_->mc_parameters[k].first,
                       {draws_[static_cast<std::size_t>(p) * m + k], ""},
                       true});  // text: the CSV formats the number
      break;
    }
  }
  if (!spec_->seeds.empty()) {
    const std::uint64_t seed = spec_->seeds[static_cast<std::size_t>(run % seed_count())];
    out.push_back({"sensor.seed", {static_cast<double>(seed), std::to_string(seed)}, true});
  }
  return out;
}

std::string SweepPlan::source_key(long run, std::size_t k) const {
  const long p = point_of(run);
  const std::string& path = paths_[k];
  if (!spec_->seeds.empty() && k + 1 == paths_.size()) return "seeds[" + std::to_string(run % seed_count()) + "]";
  switch (spec_->mode) {
    case Mode::grid: {
      long rest = p;
      for (std::size_t j = spec_->grid.size(); j-- > k + 1;) rest /= static_cast<long>(spec_->grid[j].second.size());
      return "grid." + path + "[" + std::to_string(rest % static_cast<long>(spec_->grid[k].second.size())) + "]";
    }
    case Mode::list:
      return "list[" + std::to_string(p) + "]." + path;
    case Mode::monte_carlo:
      return "monte_carlo.parameters." + path + " (draw " + std::to_string(p) + ")";
  }
  return path;
}

}  // namespace ofc::campaign
