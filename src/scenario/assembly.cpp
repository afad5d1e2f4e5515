#include "scenario/assembly.hpp"

#include <cmath>

#include "controllers/output_feedback.hpp"
#include "controllers/passivity.hpp"
#include "scenario/system_factory.hpp"
#include "systems/rigid_bodies.hpp"

namespace ofc::scenario {

Vec resolve_gain(const GainSpec& g, const systems::Layout& L, const std::string& file) {
  Vec d(L.p());
  if (g.scalar) {
    d.setConstant(g.value);
    return d;
  }
  if (L.n > 0) {
    if (g.position.size() != 1 && g.position.size() != static_cast<std::size_t>(L.n))
      throw InputError(file, g.key + ".position",
                       "expected 1 or " + std::to_string(L.n) + " positive numbers (n = " + std::to_string(L.n) + ")");
    for (int j = 0; j < L.n; ++j) d(j) = g.position.size() == 1 ? g.position[0] : g.position[j];
  } else if (!g.position.empty()) {
    throw InputError(file, g.key + ".position", "not expected: this system has no position coordinates (n = 0)");
  }
  if (g.attitude.size() != 1 && g.attitude.size() != static_cast<std::size_t>(L.l))
    throw InputError(file, g.key + ".attitude", "expected 1 or " + std::to_string(L.l) + " positive numbers (one per body)");
  for (int i = 0; i < L.l; ++i) d.segment<3>(L.n + 3 * i).setConstant(g.attitude.size() == 1 ? g.attitude[0] : g.attitude[i]);
  return d;
}

namespace {

std::vector<sensors::ChannelSpec> sensor_channels(const Scenario& sc, const systems::MechanicalSystem& plant) {
  const SensorSpec& s = sc.sensor;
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
    else if (!s.noise_std.empty())
      ch[i].noise_std = pick(s.noise_std);
    ch[i].bits = s.bits.empty() ? 0 : static_cast<int>(pick(s.bits));
    // A quantised position needs its own full scale: there is no default, and a single [lo, hi]
    // would be the quaternions' [-1, 1] in practice, silently clamping positions beyond 1 m.
    const systems::ChannelRange r = plant.default_range(i);
    if (!r.has_default && ch[i].bits > 0 && s.ranges.size() != static_cast<std::size_t>(nc))
      throw InputError(sc.file, "sensor.range",
                       "expected one range per channel (" + channels + "): channel " + std::to_string(i + 1) +
                           " (a position) is quantised and has no default full scale");
    if (!s.ranges.empty()) {
      std::tie(ch[i].lo, ch[i].hi) = pick(s.ranges);
    } else {
      ch[i].lo = r.lo;
      ch[i].hi = r.hi;
    }
  }
  return ch;
}

/// `actuator` per channel (docs/reference/scenario.md): the command c of the plant, u for free
/// bodies (forces then moments), tau for the arm.
simulation::Actuator actuator(const Scenario& sc, const systems::MechanicalSystem& plant) {
  const int na = plant.actuator_count();
  const std::string what = plant.logs_actuator_command() ? " joint torques" : " channels of u (forces, then moments)";
  auto per_channel = [&](const std::vector<double>& v, const char* key, double none = HUGE_VAL) {
    std::vector<double> out(static_cast<std::size_t>(na), none);  // +inf (a gain: 1): no such effect
    if (v.empty()) return out;
    if (v.size() != 1 && v.size() != out.size())
      throw InputError(
          sc.file, std::string("actuator.") + key,
          "expected a number or one per channel (" + std::to_string(na) + what + "), got " + std::to_string(v.size()));
    for (std::size_t j = 0; j < out.size(); ++j) out[j] = v.size() == 1 ? v[0] : v[j];
    return out;
  };
  simulation::Actuator a;
  a.limit = per_channel(sc.actuator.limit, "limit");
  a.rate_limit = per_channel(sc.actuator.rate_limit, "rate_limit");
  a.delay = sc.actuator.delay;
  a.gain = per_channel(sc.actuator.gain, "gain", 1.0);
  return a;
}

simulation::IntegratorOptions integrator_options(const SimulationSpec& s) {
  simulation::IntegratorOptions o;
  o.method = s.integrator;
  o.erk_order = s.order;
  o.erk_table = s.table;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_step = s.max_step;
  return o;
}

}  // namespace

