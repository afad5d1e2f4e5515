#pragma once
/// The optimiser's coordinates of a parameter box: u in [0, 1] per parameter, p = min + u (max -
/// min), or p = min (max / min)^u for a log-scale parameter, so that one xtol_rel and one initial
/// step suit every parameter. The tuner (tuning/tuner.hpp) and the designer (design/search.hpp)
/// share it.
#include <algorithm>
#include <cmath>
#include <vector>

#include "tuning/tune_spec.hpp"

namespace ofc::tuning {

/// p from u (u clamped to [0, 1], p to [min, max] despite rounding).
inline std::vector<double> from_unit(const std::vector<TuneParameter>& ps, const double* u) {
  std::vector<double> p(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double ui = std::clamp(u[i], 0.0, 1.0);
    p[i] = ps[i].log ? ps[i].min * std::pow(ps[i].max / ps[i].min, ui) : ps[i].min + ui * (ps[i].max - ps[i].min);
    p[i] = std::clamp(p[i], ps[i].min, ps[i].max);
  }
  return p;
}

/// u from p.
inline std::vector<double> to_unit(const std::vector<TuneParameter>& ps, const std::vector<double>& p) {
  std::vector<double> u(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i)
    u[i] =
        ps[i].log ? std::log(p[i] / ps[i].min) / std::log(ps[i].max / ps[i].min) : (p[i] - ps[i].min) / (ps[i].max - ps[i].min);
  return u;
}

}  // namespace ofc::tuning
