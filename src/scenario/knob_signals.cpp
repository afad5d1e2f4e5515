// Knobs of the `sensor`, `actuator` and `simulation` blocks (the rows of scenario/knob.cpp's table).
#include <cmath>

#include "scenario/knob_reader.hpp"

namespace ofc::scenario::knobs {

namespace {

/// A sensor block exists once a knob writes into it; continuous time ignores it (as the reader does).
SensorSpec& sensor_of(Scenario& s) {
  s.sensor.given = true;
  s.sensor.present = s.period > 0.0;
  return s.sensor;
}

long index_of(const Match& m) { return m.indices.empty() ? -1 : m.indices[0]; }

}  // namespace

Setter sensor_noise_power(const Match&) {
  return [](Scenario& s, const KnobValue& v) {
    const Reader r(s, "sensor.noise_power", v);
    if (!s.sensor.noise_std.empty()) r.fail("either `noise_power` or `noise_std`, not both (the base has noise_std)");
    sensor_of(s).noise_power = r.non_negative();
  };
}

Setter sensor_noise_std(const Match& m) {
  const long i = index_of(m);
  const int channels = m.sizes.coordinates;
  check_index(m, i, channels, std::to_string(channels) + " sensor channels");
  return [i, channels, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    if (s.sensor.noise_power) r.fail("either `noise_power` or `noise_std`, not both (the base has noise_power)");
    auto& sd = sensor_of(s).noise_std;
    if (i >= 0) set_element(sd, i, channels, r.non_negative(), r);
    else
      sd = r.number_or_numbers([](double x) { return x >= 0; }, "a non-negative number or an array of them");
  };
}

Setter sensor_bits(const Match& m) {
  const long i = index_of(m);
  const int channels = m.sizes.coordinates;
  check_index(m, i, channels, std::to_string(channels) + " sensor channels");
  return [i, channels, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    auto& b = sensor_of(s).bits;
    if (i >= 0) {
      set_element(b, i, channels, r.integer(0, 52, "a number of bits between 0 (this channel not quantised) and 52"), r);
    } else if (v.kind == KnobValue::Kind::number) {
      b = {r.integer(1, 52, "a number of bits between 1 and 52 (leave `bits` out for no quantiser)")};
    } else {
      const auto all = r.number_or_numbers([](double x) { return std::floor(x) == x && x >= 0 && x <= 52; },
                                           "an array of bit counts between 0 and 52");
      b.assign(all.begin(), all.end());
    }
  };
}

Setter sensor_range(const Match&) {
  return [](Scenario& s, const KnobValue& v) {
    const Reader r(s, "sensor.range", v);
    std::vector<std::vector<double>> rows =
        v.kind == KnobValue::Kind::rows ? v.rows : std::vector<std::vector<double>>{r.numbers(2)};
    std::vector<std::pair<double, double>> ranges;
    for (const auto& row : rows) {
      if (row.size() != 2 || !(row[1] > row[0]) || !std::isfinite(row[0]) || !std::isfinite(row[1]))
        r.fail("a range [lo, hi] with hi > lo, or one per channel");
      ranges.emplace_back(row[0], row[1]);
    }
    sensor_of(s).ranges = std::move(ranges);
  };
}

Setter sensor_seed(const Match&) {
  return [](Scenario& s, const KnobValue& v) {
    sensor_of(s).seed =
        static_cast<std::uint64_t>(Reader(s, "sensor.seed", v).integer(0, 9007199254740992L, "a non-negative integer seed"));
  };
}

Setter actuator_delay(const Match& m) {
  return [path = m.path](Scenario& s, const KnobValue& v) {
    s.actuator.delay = Reader(s, path, v).non_negative();
    s.actuator.given = true;
  };
}

/// `actuator.limit`, `actuator.rate_limit`, `actuator.gain`: a number for every channel, an array,
/// or `[i]` one of the plant's actuator channels (u for free bodies, one torque per joint for an arm).
Setter actuator_limits(const Match& m) {
  const std::string word = m.words[0];
  const long i = index_of(m);
  const int channels = m.sizes.commands;
  check_index(m, i, channels, std::to_string(channels) + " actuator channels");
  return [word, i, channels, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    std::vector<double>& field = word == "limit" ? s.actuator.limit : word == "gain" ? s.actuator.gain : s.actuator.rate_limit;
    if (word == "gain" && i >= 0 && field.empty()) field.assign(1, 1.0);  // the channels not set keep 1
    if (i >= 0) set_element(field, i, channels, r.positive(), r);
    else
      field = r.number_or_numbers([](double x) { return x > 0; }, "a positive number or an array of them, one per channel");
    s.actuator.given = true;
  };
}

/// The numeric `simulation` options and `integrator`/`method`.
Setter simulation_setting(const Match& m) {
  const std::string& k = m.words[0];
  using S = SimulationSpec;
  const std::string path = m.path;
  auto positive = [path](double S::*field) -> Setter {
    return [field, path](Scenario& s, const KnobValue& v) { s.simulation.*field = Reader(s, path, v).positive(); };
  };
  auto non_negative = [path](double S::*field) -> Setter {
    return [field, path](Scenario& s, const KnobValue& v) { s.simulation.*field = Reader(s, path, v).non_negative(); };
  };
  if (k == "t_final")
    return [](Scenario& s, const KnobValue& v) { s.simulation.t_final = Reader(s, "simulation.t_final", v).positive(); };
  if (k == "rtol") return positive(&S::rtol);
  if (k == "atol") return positive(&S::atol);
  if (k == "log_period") return positive(&S::log_period);
  if (k == "min_singular_value") return non_negative(&S::min_singular_value);
  if (k == "max_step") return non_negative(&S::max_step);
  if (k == "max_seconds") return positive(&S::max_seconds);
  if (k == "max_steps")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.max_steps =
          Reader(s, "simulation.max_steps", v).integer(1, 1L << 62, "a positive integer (the run's budget of integrator steps)");
    };
  if (k == "log_every")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.log_every = static_cast<int>(Reader(s, "simulation.log_every", v).integer(1, 1L << 30, "a positive integer"));
    };
  if (k == "order")
    return [](Scenario& s, const KnobValue& v) {
      s.simulation.order =
          static_cast<int>(Reader(s, "simulation.order", v).integer(2, 8, "an explicit Runge-Kutta order between 2 and 8"));
    };
  if (k == "integrator")
    return [](Scenario& s, const KnobValue& v) {
      const bool erk = Reader(s, "simulation.integrator", v).word({"cvode", "arkode_erk"}) == "arkode_erk";
      const bool bdf = s.simulation.integrator == simulation::Method::cvode_bdf;
      s.simulation.integrator = erk   ? simulation::Method::arkode_erk
                                : bdf ? simulation::Method::cvode_bdf
                                      : simulation::Method::cvode_adams;
    };
  // method
  return [](Scenario& s, const KnobValue& v) {
    const bool bdf = Reader(s, "simulation.method", v).word({"adams", "bdf"}) == "bdf";
    if (s.simulation.integrator != simulation::Method::arkode_erk)  // CVODE's method; ERK has none
      s.simulation.integrator = bdf ? simulation::Method::cvode_bdf : simulation::Method::cvode_adams;
  };
}

}  // namespace ofc::scenario::knobs
