#include "api/region_study.hpp"

#include <cmath>

#include "campaign/region_initial_state.hpp"
#include "scenario/knob.hpp"
#include "stability/analysis.hpp"

namespace ofc::api {

namespace {

scenario::Scenario with_t_final(scenario::Scenario sc, const std::optional<double>& t_final) {
  if (!sc.output_feedback())
    throw InputError(sc.file, "controller.type", "expected \"output_feedback\": zeta (33) includes the observer's error");
  if (t_final) scenario::Knob::compile("simulation.t_final", sc).apply(sc, *t_final);
  return sc;
}

}  // namespace

RegionStudy::RegionStudy(scenario::Scenario sc, const std::string& scenario_file, const RegionRequest& q)
    : sc_(with_t_final(std::move(sc), q.t_final)), problem_(scenario::build_problem(sc_)),
      instance_(scenario::build_instance(sc_, problem_)), slice_directions_(q.slice_directions) {
  const systems::Layout L = problem_.plant->layout();
  const stability::Analysis a = stability::analyse(sc_, problem_, instance_, {std::nullopt, false});
  io::RegionReport& r = report_;
  r.scenario_file = scenario_file;
  r.name = sc_.name;
  r.version = OFC_VERSION;
  r.directions = q.directions;
  r.seed = q.seed.value_or(sc_.sensor.seed);
  r.t_final = instance_.options.t_final;
  r.theorem_radius = a.rho_max.exists ? a.region.radius : NAN;
  r.initial_norm = a.initial_norm;
  r.rho = a.rho_max.exists ? std::optional<double>(a.rho_max.rho) : std::nullopt;
  r.labels = campaign::zeta_labels(L);
  // Default slice: the first component of e_d against the same component of sigma_d (a phase
  // plane of the tracking error).
  r.slice_i = L.p();
  r.slice_j = 0;
  r.options.tolerance = q.tolerance;
  r.options.resolution = q.resolution;
  r.options.min_scale = q.min_scale;
  r.options.max_scale = q.max_scale;
  r.options.jobs = q.jobs;
  r.direction_vectors = campaign::sphere_directions(4 * L.p(), q.directions, r.seed);
}

bool RegionStudy::run(const std::atomic<bool>& stop, std::function<void()> on_run, std::function<void(long)> on_direction,
                      const std::function<void()>& on_slice) {
  io::RegionReport& r = report_;
  campaign::RegionOptions ro = r.options;
  ro.on_run = std::move(on_run);
  ro.on_direction = std::move(on_direction);
  r.radii = campaign::radii_along(problem_, instance_, r.direction_vectors, ro, stop);
  if (r.radii.size() < r.direction_vectors.size()) return false;
  r.slice.clear();
  if (slice_directions_ > 0) {
    if (on_slice) on_slice();
    r.slice = campaign::radii_along(problem_, instance_,
                                    campaign::slice_directions(dimension(), r.slice_i, r.slice_j, slice_directions_), ro, stop);
    if (static_cast<int>(r.slice.size()) < slice_directions_) return false;
  }
  return true;
}

}  // namespace ofc::api
