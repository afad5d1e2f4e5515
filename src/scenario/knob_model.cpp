// Knobs of the plant (`system`) and the controller's model (`controller_model`), and the two
// stresses of `ofc margins` that scale them (Knob::model_scale, Knob::friction_scale).
#include <cmath>

#include "math/inertia.hpp"
#include "scenario/knob_reader.hpp"
#include "systems/robot_chain.hpp"

namespace ofc::scenario {

namespace knobs {

/// The controller model a knob edits: the scenario's, or one written out as a `controller_model`
/// block that names only what the knob sets (the rest is the plant's, as the reader resolves it).
SystemSpec& model_of(Scenario& s, bool controller) {
  if (!controller) return s.system;
  if (!s.controller_model) {
    SystemSpec m;
    m.type = s.system.type;
    m.key = "controller_model";
    m.translation_inherited = true;
    for (BodySpec b : s.system.bodies) {
      b.mass_given = false;  // the plant's mass, as a controller model that leaves it out
      m.bodies.push_back(b);
    }
    m.model_path = s.system.model_path;
    m.robot = s.system.robot;  // friction: none, unless a knob sets it
    s.controller_model = std::move(m);
  }
  return *s.controller_model;
}

namespace {

bool of_controller(const Match& m) { return m.words[0] == "controller_model"; }

}  // namespace

/// `<model>.inertia` and its diagonal element `[i]` (rigid_body).
Setter body_inertia(const Match& m) {
  if (m.base.system.type != SystemType::rigid_body)
    not_a_knob(m, std::string("not a setting of the ") + name(m.base.system.type) + " that a knob may vary");
  const bool controller = of_controller(m);
  const long i = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, i, 3, "a diagonal element of the 3x3 inertia");
  return [controller, i, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    Matrix3d& I = model_of(s, controller).bodies[0].inertia;
    if (i >= 0) {
      Matrix3d J = I;
      J(i, i) = r.number();
      if (!symmetric_positive_definite(J)) r.fail("a diagonal element that keeps the inertia positive definite");
      I = J;
    } else {
      I = r.inertia();
    }
  };
}

/// `<model>.bodies[i].inertia`, `.mass` (rigid_bodies).
Setter bodies_entry(const Match& m) {
  if (m.base.system.type != SystemType::rigid_bodies)
    not_a_knob(m, std::string("not a setting of the ") + name(m.base.system.type) + " that a knob may vary");
  const bool controller = of_controller(m);
  const SystemSpec* model = controller ? (m.base.controller_model ? &*m.base.controller_model : nullptr) : &m.base.system;
  const std::size_t i = static_cast<std::size_t>(m.indices[0]);
  check_index(m, m.indices[0], m.sizes.bodies, std::to_string(m.sizes.bodies) + " bodies");
  if (!model || i >= model->bodies.size())
    not_a_knob(m, "the base scenario has no " + m.words[0] + ".bodies[" + std::to_string(i) + "]");
  if (m.words[1] == "inertia")
    return [controller, i, path = m.path](Scenario& s, const KnobValue& v) {
      model_of(s, controller).bodies[i].inertia = Reader(s, path, v).inertia();
    };
  return [controller, i, path = m.path](Scenario& s, const KnobValue& v) {
    BodySpec& b = model_of(s, controller).bodies[i];
    b.mass = Reader(s, path, v).positive();
    b.mass_given = true;
  };
}

/// `<model>.friction.{Fv,Fc,Fs,vs,eps}` and one joint's `[j]` (the arm). The override holds one
/// number per joint of a 6-joint arm (io/robot_file.hpp); an arm of another length has its
/// friction in its robot files only, as the scenario reader says.
Setter friction(const Match& m) {
  const int joints = m.sizes.joints;
  if (joints == 0) not_a_knob(m, std::string("not a setting of the ") + name(m.base.system.type) + " that a knob may vary");
  if (joints != 6)
    not_a_knob(m, "no friction override for a " + std::to_string(joints) +
                      "-joint robot (not supported yet: its friction is in its robot files)");
  const bool controller = of_controller(m);
  const std::string key = m.words[1];
  const long j = m.indices.empty() ? -1 : m.indices[0];
  check_index(m, j, joints, std::to_string(joints) + " joints");
  return [=, path = m.path](Scenario& s, const KnobValue& v) {
    const Reader r(s, path, v);
    SystemSpec& model = model_of(s, controller);
    if (model.friction_none) r.fail("a base scenario whose " + model.key + ".friction is an object (it is \"none\")");
    if (!model.friction_given) {  // a friction object's missing keys keep the robot file's values
      model.friction = model.robot->friction;
      model.friction_given = true;
    }
    const bool shape = key == "vs" || key == "eps";  // > 0; the levels are >= 0
    const auto ok = [shape](double x) { return shape ? x > 0 : x >= 0; };
    const std::string expected = shape ? "a positive number" : "a non-negative number";
    systems::Friction& f = model.friction;
    Vector6d& target = key == "Fv" ? f.Fv : key == "Fc" ? f.Fc : key == "Fs" ? f.Fs : key == "vs" ? f.vs : f.eps;
    if (j >= 0) {
      const double x = v.kind == KnobValue::Kind::number ? v.number : NAN;
      if (!std::isfinite(x) || !ok(x)) r.fail(expected);
      target[j] = x;
    } else {
      const auto x = r.number_or_numbers(ok, expected + " or 6 of them, one per joint");
      if (x.size() != 1 && x.size() != 6) r.fail(expected + " or 6 of them, one per joint");
      for (int q = 0; q < 6; ++q) target[q] = x.size() == 1 ? x[0] : x[static_cast<std::size_t>(q)];
    }
    if (key == "Fs") model.friction_Fs_given = true;
    if (!model.friction_Fs_given) model.friction.Fs = model.friction.Fc;  // a missing Fs means Fc
  };
}

}  // namespace knobs

Knob Knob::model_scale(const Scenario&) {
  return Knob("model_scale", true, [](Scenario& s, const KnobValue& v) {
    const double f = knobs::Reader(s, "model_scale", v).positive();
    SystemSpec& m = knobs::model_of(s, true);
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      BodySpec& b = m.bodies[i];
      // A controller model's missing mass is the plant's: write it out to scale it.
      const double mass = b.mass_given || i >= s.system.bodies.size() ? b.mass : s.system.bodies[i].mass;
      b.inertia *= f;
      b.mass = mass * f;
      b.mass_given = true;
    }
    if (m.robot) {
      systems::RobotModel robot = *m.robot;
      for (auto& link : robot.links) {
        link.m *= f;
        link.I *= f;
      }
      robot.rotor_inertia *= f;
      if (robot.chain) {  // a URDF robot: its joint list carries the inertias
        systems::RobotChain chain = *robot.chain;
        for (auto& j : chain.joints) {
          j.inertial.m *= f;
          j.inertial.I *= f;
        }
        chain.rotor_inertia *= f;
        robot.chain = std::make_shared<const systems::RobotChain>(std::move(chain));
      }
      m.robot = std::make_shared<const systems::RobotModel>(std::move(robot));
    }
  });
}

Knob Knob::friction_scale(const Scenario&) {
  return Knob("friction_scale", true, [](Scenario& s, const KnobValue& v) {
    const double f = knobs::Reader(s, "friction_scale", v).positive();
    knobs::model_of(s, true);  // the controller's default model (the plant's robot without friction) stays so
    s.system.friction.Fv *= f;
    s.system.friction.Fc *= f;
    s.system.friction.Fs *= f;
  });
}

}  // namespace ofc::scenario
