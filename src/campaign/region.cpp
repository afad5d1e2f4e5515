#include "campaign/region.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "campaign/ordered_pool.hpp"
#include "campaign/region_initial_state.hpp"
#include "io/number_text.hpp"
#include "sensors/noise.hpp"

namespace ofc::campaign {

namespace {

/// Keeps the last logged row (allocated once, before the run).
class LastRow final : public simulation::RowSink {
 public:
  explicit LastRow(std::size_t columns) : row_(columns, 0.0) {}
  void row(const double* values, std::size_t count) override {
    std::copy(values, values + std::min(count, row_.size()), row_.begin());
  }
  const std::vector<double>& values() const { return row_; }

 private:
  std::vector<double> row_;
};

std::string num(double v) { return io::significant(v, 4); }

}  // namespace

Convergence converges_from(const scenario::Problem& problem, const scenario::Instance& nominal, const std::vector<double>& zeta,
                           double tolerance) {
  scenario::Instance in = nominal;
  if (const InitialStateError e = set_initial_zeta(problem, in, zeta); !e.ok()) return {false, e.reason};
  in.options.keep_rows = false;
  const std::vector<std::string> columns = simulation::csv_columns(*problem.plant, in.controller.output_feedback);
  LastRow last(columns.size());
  const simulation::RunResult r = scenario::run(problem, in, &last);
  if (!r.ok()) return {false, r.status};
  double e_e = 0;  // ||e_e|| at the last logged instant, from the ee_* columns
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k].rfind("ee_", 0) == 0) e_e += last.values()[k] * last.values()[k];
  e_e = std::sqrt(e_e);
  const simulation::Metrics& m = r.metrics;
  if (m.has_position && !(m.final_pos < tolerance)) return {false, "final_pos " + num(m.final_pos) + " >= tolerance"};
  if (!(m.final_att < tolerance)) return {false, "final_att " + num(m.final_att) + " >= tolerance"};
  if (!(e_e < tolerance)) return {false, "final |e_e| " + num(e_e) + " >= tolerance"};
  return {true, {}};
}

std::vector<std::vector<double>> sphere_directions(int K, int count, std::uint64_t seed) {
  sensors::GaussianNoise g(seed);
  std::vector<std::vector<double>> dirs;
  while (static_cast<int>(dirs.size()) < count) {
    std::vector<double> d(K);
    double norm = 0;
    for (double& x : d) {
      x = g.next();
      norm += x * x;
    }
    norm = std::sqrt(norm);
    if (norm < 1e-12) continue;
    for (double& x : d) x /= norm;
    dirs.push_back(std::move(d));
  }
  return dirs;
}

std::vector<std::vector<double>> slice_directions(int K, int i, int j, int count) {
  std::vector<std::vector<double>> dirs;
  for (int k = 0; k < count; ++k) {
    const double a = 2.0 * M_PI * k / count;
    std::vector<double> d(K, 0.0);
    d[i] = std::cos(a);
    d[j] = std::sin(a);
    dirs.push_back(std::move(d));
  }
  return dirs;
}

RegionRadius radius_along(const scenario::Problem& problem, const scenario::Instance& instance,
                          const std::vector<double>& direction, const RegionOptions& opt) {
  RegionRadius out;
  auto at = [&](double s) {
    std::vector<double> zeta(direction);
    for (double& x : zeta) x *= s;
    ++out.runs;
    Convergence c = converges_from(problem, instance, zeta, opt.tolerance);
    if (opt.on_run) opt.on_run();
    return c;
  };
  const double attitude_limit = attitude_scale_limit(problem.plant->layout(), direction);
  const bool by_attitude = attitude_limit < opt.max_scale;
  const double ceiling = by_attitude ? attitude_limit * (1.0 - 1e-12) : opt.max_scale;
  if (ceiling <= opt.min_scale) {
    out.capped = true;
    out.radius = ceiling;
    out.reason = "configuration space: |eps~| = 1 below min_scale";
    return out;
  }
  const Convergence top = at(ceiling);
  if (top.converged) {
    out.radius = ceiling;
    out.capped = true;
    out.reason = by_attitude ? "configuration space: |eps~| = 1 (rotation of pi)" : "max_scale";
    return out;
  }
  const Convergence bottom = at(opt.min_scale);
  if (!bottom.converged) {
    out.radius = 0.0;
    out.reason = "at min_scale " + num(opt.min_scale) + ": " + bottom.reason;
    return out;
  }
  double lo = opt.min_scale, hi = ceiling;
  std::string reason = top.reason;
  while (hi / lo > 1.0 + opt.resolution) {
    const double mid = std::sqrt(lo * hi);
    const Convergence c = at(mid);
    if (c.converged) {
      lo = mid;
    } else {
      hi = mid;
      reason = c.reason;
    }
  }
  out.radius = lo;
  out.reason = "at " + num(hi) + ": " + reason;
  return out;
}

std::vector<RegionRadius> radii_along(const scenario::Problem& problem, const scenario::Instance& instance,
                                      const std::vector<std::vector<double>>& directions, const RegionOptions& opt,
                                      const std::atomic<bool>& stop) {
  std::vector<RegionRadius> out;
  ordered_parallel<RegionRadius>(
      static_cast<long>(directions.size()), std::max(1, opt.jobs), stop,
      [&](long k) { return radius_along(problem, instance, directions[k], opt); },
      [&](long k, RegionRadius& r) {
        out.push_back(std::move(r));
        if (opt.on_direction) opt.on_direction(k);
      });
  return out;
}

RadiusSummary summarise(const std::vector<RegionRadius>& radii) {
  RadiusSummary s;
  if (radii.empty()) return s;
  std::vector<double> r;
  for (const auto& x : radii) r.push_back(x.radius);
  std::sort(r.begin(), r.end());
  const std::size_t n = r.size();
  s.min = r.front();
  s.max = r.back();
  s.median = n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
  return s;
}

}  // namespace ofc::campaign
