// Knobs of the `trajectory` and `initial` blocks (the rows of scenario/knob.cpp's table).
#include <type_traits>

#include "scenario/knob_reader.hpp"

namespace ofc::scenario::knobs {

Setter trajectory_duration(const Match&) {
  return [](Scenario& s, const KnobValue& v) { s.trajectory.duration = Reader(s, "trajectory.duration", v).positive(); };
}

namespace {

/// `trajectory.attitude[i]`: one of the base's entries (one per body with an attitude).
std::size_t attitude_entry(const Match& m) {
  check_index(m, m.indices[0], static_cast<long>(m.base.trajectory.attitude.size()),
              std::to_string(m.base.trajectory.attitude.size()) + " trajectory.attitude entries in the base scenario");
  return static_cast<std::size_t>(m.indices[0]);
}

}  // namespace

Setter trajectory_angle(const Match& m) {
  const std::size_t i = attitude_entry(m);
  return [i, path = m.path](Scenario& s, const KnobValue& v) { s.trajectory.attitude[i].angle = Reader(s, path, v).number(); };
}

Setter trajectory_axis(const Match& m) {
  const std::size_t i = attitude_entry(m);
  const long j = m.indices.size() > 1 ? m.indices[1] : -1;
  check_index(m, j, 3, "an axis has 3 components");
  return [i, j, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    Vector3d& axis = s.trajectory.attitude[i].axis;
    if (j >= 0) axis[j] = r.number();
    else
      axis = r.vector3();
    if (!(axis.norm() > 1e-12)) r.fail("a non-zero axis");
  };
}

Setter trajectory_start(const Match& m) {
  const std::size_t i = attitude_entry(m);
  return
      [i, path = m.path](Scenario& s, const KnobValue& v) { s.trajectory.attitude[i].start = Reader(s, path, v).quaternion(); };
}

/// `trajectory.position.start`, `.displacement` and their elements: n numbers (3 per body).
Setter trajectory_position(const Match& m) {
  if (m.sizes.n == 0 || m.sizes.l == 0) not_a_knob(m, "not expected: this system has no position motion (`trajectory.position`)");
  const bool start = m.words[0] == "start";
  const long j = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, j, m.sizes.n, std::to_string(m.sizes.n) + " position coordinates");
  return [start, j, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    std::vector<double>* target = &s.trajectory.displacement;
    if (start) {
      if (!s.trajectory.position_start && j >= 0) r.fail("a base scenario that writes trajectory.position.start");
      if (!s.trajectory.position_start) s.trajectory.position_start.emplace();
      target = &*s.trajectory.position_start;
    }
    if (j < 0) *target = r.numbers();
    else if (j < static_cast<long>(target->size()))
      (*target)[static_cast<std::size_t>(j)] = r.number();
    else
      r.fail("a base scenario with an element " + std::to_string(j) + " there");
  };
}

/// `initial.q`, `initial.qdot` and their elements: one number per joint of the arm.
Setter initial_joints(const Match& m) {
  const int joints = m.sizes.joints;
  if (joints == 0)
    not_a_knob(m,
               "not an initial state of free bodies (initial.attitude, .attitude_error, .velocity, .position, .linear_velocity)");
  const bool q = m.words[0] == "q";
  const long i = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, i, joints, std::to_string(joints) + " joints");
  return [q, i, joints, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    auto& target = q ? s.initial.q : s.initial.qdot;
    if (i < 0) target = r.numbers(static_cast<std::size_t>(joints));
    else if (target)
      (*target)[static_cast<std::size_t>(i)] = r.number();
    else
      r.fail("a base scenario that writes initial." + std::string(q ? "q" : "qdot") + " (" + std::to_string(joints) + " joints)");
  };
}

namespace {

/// A per-body list of the initial state (`initial.attitude` ...): the whole list, one body's
/// entry `[i]` or one component `[i][j]`.
template <class T, class Read>
Setter per_body(std::vector<T> InitialSpec::*field, const Match& m, Read read) {
  constexpr long components = static_cast<long>(sizeof(T) / sizeof(double));
  const long i = m.indices.empty() ? -1 : m.indices[0];
  const long j = m.indices.size() > 1 ? m.indices[1] : -1;
  const int bodies = m.sizes.bodies;
  check_index(m, i, bodies, std::to_string(bodies) + (bodies == 1 ? " body" : " bodies"));
  check_index(m, j, components, "an entry has " + std::to_string(components) + " components");
  return [=, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    std::vector<T>& list = s.initial.*field;
    if (i < 0) {
      list.clear();
      if (v.kind == KnobValue::Kind::rows)
        for (const auto& row : v.rows) list.push_back(read(Reader(s, path, KnobValue::of_numbers(row))));
      else
        list.push_back(read(r));  // one body's entry, bare
      return;
    }
    if (static_cast<std::size_t>(i) >= list.size())
      r.fail("a base scenario whose " + path.substr(0, path.find('[')) + " has an entry " + std::to_string(i) + " (of " +
             std::to_string(bodies) + ")");
    if (j < 0) {
      list[static_cast<std::size_t>(i)] = read(r);
    } else {
      Eigen::Matrix<double, Eigen::Dynamic, 1> c(components);
      if constexpr (std::is_same_v<T, Quaternion>) c = list[static_cast<std::size_t>(i)].to_vector();
      else
        c = list[static_cast<std::size_t>(i)];
      c[j] = r.number();
      list[static_cast<std::size_t>(i)] =
          read(Reader(s, path, KnobValue::of_numbers(std::vector<double>(c.data(), c.data() + c.size()))));
    }
  };
}

}  // namespace

/// `initial.attitude`, `.attitude_error`, `.velocity`, `.position`, `.linear_velocity` of free bodies.
Setter initial_per_body(const Match& m) {
  const std::string& k = m.words[0];
  if (m.sizes.bodies == 0) not_a_knob(m, "not an initial state of the manipulator (initial.q, initial.qdot)");
  auto vec3 = [](const Reader& r) { return r.vector3(); };
  if (k == "attitude")
    return per_body<Quaternion>(&InitialSpec::attitude, m, [](const Reader& r) {
      if (!r.scenario().initial.attitude_error.empty())
        r.fail("either `attitude` or `attitude_error`, not both (the base has attitude_error)");
      return r.quaternion();
    });
  if (k == "attitude_error")
    return per_body<Vector3d>(&InitialSpec::attitude_error, m, [](const Reader& r) {
      if (!r.scenario().initial.attitude.empty())
        r.fail("either `attitude` or `attitude_error`, not both (the base has attitude)");
      const Vector3d e = r.vector3();
      if (!(e.norm() < 1.0)) r.fail("a quaternion vector part with norm below 1 (eta~_d(0) > 0)");
      return e;
    });
  if (k == "velocity") return per_body<Vector3d>(&InitialSpec::velocity, m, vec3);
  if (m.sizes.n == 0) not_a_knob(m, "not expected without translation");
  return per_body<Vector3d>(k == "position" ? &InitialSpec::position : &InitialSpec::linear_velocity, m, vec3);
}

}  // namespace ofc::scenario::knobs
