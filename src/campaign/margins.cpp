#include "campaign/margins.hpp"

#include <cmath>
#include <sstream>

#include "campaign/ordered_pool.hpp"
#include "simulation/setup.hpp"
#include "stability/linearisation.hpp"

namespace ofc::campaign {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

/// The controller model as a spec of its own (the scenario's, or the default of
/// simulation::controller_model written out), so that it can be scaled.
io::SystemSpec model_spec(const io::Scenario& sc) {
  if (sc.controller_model) return *sc.controller_model;
  io::SystemSpec spec = sc.system;
  spec.key = "controller_model";
  if (spec.type == "manipulator") {
    spec.friction = systems::Friction{};  // docs/model.md §1.1: the controller does not know the friction
    spec.friction_given = false;
  }
  return spec;
}

}  // namespace

std::vector<Stress> stresses_for(const io::Scenario& sc, const MarginsOptions& opt) {
  std::vector<Stress> s;
  s.push_back({"model_scale", "down", 1.0, 1.0 / opt.max_factor, false, false});
  s.push_back({"model_scale", "up", 1.0, opt.max_factor, false, false});
  const bool noisy = sc.sensor.present && sc.period > 0;
  if (noisy && sc.sensor.noise_power && *sc.sensor.noise_power > 0)
    s.push_back({"noise_power", "up", *sc.sensor.noise_power, *sc.sensor.noise_power * 1e6, false, true});
  if (noisy && sc.sensor.bits.size() == 1 && sc.sensor.bits[0] > 1)
    s.push_back({"bits", "down", static_cast<double>(sc.sensor.bits[0]), 1.0, true, true});
  if (sc.period > 0) s.push_back({"period", "up", sc.period, sc.period * opt.max_factor, false, sc.sensor.present});
  if (sc.system.type == "manipulator" && sc.system.friction.any())
    s.push_back({"friction", "up", 1.0, opt.max_factor, false, false});
  return s;
}

io::Scenario stressed(const io::Scenario& sc, const Stress& st, double value) {
  io::Scenario out = sc;
  if (st.name == "model_scale") {
    io::SystemSpec spec = model_spec(sc);
    for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
      io::BodySpec& b = spec.bodies[i];
      // A controller model's missing mass is the plant's (make_system): write it out to scale it.
      const double mass = b.mass_given || i >= sc.system.bodies.size() ? b.mass : sc.system.bodies[i].mass;
      b.inertia *= value;
      b.mass = mass * value;
      b.mass_given = true;
    }
    if (spec.robot) {
      systems::RobotModel robot = *spec.robot;
      for (auto& link : robot.links) {
        link.m *= value;
        link.I *= value;
      }
      robot.rotor_inertia *= value;
      spec.robot = std::make_shared<const systems::RobotModel>(std::move(robot));
    }
    out.controller_model = spec;
  } else if (st.name == "noise_power") {
    out.sensor.noise_power = value;
  } else if (st.name == "bits") {
    out.sensor.bits = {static_cast<long>(std::lround(value))};
  } else if (st.name == "period") {
    out.period = value;
  } else if (st.name == "friction") {
    out.system.friction.Fv *= value;
    out.system.friction.Fc *= value;
    out.system.friction.Fs *= value;
    // The controller's default model is the plant's robot without friction; keep it so.
    if (!out.controller_model) out.controller_model = model_spec(sc);
  }
  return out;
}

NominalRun nominal_run(const io::Scenario& sc) {
  const simulation::Problem p = simulation::build_problem(sc);
  simulation::Instance in = simulation::build_instance(sc, p);
  in.options.keep_rows = false;
  const simulation::RunResult r = simulation::run(p, in);
  return {r.status, r.metrics};
}

std::vector<MarginPoint> evaluate(const io::Scenario& sc, const Stress& st, double value, const NominalRun& nominal,
                                  const MarginsOptions& opt) {
  const io::Scenario s = stressed(sc, st, value);
  const simulation::Problem p = simulation::build_problem(s);
  simulation::Instance in = simulation::build_instance(s, p);
  in.options.keep_rows = false;
  std::vector<std::uint64_t> seeds{sc.sensor.seed};
  if (st.noise_dependent && !opt.seeds.empty()) seeds = opt.seeds;
  std::vector<MarginPoint> points;
  for (std::uint64_t seed : seeds) {
    in.seed = seed;
    const simulation::RunResult r = simulation::run(p, in);
    MarginPoint m{st.name + "/" + st.direction, value, seed, r.status, r.metrics, false, {}};
    const double bound_pos = opt.rms_factor * nominal.metrics.rms_pos, bound_att = opt.rms_factor * nominal.metrics.rms_att;
    if (!r.ok()) {
      m.binding = "status";
    } else {
      // The metric furthest beyond its bound binds.
      const double q_pos = r.metrics.has_position ? r.metrics.rms_pos / bound_pos : 0.0;
      const double q_att = r.metrics.rms_att / bound_att;
      if (!(q_pos <= 1.0) || !(q_att <= 1.0)) m.binding = q_pos > q_att ? "rms_pos" : "rms_att";
    }
    m.meets = m.binding.empty();
    points.push_back(std::move(m));
  }
  return points;
}

