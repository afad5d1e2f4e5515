#include "campaign/margins.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "campaign/ordered_pool.hpp"
#include "io/number_text.hpp"
#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"
#include "stability/linearisation.hpp"

namespace ofc::campaign {

namespace {

std::string num(double v) { return io::significant(v, 4); }

constexpr StressKind kKinds[] = {StressKind::model_scale, StressKind::noise_power, StressKind::bits,  StressKind::period,
                                 StressKind::friction,    StressKind::delay,       StressKind::limit, StressKind::gain};

/// The knob that applies a stress.
scenario::Knob knob_of(const scenario::Scenario& sc, const Stress& st) {
  switch (st.kind) {
    case StressKind::model_scale:
      return scenario::Knob::model_scale(sc);
    case StressKind::friction:
      return scenario::Knob::friction_scale(sc);
    case StressKind::noise_power:
      return scenario::Knob::compile("sensor.noise_power", sc);
    case StressKind::bits:
      return scenario::Knob::compile("sensor.bits", sc);
    case StressKind::delay:
      return scenario::Knob::compile("actuator.delay", sc);
    case StressKind::limit:
      return scenario::Knob::compile("actuator.limit", sc);
    case StressKind::gain:
      return scenario::Knob::compile(
          st.channel < 0 ? std::string("actuator.gain") : "actuator.gain[" + std::to_string(st.channel) + "]", sc);
    case StressKind::period:
      break;
  }
  return scenario::Knob::compile("sampling.period", sc);
}

}  // namespace

const char* name(StressKind kind) {
  switch (kind) {
    case StressKind::model_scale:
      return "model_scale";
    case StressKind::noise_power:
      return "noise_power";
    case StressKind::bits:
      return "bits";
    case StressKind::period:
      return "period";
    case StressKind::friction:
      return "friction";
    case StressKind::delay:
      return "delay";
    case StressKind::limit:
      return "limit";
    case StressKind::gain:
      return "gain";
  }
  return "?";
}

const char* name(Direction direction) { return direction == Direction::up ? "up" : "down"; }

std::string stress_kind_names() {
  std::string list;
  for (StressKind k : kKinds) list += (list.empty() ? "" : ", ") + std::string(name(k));
  return list;
}

StressChoice parse_stress_choice(const std::string& text) {
  const std::size_t slash = text.find('/');
  std::string kind = text.substr(0, slash);
  StressChoice c;
  bool known = false, channel_ok = true;
  if (const std::size_t open = kind.find('['); open != std::string::npos) {  // gain[i]
    const std::string digits = kind.substr(open + 1, kind.size() - open - 2);
    channel_ok = kind.substr(0, open) == "gain" && kind.back() == ']' && !digits.empty() && digits.size() < 6 &&
                 digits.find_first_not_of("0123456789") == std::string::npos;
    if (channel_ok) c.channel = std::stoi(digits);
    kind = kind.substr(0, open);
  }
  for (StressKind k : kKinds)
    if (kind == name(k)) {
      c.kind = k;
      known = true;
    }
  if (slash != std::string::npos) {
    const std::string dir = text.substr(slash + 1);
    if (dir == "up") c.direction = Direction::up;
    else if (dir == "down")
      c.direction = Direction::down;
    else
      known = false;
  }
  if (!known || !channel_ok)
    throw std::invalid_argument("expected a stress among " + stress_kind_names() +
                                ", or gain[i] for channel i alone, 0-based (optionally /up or /down), got \"" + text + "\"");
  return c;
}

std::string stress_name(const Stress& st) {
  return st.channel < 0 ? std::string(name(st.kind)) : std::string(name(st.kind)) + "[" + std::to_string(st.channel) + "]";
}

std::string label(const Stress& st) { return stress_name(st) + "/" + name(st.direction); }

std::vector<Stress> stresses_for(const scenario::Scenario& sc, const NominalRun& nominal, const MarginsOptions& opt) {
  std::vector<Stress> s;
  using K = StressKind;
  constexpr Direction up = Direction::up, down = Direction::down;
  s.push_back({K::model_scale, down, 1.0, 1.0 / opt.max_factor, false, false});
  s.push_back({K::model_scale, up, 1.0, opt.max_factor, false, false});
  const bool noisy = sc.sensor.present && sc.period > 0;
  if (noisy && sc.sensor.noise_power && *sc.sensor.noise_power > 0)
    s.push_back({K::noise_power, up, *sc.sensor.noise_power, *sc.sensor.noise_power * 1e6, false, true});
  if (noisy && sc.sensor.bits.size() == 1 && sc.sensor.bits[0] > 1)
    s.push_back({K::bits, down, static_cast<double>(sc.sensor.bits[0]), 1.0, true, true});
  if (sc.period > 0) s.push_back({K::period, up, sc.period, sc.period * opt.max_factor, false, sc.sensor.present});
  if (sc.manipulator() && sc.system.friction.any()) s.push_back({K::friction, up, 1.0, opt.max_factor, false, false});
  if (sc.period > 0) {
    const double d0 = sc.actuator.delay;  // 0 without an `actuator` block
    s.push_back({K::delay, up, d0, d0 + opt.max_factor * sc.period, false, sc.sensor.present, true});
    if (nominal.metrics.max_command > 0)
      s.push_back({K::limit, down, 1.0, 1.0 / opt.max_factor, false, sc.sensor.present, false, nominal.metrics.max_command});
    // The plant-input gain on every channel (nominal 1: a scenario's own `actuator.gain` is replaced).
    s.push_back({K::gain, down, 1.0, 1.0 / opt.max_factor, false, sc.sensor.present});
    s.push_back({K::gain, up, 1.0, opt.max_factor, false, sc.sensor.present});
  }
  return s;
}

scenario::Scenario stressed(const scenario::Scenario& sc, const Stress& st, double value) {
  scenario::Scenario out = sc;
  knob_of(sc, st).apply(out, st.integer ? static_cast<double>(std::lround(value)) : value * st.unit);
  return out;
}

NominalRun nominal_run(const scenario::Scenario& sc) {
  const scenario::Problem p = scenario::build_problem(sc);
  scenario::Instance in = scenario::build_instance(sc, p);
  in.options.keep_rows = false;
  const simulation::RunResult r = scenario::run(p, in);
  return {r.status, r.metrics};
}

std::vector<MarginPoint> evaluate(const scenario::Scenario& sc, const Stress& st, double value, const NominalRun& nominal,
                                  const MarginsOptions& opt) {
  const scenario::Scenario s = stressed(sc, st, value);
  const scenario::Problem p = scenario::build_problem(s);
  scenario::Instance in = scenario::build_instance(s, p);
  in.options.keep_rows = false;
  std::vector<std::uint64_t> seeds{sc.sensor.seed};
  if (st.noise_dependent && !opt.seeds.empty()) seeds = opt.seeds;
  std::vector<MarginPoint> points;
  for (std::uint64_t seed : seeds) {
    in.seed = seed;
    const simulation::RunResult r = scenario::run(p, in);
    MarginPoint m{label(st), value, seed, r.status, r.metrics, false, {}};
    const double bound_pos = opt.rms_factor * nominal.metrics.rms_pos, bound_att = opt.rms_factor * nominal.metrics.rms_att;
    if (!r.ok()) {
      m.binding = "status";
    } else {
      // The metric furthest beyond its bound binds.
      const double q_pos = r.metrics.has_position ? r.metrics.rms_pos / bound_pos : 0.0;
      const double q_att = p.plant->layout().l > 0 ? r.metrics.rms_att / bound_att : 0.0;  // none in joint space (l = 0)
      if (!(q_pos <= 1.0) || !(q_att <= 1.0)) m.binding = q_pos > q_att ? "rms_pos" : "rms_att";
    }
    m.meets = m.binding.empty();
    points.push_back(std::move(m));
  }
  return points;
}

MarginRow margin_of(const scenario::Scenario& sc, const Stress& st, const NominalRun& nominal, const MarginsOptions& opt) {
  MarginRow row;
  row.stress = st;
  row.resolution = st.integer ? 0.0 : st.linear ? opt.resolution * sc.period : opt.resolution;
  auto failing = [](const std::vector<MarginPoint>& pts) -> const MarginPoint* {
    for (const auto& p : pts)
      if (!p.meets) return &p;
    return nullptr;
  };
  auto at = [&](double v) {
    auto pts = evaluate(sc, st, v, nominal, opt);
    if (opt.on_step) opt.on_step(label(st), v);
    row.points.insert(row.points.end(), pts.begin(), pts.end());
    return pts;
  };
  auto describe = [&](const MarginPoint& p) {
    row.binding_metric = p.binding;
    if (p.binding == "status") row.reason = p.status;
    else if (p.binding == "rms_pos")
      row.reason =
          "rms_pos " + num(p.metrics.rms_pos) + " > " + num(opt.rms_factor) + " x nominal " + num(nominal.metrics.rms_pos);
    else
      row.reason =
          "rms_att " + num(p.metrics.rms_att) + " > " + num(opt.rms_factor) + " x nominal " + num(nominal.metrics.rms_att);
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
    if (st.linear) return std::abs(good - bad) <= row.resolution;
    return std::max(good, bad) / std::min(good, bad) <= 1.0 + opt.resolution;
  };
  while (!done()) {
    double mid = st.linear ? 0.5 * (good + bad) : std::sqrt(good * bad);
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

std::vector<Stress> selected_stresses(const scenario::Scenario& sc, const NominalRun& nominal, const MarginsOptions& opt) {
  const std::vector<Stress> all = stresses_for(sc, nominal, opt);
  if (opt.only.empty()) return all;
  std::vector<Stress> out;
  for (const StressChoice& c : opt.only) {
    bool found = false;
    for (const Stress& st : all) found = found || (st.kind == c.kind && (!c.direction || st.direction == *c.direction));
    if (!found) {
      std::string applicable;
      for (const Stress& st : all) applicable += (applicable.empty() ? "" : ", ") + label(st);
      throw InputError("--stress", std::string(name(c.kind)) + (c.direction ? std::string("/") + name(*c.direction) : ""),
                       "not applicable to " + sc.file + " (its stresses: " + applicable + ")");
    }
  }
  for (const Stress& st : all) {  // stresses_for's order, each once (gain[i]: each channel asked once)
    bool whole = false;
    std::vector<int> channels;
    for (const StressChoice& c : opt.only)
      if (st.kind == c.kind && (!c.direction || st.direction == *c.direction)) {
        if (c.channel < 0) whole = true;
        else if (std::find(channels.begin(), channels.end(), c.channel) == channels.end())
          channels.push_back(c.channel);
      }
    if (whole) out.push_back(st);
    for (int i : channels) {
      Stress one = st;
      one.channel = i;
      try {
        knob_of(sc, one);  // the index against the plant's actuator channels
      } catch (const InputError& e) {
        throw InputError("--stress", label(one), std::string("not applicable to ") + sc.file + ": " + e.what());
      }
      out.push_back(one);
    }
  }
  return out;
}

std::vector<MarginRow> margins(const scenario::Scenario& sc, const NominalRun& nominal, const MarginsOptions& opt,
                               const std::atomic<bool>& stop) {
  const std::vector<Stress> list = selected_stresses(sc, nominal, opt);
  std::vector<MarginRow> rows;
  ordered_parallel<MarginRow>(
      static_cast<long>(list.size()), std::max(1, opt.jobs), stop, [&](long k) { return margin_of(sc, list[k], nominal, opt); },
      [&](long, MarginRow& r) { rows.push_back(std::move(r)); });
  return rows;
}

std::optional<PeriodLimit> spectral_radius_period_limit(const scenario::Scenario& sc, double relative, double t_max) {
  if (!(sc.period > 0) || !sc.output_feedback()) return std::nullopt;
  const scenario::Problem p = scenario::build_problem(sc);
  const scenario::Knob period = scenario::Knob::compile("sampling.period", sc);
  auto radius = [&](double T) {
    scenario::Scenario at = sc;
    period.apply(at, T);  // the sensor channels follow T (noise variance P / T)
    scenario::Setup setup = scenario::make_setup(p, scenario::build_instance(at, p));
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

std::optional<DelayLimit> linearised_delay_limit(const scenario::Scenario& sc) {
  if (!(sc.period > 0) || !sc.output_feedback()) return std::nullopt;
  scenario::Scenario at = sc;
  if (!sc.actuator.given) scenario::Knob::compile("actuator.delay", sc).apply(at, 0.0);  // a block with no effect
  const scenario::Problem p = scenario::build_problem(at);
  scenario::Setup setup = scenario::make_setup(p, scenario::build_instance(at, p));
  const stability::Linearisation lin = stability::linearise(setup);
  if (!lin.has_actuator) return std::nullopt;
  return DelayLimit{lin.delay_limit, lin.delay_limit_bound, lin.stable_without_delay};
}

}  // namespace ofc::campaign