std::shared_ptr<const systems::MechanicalSystem> controller_model(const Scenario& sc,
                                                                  std::shared_ptr<const systems::MechanicalSystem> plant) {
  if (sc.controller_model) return make_system(sc, *sc.controller_model, &sc.system);
  // No `controller_model`: the controller knows the plant exactly, except for what docs/model.md §1.1 says
  // it never knows unless told: the arm's joint friction. Handing it the plant object would make
  // Manipulator::compensation cancel the plant's own friction, so the arm gets a model of its
  // own: the plant's robot file, no friction (as `"controller_model": {"type": "manipulator"}`).
  if (sc.manipulator()) {
    SystemSpec spec;
    spec.type = SystemType::manipulator;
    spec.key = "controller_model";
    spec.model_path = sc.system.model_path;
    spec.robot = sc.system.robot;  // spec.friction stays zero
    return make_system(sc, spec, &sc.system);
  }
  return plant;  // free bodies: every parameter of the plant is one the controller may know
}

Problem build_problem(const Scenario& sc) {
  Problem p;
  auto plant = make_system(sc, sc.system, nullptr);
  p.model = controller_model(sc, plant);
  p.plant = std::move(plant);
  p.motion = make_motion(sc, *p.plant);
  return p;
}

Instance build_instance(const Scenario& sc, const Problem& p) {
  Instance in;
  const systems::Layout L = p.plant->layout();
  in.s0 = initial_state(sc, *p.plant, *p.motion);

  const ControllerSpec& c = sc.controller;
  in.gains.Kp = resolve_gain(c.Kp, L, sc.file);
  in.gains.Kv = resolve_gain(c.Kv, L, sc.file);
  in.gains.Lambda_d = resolve_gain(c.Lambda_d, L, sc.file);
  in.controller.output_feedback = c.type == ControllerType::output_feedback;
  if (in.controller.output_feedback) {
    in.gains.Lp = resolve_gain(c.Lp, L, sc.file);
    in.gains.Lv = resolve_gain(c.Lv, L, sc.file);
    in.gains.Lambda_e = resolve_gain(c.Lambda_e, L, sc.file);
    if (!c.initial_velocity_estimate.empty()) {
      if (c.initial_velocity_estimate.size() != static_cast<std::size_t>(L.p()))
        throw InputError(sc.file, "controller.initial_velocity_estimate",
                         "expected " + std::to_string(L.p()) + " numbers (p = n + 3l)");
      in.controller.v_e0 = Eigen::Map<const Eigen::VectorXd>(c.initial_velocity_estimate.data(), L.p());
    }
  } else {
    in.controller.velocity = c.velocity;
    in.controller.filter_tau = c.filter_tau;
  }
  in.has_sensor = sc.sensor.present;
  if (in.has_sensor) in.channels = sensor_channels(sc, *p.plant);
  in.seed = sc.sensor.seed;

  LoopOptions& o = in.options;
  o.T = sc.period;
  o.t_final = sc.simulation.t_final.value_or(sc.trajectory.duration + 1.0);
  o.log_every = sc.simulation.log_every;
  o.log_period = sc.simulation.log_period;
  o.integrator = integrator_options(sc.simulation);
  o.min_singular_value = sc.simulation.min_singular_value;
  o.max_steps = sc.simulation.max_steps;
  o.max_seconds = sc.simulation.max_seconds;
  if (o.T > o.t_final) throw InputError(sc.file, "sampling.period", "expected a period not longer than simulation.t_final");
  if (sc.actuator.given) {
    // A rate limit and a delay act on a sampled command; in continuous time they would need a
    // delay-differential integrator and a slew state, which this tool does not have.
    if (o.T == 0.0)
      throw InputError(sc.file, "actuator", "expected sampling.period > 0: an actuator block applies to sampled data only");
    o.actuator = actuator(sc, *p.plant);
  }
  return in;
}

Setup make_setup(const Problem& p, const Instance& in) {
  Setup st;
  st.plant = p.plant;
  st.model = p.model;
  st.motion = p.motion;
  st.gains = in.gains;
  st.s0 = in.s0;
  st.options = in.options;
  if (in.controller.output_feedback)
    st.controller =
        std::make_unique<controllers::OutputFeedback>(*p.model, *p.motion, in.gains, in.controller.v_e0, in.controller.X_e0);
  else
    st.controller =
        std::make_unique<controllers::Passivity>(*p.model, *p.motion, in.gains, in.controller.velocity, in.controller.filter_tau);
  if (in.has_sensor) st.sensor = std::make_unique<sensors::Sensor>(in.channels, in.seed);
  return st;
}