MarginRow margin_of(const io::Scenario& sc, const Stress& st, const NominalRun& nominal, const MarginsOptions& opt) {
  MarginRow row;
  row.stress = st;
  row.resolution = st.integer ? 0.0 : opt.resolution;
  auto failing = [](const std::vector<MarginPoint>& pts) -> const MarginPoint* {
    for (const auto& p : pts)
      if (!p.meets) return &p;
    return nullptr;
  };
  auto at = [&](double v) {
    auto pts = evaluate(sc, st, v, nominal, opt);
    if (opt.on_step) opt.on_step(st.name + "/" + st.direction, v);
    row.points.insert(row.points.end(), pts.begin(), pts.end());
    return pts;
  };
  auto describe = [&](const MarginPoint& p) {
    row.binding_metric = p.binding;
    if (p.binding == "status") row.reason = p.status;
    else if (p.binding == "rms_pos") row.reason = "rms_pos " + num(p.metrics.rms_pos) + " > " + num(opt.rms_factor) + " x nominal " + num(nominal.metrics.rms_pos);
    else row.reason = "rms_att " + num(p.metrics.rms_att) + " > " + num(opt.rms_factor) + " x nominal " + num(nominal.metrics.rms_att);
    row.reason += " at " + num(p.value) + " (seed " + std::to_string(p.seed) + ")";
  };
  // The nominal value is evaluated too (its seeds are in the curves), and must meet the bound.
  const auto nominal_pts = at(st.nominal);
  if (const MarginPoint* f = failing(nominal_pts)) {
    row.limit = NAN;
    row.bound_hit = true;
    describe(*f);
    row.reason = "the nominal value fails the bound: " + row.reason;
    return row;
  }
  const auto far_pts = at(st.far);
  const MarginPoint* far_fail = failing(far_pts);
  if (!far_fail) {
    row.limit = st.far;
    row.bound_hit = false;
    row.binding_metric = "";
    row.reason = "meets the bound at the far end of the search";
    return row;
  }
  double good = st.nominal, bad = st.far;
  MarginPoint worst = *far_fail;
  auto done = [&] {
    if (st.integer) return std::abs(good - bad) <= 1.0;
    return std::max(good, bad) / std::min(good, bad) <= 1.0 + opt.resolution;
  };
  while (!done()) {
    double mid = std::sqrt(good * bad);
    if (st.integer) {
      mid = std::round(0.5 * (good + bad));
      if (mid == good || mid == bad) break;
    }
    const auto pts = at(mid);
    if (const MarginPoint* f = failing(pts)) {
      bad = mid;
      worst = *f;
    } else {
      good = mid;
    }
  }
  row.limit = good;
  row.bound_hit = true;
  describe(worst);
  return row;
}

std::vector<MarginRow> margins(const io::Scenario& sc, const NominalRun& nominal, const MarginsOptions& opt,
                               const std::atomic<bool>& stop) {
  const std::vector<Stress> list = stresses_for(sc, opt);
  std::vector<MarginRow> rows;
  ordered_parallel<MarginRow>(
      static_cast<long>(list.size()), std::max(1, opt.jobs), stop,
      [&](long k) { return margin_of(sc, list[k], nominal, opt); }, [&](long, MarginRow& r) { rows.push_back(std::move(r)); });
  return rows;
}

std::optional<PeriodLimit> spectral_radius_period_limit(const io::Scenario& sc, double relative, double t_max) {
  if (!(sc.period > 0) || sc.controller.type != "output_feedback") return std::nullopt;
  const simulation::Problem p = simulation::build_problem(sc);
  const simulation::Instance nominal = simulation::build_instance(sc, p);
  auto radius = [&](double T) {
    simulation::Instance in = nominal;
    in.options.T = T;
    simulation::Setup setup = simulation::make_setup(p, in);
    return stability::linearise(setup).spectral_radius;
  };
  PeriodLimit out;
  out.spectral_radius_nominal = radius(sc.period);
  if (!(out.spectral_radius_nominal < 1.0)) return std::nullopt;
  double lo = sc.period, hi = sc.period;
  for (;;) {
    hi = lo * 1.25;
    if (hi > t_max) return std::nullopt;
    if (!(radius(hi) < 1.0)) break;
    lo = hi;
  }
  while (hi / lo > 1.0 + relative) {
    const double mid = std::sqrt(lo * hi);
    (radius(mid) < 1.0 ? lo : hi) = mid;
  }
  out.lo = lo;
  out.hi = hi;
  return out;
}

}  // namespace ofc::campaign
