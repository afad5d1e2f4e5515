#include "api/margins_study.hpp"

#include "scenario/knob.hpp"

namespace ofc::api {

namespace {

scenario::Scenario with_t_final(scenario::Scenario sc, const std::optional<double>& t_final) {
  if (t_final) scenario::Knob::compile("simulation.t_final", sc).apply(sc, *t_final);
  return sc;
}

}  // namespace

MarginsStudy::MarginsStudy(scenario::Scenario sc, const std::string& scenario_file, const MarginsRequest& q)
    : sc_(with_t_final(std::move(sc), q.t_final)) {
  io::MarginsReport& r = report_;
  r.scenario_file = scenario_file;
  r.name = sc_.name;
  r.version = OFC_VERSION;
  r.t_final = sc_.simulation.t_final.value_or(sc_.trajectory.duration + 1.0);
  campaign::MarginsOptions& mo = r.options;
  mo.rms_factor = q.rms_factor;
  mo.resolution = q.resolution;
  mo.max_factor = q.max_factor;
  for (int k = 0; k < q.seeds; ++k) mo.seeds.push_back(sc_.sensor.seed + static_cast<std::uint64_t>(k));
  for (const std::string& c : q.stresses) mo.only.push_back(campaign::parse_stress_choice(c));
  mo.jobs = q.jobs;
  r.nominal = campaign::nominal_run(sc_);
}

std::size_t MarginsStudy::stress_count() const {
  return campaign::selected_stresses(sc_, report_.nominal, report_.options).size();
}

bool MarginsStudy::run(const std::atomic<bool>& stop, std::function<void(const std::string&, double)> on_step) {
  io::MarginsReport& r = report_;
  campaign::MarginsOptions mo = r.options;
  mo.on_step = std::move(on_step);
  r.rows = campaign::margins(sc_, r.nominal, mo, stop);
  if (r.rows.size() < stress_count()) return false;
  // Initialised where declared: assigning into an empty optional made gcc 12 warn -Wmaybe-uninitialized.
  r.lin = [&]() -> std::optional<campaign::PeriodLimit> {
    try {
      return campaign::spectral_radius_period_limit(sc_);
    } catch (const std::exception& e) {
      r.lin_error = e.what();
      return std::nullopt;
    }
  }();
  r.lin_delay = [&]() -> std::optional<campaign::DelayLimit> {
    try {
      return campaign::linearised_delay_limit(sc_);
    } catch (const std::exception& e) {
      r.lin_delay_error = e.what();
      return std::nullopt;
    }
  }();
  return true;
}

}  // namespace ofc::api