Setup build_setup(const Scenario& sc) {
  const Problem p = build_problem(sc);
  return make_setup(p, build_instance(sc, p));
}

std::string invalid_run_reason(const Problem& p, const Instance& in) {
  const controllers::Gains& g = in.gains;
  const std::pair<const char*, const Vec*> gains[] = {{"Kp", &g.Kp}, {"Kv", &g.Kv}, {"Lambda_d", &g.Lambda_d},
                                                      {"Lp", &g.Lp}, {"Lv", &g.Lv}, {"Lambda_e", &g.Lambda_e}};
  for (const auto& [name, v] : gains) {
    const bool observer_gain = name[0] == 'L' && std::string(name) != "Lambda_d";
    if (observer_gain && !in.controller.output_feedback) continue;  // the passivity law has no observer
    for (Eigen::Index i = 0; i < v->size(); ++i)
      if (!(std::isfinite((*v)(i)) && (*v)(i) > 0.0))
        return std::string("gain ") + name + " entry " + std::to_string(i + 1) + " is " + std::to_string((*v)(i)) +
               ", expected a finite positive number";
  }
  if (!in.s0.allFinite()) return "the initial state is not finite";
  const LoopOptions& o = in.options;
  if (!(std::isfinite(o.T) && o.T >= 0.0)) return "sampling period " + std::to_string(o.T) + ", expected a finite number >= 0";
  if (!(std::isfinite(o.t_final) && o.t_final > 0.0))
    return "t_final " + std::to_string(o.t_final) + ", expected a finite positive number";
  if (o.actuator) {
    if (o.T <= 0.0) return "an actuator needs sampled data (a sampling period T > 0)";
    for (std::size_t j = 0; j < o.actuator->limit.size(); ++j)
      if (!(o.actuator->limit[j] > 0.0))
        return "actuator limit " + std::to_string(o.actuator->limit[j]) + ", expected a positive number";
    for (std::size_t j = 0; j < o.actuator->rate_limit.size(); ++j)
      if (!(o.actuator->rate_limit[j] > 0.0))
        return "actuator rate_limit " + std::to_string(o.actuator->rate_limit[j]) + ", expected a positive number";
    for (std::size_t j = 0; j < o.actuator->gain.size(); ++j)
      if (!(std::isfinite(o.actuator->gain[j]) && o.actuator->gain[j] > 0.0))
        return "actuator gain " + std::to_string(o.actuator->gain[j]) + ", expected a finite positive number";
    if (!(std::isfinite(o.actuator->delay) && o.actuator->delay >= 0.0))
      return "actuator delay " + std::to_string(o.actuator->delay) + ", expected a finite number >= 0";
  }
  if (!in.controller.output_feedback && in.controller.velocity == controllers::VelocitySource::difference && o.T <= 0.0)
    return "`difference` velocity needs a sampling period T > 0 (a difference quotient over T = 0)";
  for (const auto& [who, sys] : {std::pair{"plant", p.plant.get()}, std::pair{"controller model", p.model.get()}}) {
    auto point = sys->make_point();
    sys->evaluate_inertia(in.s0.data(), *point);
    const Eigen::LLT<Mat> llt(point->M);
    if (!point->M.allFinite() || llt.info() != Eigen::Success)
      return std::string("the ") + who + "'s inertia matrix M(q(0)) is not finite and positive definite (Property 1)";
  }
  return {};
}

RunResult run(const Problem& problem, const Instance& instance, RowSink* sink) {
  if (const std::string why = invalid_run_reason(problem, instance); !why.empty()) {
    RunResult r;
    r.outcome = simulation::Outcome::invalid_input;
    r.status = "invalid input: " + why;
    return r;
  }
  Setup st = make_setup(problem, instance);
  simulation::ClosedLoop loop = st.loop();
  loop.sink = sink;
  return simulation::run(loop, st.options);
}

RunResult simulate(const Scenario& scenario) {
  const Problem p = build_problem(scenario);
  return run(p, build_instance(scenario, p));
}

}  // namespace ofc::scenario
