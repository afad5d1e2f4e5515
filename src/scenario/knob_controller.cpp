// Knobs of the `controller` and `sampling` blocks (the rows of scenario/knob.cpp's table).
#include <cmath>

#include "scenario/knob_reader.hpp"

namespace ofc::scenario::knobs {

namespace {

GainSpec& gain(ControllerSpec& c, const std::string& k) {
  if (k == "Kp") return c.Kp;
  if (k == "Kv") return c.Kv;
  if (k == "Lambda_d") return c.Lambda_d;
  if (k == "Lp") return c.Lp;
  if (k == "Lv") return c.Lv;
  return c.Lambda_e;
}

/// The observer's gains exist for the output-feedback controller only.
void check_gain(const Match& m) {
  const std::string& k = m.words[0];
  if (!m.base.output_feedback() && (k == "Lp" || k == "Lv" || k == "Lambda_e"))
    not_a_knob(m, std::string("not a setting of the ") + name(m.base.controller.type) + " controller");
}

}  // namespace

Setter gain_whole(const Match& m) {
  check_gain(m);
  return [k = m.words[0]](Scenario& s, const KnobValue& v) {
    GainSpec& g = gain(s.controller, k);
    g.value = Reader(s, "controller." + k, v).positive();
    g.scalar = true;
    g.given = true;
    g.position.clear();
    g.attitude.clear();
  };
}

/// `controller.<gain>.position`, `.attitude` and their elements `[i]`: n position entries and l
/// attitude blocks, as the plant's layout has them (joint space: n = joints, l = 0).
Setter gain_block(const Match& m) {
  check_gain(m);
  const bool pos = m.words[1] == "position";
  const int n = m.sizes.n, count = pos ? n : m.sizes.l;
  if (pos && n == 0) not_a_knob(m, "not expected: this system has no position coordinates (n = 0)");
  const long element = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, element, count, pos ? std::to_string(n) + " position entries" : std::to_string(count) + " attitude blocks");
  return [k = m.words[0], pos, count, element, has_position = n > 0, path = m.path](Scenario& s, const KnobValue& v) {
    GainSpec& g = gain(s.controller, k);
    if (g.scalar) {  // a gain written as one number: into its blocks first
      g.scalar = false;
      g.attitude = {g.value};
      if (has_position) g.position = {g.value};
    }
    std::vector<double>& b = pos ? g.position : g.attitude;
    const Reader r(s, path, v);
    if (element >= 0) set_element(b, element, count, r.positive(), r);
    else
      b = r.number_or_numbers([](double x) { return x > 0; }, "a positive number or a non-empty array of positive numbers");
    g.given = true;
  };
}

Setter filter_tau(const Match& m) {
  if (m.base.output_feedback()) not_a_knob(m, "not a setting of the output_feedback controller");
  return [](Scenario& s, const KnobValue& v) { s.controller.filter_tau = Reader(s, "controller.filter_tau", v).positive(); };
}

Setter velocity_source(const Match& m) {
  if (m.base.output_feedback()) not_a_knob(m, "not a setting of the output_feedback controller");
  return [](Scenario& s, const KnobValue& v) {
    const Reader r(s, "controller.velocity", v);
    const std::string& w = r.word({"true", "quaternion_filter", "difference"});
    s.controller.velocity = w == "true"         ? controllers::VelocitySource::true_velocity
                            : w == "difference" ? controllers::VelocitySource::difference
                                                : controllers::VelocitySource::quaternion_filter;
    if (s.controller.velocity == controllers::VelocitySource::quaternion_filter && !(s.controller.filter_tau > 0))
      r.fail("a velocity source whose settings the base scenario has (`quaternion_filter` needs controller.filter_tau)");
    if (s.controller.velocity == controllers::VelocitySource::difference && s.period == 0.0)
      r.fail("`true` or `quaternion_filter` in continuous time (`difference` needs sampling.period > 0)");
  };
}

/// v_e(0): the whole list (p numbers), or element `[i]` of the base's list.
Setter initial_velocity_estimate(const Match& m) {
  if (!m.base.output_feedback()) not_a_knob(m, "not a setting of the passivity controller");
  const long i = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, i, m.sizes.n + 3 * m.sizes.l, "p = n + 3l = " + std::to_string(m.sizes.n + 3 * m.sizes.l) + " entries");
  return [i, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    auto& e = s.controller.initial_velocity_estimate;
    if (i < 0) e = r.numbers();
    else if (i < static_cast<long>(e.size()))
      e[static_cast<std::size_t>(i)] = r.number();
    else
      r.fail("a base scenario that writes controller.initial_velocity_estimate");
  };
}

Setter sampling_period(const Match&) {
  return [](Scenario& s, const KnobValue& v) {
    const Reader r(s, "sampling.period", v);
    s.period = r.non_negative();
    if (s.period == 0.0 && s.controller.velocity == controllers::VelocitySource::difference && !s.output_feedback())
      r.fail("a period > 0: `difference` velocity needs sampling.period > 0");
    s.sensor.present = s.sensor.given && s.period > 0.0;  // continuous time ignores the sensor
  };
}

}  // namespace ofc::scenario::knobs
