#include "simulation/setup.hpp"

#include <cmath>

#include "controllers/output_feedback.hpp"
#include "controllers/passivity.hpp"
#include "systems/rigid_bodies.hpp"
#include "simulation/system_factory.hpp"

namespace ofc::simulation {

using io::InputError;

Vec resolve_gain(const io::GainSpec& g, const systems::Layout& L, const std::string& file) {
  Vec d(L.p());
  if (g.scalar) {
    d.setConstant(g.value);
    return d;
  }
  if (L.n > 0) {
    if (g.position.size() != 1 && g.position.size() != static_cast<std::size_t>(L.n))
      throw InputError(file, g.key + ".position", "expected 1 or " + std::to_string(L.n) + " positive numbers (n = " + std::to_string(L.n) + ")");
    for (int j = 0; j < L.n; ++j) d(j) = g.position.size() == 1 ? g.position[0] : g.position[j];
  } else if (!g.position.empty()) {
    throw InputError(file, g.key + ".position", "not expected: this system has no position coordinates (n = 0)");
  }
  if (g.attitude.size() != 1 && g.attitude.size() != static_cast<std::size_t>(L.l))
    throw InputError(file, g.key + ".attitude", "expected 1 or " + std::to_string(L.l) + " positive numbers (one per body)");
  for (int i = 0; i < L.l; ++i)
    d.segment<3>(L.n + 3 * i).setConstant(g.attitude.size() == 1 ? g.attitude[0] : g.attitude[i]);
  return d;
}

namespace {

std::unique_ptr<sensors::Sensor> make_sensor(const io::Scenario& sc, const systems::MechanicalSystem& plant) {
  const io::SensorSpec& s = sc.sensor;
  if (!s.present) return nullptr;
  const int nc = plant.coordinate_count();
  auto count_ok = [nc](std::size_t size) { return size == 1 || size == static_cast<std::size_t>(nc); };
  const std::string channels = std::to_string(nc) + " channels";
  if (!s.noise_std.empty() && !count_ok(s.noise_std.size()))
    throw InputError(sc.file, "sensor.noise_std", "expected a number or one per channel (" + channels + ")");
  if (!s.bits.empty() && !count_ok(s.bits.size()))
    throw InputError(sc.file, "sensor.bits", "expected a number or one per channel (" + channels + ")");
  if (!s.ranges.empty() && !count_ok(s.ranges.size()))
    throw InputError(sc.file, "sensor.range", "expected [lo, hi] or one range per channel (" + channels + ")");
  std::vector<sensors::ChannelSpec> ch(nc);
  for (int i = 0; i < nc; ++i) {
    auto pick = [i](const auto& v) { return v.size() == 1 ? v[0] : v[i]; };
    if (s.noise_power) ch[i].noise_std = std::sqrt(*s.noise_power / sc.period);  // PSD P: variance P / T
    else if (!s.noise_std.empty()) ch[i].noise_std = pick(s.noise_std);
    ch[i].bits = s.bits.empty() ? 0 : static_cast<int>(pick(s.bits));
    // A quantised position needs its own full scale: there is no default, and a single [lo, hi]
    // would be the quaternions' [-1, 1] in practice, silently clamping positions beyond 1 m.
    const systems::ChannelRange r = plant.default_range(i);
    if (!r.has_default && ch[i].bits > 0 && s.ranges.size() != static_cast<std::size_t>(nc))
      throw InputError(sc.file, "sensor.range", "expected one range per channel (" + channels + "): channel " + std::to_string(i + 1) +
                                                    " (a position) is quantised and has no default full scale");
    if (!s.ranges.empty()) {
      std::tie(ch[i].lo, ch[i].hi) = pick(s.ranges);
    } else {
      ch[i].lo = r.lo;
      ch[i].hi = r.hi;
    }
  }
  return std::make_unique<sensors::Sensor>(std::move(ch), s.seed);
}

IntegratorOptions integrator_options(const io::SimulationSpec& s) {
  IntegratorOptions o;
  o.method = s.integrator == "arkode_erk" ? Method::arkode_erk : s.method == "bdf" ? Method::cvode_bdf : Method::cvode_adams;
  o.erk_order = s.order;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_step = s.max_step;
  return o;
}

}  // namespace

Setup build_setup(const io::Scenario& sc) {
  Setup st;
  st.plant = make_system(sc, sc.system, nullptr);
  st.model = sc.controller_model ? make_system(sc, *sc.controller_model, &sc.system) : st.plant;
  const systems::Layout L = st.plant->layout();

  st.motion = make_motion(sc, *st.plant);
  st.s0 = initial_state(sc, *st.plant, *st.motion);

  const io::ControllerSpec& c = sc.controller;
  st.gains.Kp = resolve_gain(c.Kp, L, sc.file);
  st.gains.Kv = resolve_gain(c.Kv, L, sc.file);
  st.gains.Lambda_d = resolve_gain(c.Lambda_d, L, sc.file);
  if (c.type == "output_feedback") {
    st.gains.Lp = resolve_gain(c.Lp, L, sc.file);
    st.gains.Lv = resolve_gain(c.Lv, L, sc.file);
    st.gains.Lambda_e = resolve_gain(c.Lambda_e, L, sc.file);
    Vec v_e0;
    if (!c.initial_velocity_estimate.empty()) {
      if (c.initial_velocity_estimate.size() != static_cast<std::size_t>(L.p()))
        throw InputError(sc.file, "controller.initial_velocity_estimate", "expected " + std::to_string(L.p()) + " numbers (p = n + 3l)");
      v_e0 = Eigen::Map<const Eigen::VectorXd>(c.initial_velocity_estimate.data(), L.p());
    }
    st.controller = std::make_unique<controllers::OutputFeedback>(*st.model, *st.motion, st.gains, v_e0);
  } else {
    const auto source = c.velocity == "true" ? controllers::VelocitySource::true_velocity
                        : c.velocity == "difference" ? controllers::VelocitySource::difference
                                                     : controllers::VelocitySource::quaternion_filter;
    st.controller = std::make_unique<controllers::Passivity>(*st.model, *st.motion, st.gains, source, c.filter_tau);
  }
  st.sensor = make_sensor(sc, *st.plant);

  LoopOptions& o = st.options;
  o.T = sc.period;
  o.t_final = sc.simulation.t_final.value_or(sc.trajectory.duration + 1.0);
  o.log_every = sc.simulation.log_every;
  o.log_period = sc.simulation.log_period;
  o.integrator = integrator_options(sc.simulation);
  o.min_singular_value = sc.simulation.min_singular_value;
  if (o.T > o.t_final) throw InputError(sc.file, "sampling.period", "expected a period not longer than simulation.t_final");
  return st;
}

RunResult simulate(const io::Scenario& scenario) {
  Setup st = build_setup(scenario);
  ClosedLoop loop = st.loop();
  return run(loop, st.options);
}

}  // namespace ofc::simulation
