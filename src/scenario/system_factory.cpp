#include "scenario/system_factory.hpp"

#include "systems/joint_space_arm.hpp"
#include "systems/manipulator.hpp"
#include "systems/rigid_bodies.hpp"
#include "systems/robot_chain.hpp"

namespace ofc::scenario {

std::shared_ptr<const systems::MechanicalSystem> make_system(const Scenario& sc, const SystemSpec& spec,
                                                             const SystemSpec* plant_spec) {
  if (spec.type != SystemType::manipulator) {
    const bool translation = plant_spec && spec.translation_inherited ? plant_spec->translation : spec.translation;
    if (plant_spec && (spec.bodies.size() != plant_spec->bodies.size() || translation != plant_spec->translation))
      throw InputError(
          sc.file, spec.key,
          "expected the same bodies and `translation` as `system` (" + std::to_string(plant_spec->bodies.size()) + " bodies)");
    std::vector<systems::RigidBodyParameters> bodies;
    for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
      const BodySpec& b = spec.bodies[i];
      // A controller model's missing mass is the plant's (it then knows the mass exactly).
      const double mass = !b.mass_given && plant_spec ? plant_spec->bodies[i].mass : b.mass;
      bodies.push_back({b.inertia, mass});
    }
    if (static_cast<int>(bodies.size()) > (translation ? kMaxP / 6 : kMaxL))
      throw InputError(sc.file, spec.key + ".bodies",
                       "expected at most " + std::to_string(translation ? kMaxP / 6 : kMaxL) + " bodies");
    return std::make_shared<systems::RigidBodies>(std::move(bodies), translation);
  }
  // Manipulator: io/ has loaded the robot file and resolved the friction this instance applies
  // (plant) or compensates (controller model); nothing here reads a file.
  if (!spec.robot) throw InputError(sc.file, spec.key + ".model", "a robot model file");
  const systems::RobotModel& robot = *spec.robot;
  // io converts every robot file (DH or URDF) to its joint list at load time.
  const int joints = robot.chain->n();
  // A controller model tracks in the plant's space (docs/reference/scenario.md `system.space`).
  const bool joint_space = plant_spec ? plant_spec->joint_space : spec.joint_space;
  if (joint_space) {
    systems::RobotChain chain = *robot.chain;
    systems::ChainFriction friction = systems::chain_friction(spec.friction);
    if (joints != systems::kArmJoints) {
      // The friction override reads 6 numbers (io/robot_file.hpp); a chain of another length has
      // its friction in its URDF and side file only.
      if (spec.friction_given)
        throw InputError(sc.file, spec.key + ".friction",
                         "no override for a " + std::to_string(joints) +
                             "-joint robot (not supported yet: give the "
                             "friction in the robot's side file " +
                             spec.model_path + ")");
      friction = plant_spec ? systems::ChainFriction::none(joints) : chain.friction;
    }
    return std::make_shared<systems::JointSpaceArm>(std::move(chain), std::move(friction));
  }
  if (joints != systems::kArmJoints)
    throw InputError(sc.file, (plant_spec ? std::string("system") : spec.key) + ".space",
                     "\"joint\": operational space needs a 6-joint arm, and " + spec.model_path + " has " +
                         std::to_string(joints) + " joints");
  systems::RobotModel model = robot;
  systems::Friction friction = spec.friction;
  return std::make_shared<systems::Manipulator>(std::move(model), std::move(friction));
}

namespace {

/// n numbers (one per joint) from `v`, or InputError at `key`.
Vec joint_values(const Scenario& sc, const std::vector<double>& v, int n, const std::string& key) {
  if (v.size() != static_cast<std::size_t>(n))
    throw InputError(sc.file, key, "expected " + std::to_string(n) + " numbers (one per joint)");
  return Vec(Eigen::Map<const Eigen::VectorXd>(v.data(), n));
}

/// Initial joint angles of an arm: `initial.q`, or the robot's rest configuration.
Vec initial_joints(const Scenario& sc, const systems::MechanicalSystem& arm) {
  if (sc.initial.q) return joint_values(sc, *sc.initial.q, arm.joint_count(), "initial.q");
  return arm.rest_joints();
}

/// The joint-space motion: the quintic from `trajectory.joints.start` (default q(0)) to `goal`
/// (default: the start, a motion at rest), as a straight line in R^n.
std::unique_ptr<trajectory::DesiredMotion> joint_motion(const Scenario& sc, const systems::MechanicalSystem& arm) {
  const TrajectorySpec& t = sc.trajectory;
  const int n = arm.joint_count();
  if (!t.attitude.empty()) throw InputError(sc.file, "trajectory.attitude", "not expected in joint space (`trajectory.joints`)");
  if (t.position_start || !t.displacement.empty())
    throw InputError(sc.file, "trajectory.position", "not expected in joint space (`trajectory.joints`)");
  const Vec start = t.joints_start ? joint_values(sc, *t.joints_start, n, "trajectory.joints.start") : initial_joints(sc, arm);
  const Vec goal = t.joints_goal ? joint_values(sc, *t.joints_goal, n, "trajectory.joints.goal") : start;
  for (int j = 0; j < n; ++j) {
    const systems::JointInfo jt = arm.joint(j);
    if (goal[j] < jt.lower || goal[j] > jt.upper || start[j] < jt.lower || start[j] > jt.upper)
      throw InputError(sc.file, "trajectory.joints",
                       "start and goal within the joint limits (joint '" + jt.name + "': [" + std::to_string(jt.lower) + ", " +
                           std::to_string(jt.upper) + "])");
  }
  return std::make_unique<trajectory::DesiredMotion>(t.duration, start, Vec(goal - start),
                                                     std::vector<trajectory::AttitudeMotion>{});
}

}  // namespace

std::unique_ptr<trajectory::DesiredMotion> make_motion(const Scenario& sc, const systems::MechanicalSystem& plant) {
  if (plant.joint_space()) return joint_motion(sc, plant);
  const systems::Layout L = plant.layout();
  const TrajectorySpec& t = sc.trajectory;
  if (t.joints_start || t.joints_goal)
    throw InputError(sc.file, "trajectory.joints", "only in joint space (`\"system\": {\"space\": \"joint\"}`)");
  if (static_cast<int>(t.attitude.size()) != L.l)
    throw InputError(sc.file, "trajectory.attitude", "expected " + std::to_string(L.l) + " entries (one per body)");
  // Free bodies start their rotation from [1, 0, 0, 0] by default; the arm from its initial pose.
  systems::Configuration X0;
  X0.Q[0] = Quaternion::identity();
  const bool arm = plant.joint_count() > 0;
  if (arm) plant.configuration(initial_joints(sc, plant).data(), X0);  // FK(q(0))
  std::vector<trajectory::AttitudeMotion> att;
  for (const auto& a : t.attitude) att.push_back({a.start.value_or(X0.Q[0]), a.axis.normalized(), a.angle});
  Vec start = Vec::Zero(L.n), dx = Vec::Zero(L.n);
  if (arm) start = X0.x;
  if (L.n == 0 && (t.position_start || !t.displacement.empty()))
    throw InputError(sc.file, "trajectory.position", "not expected: this system has no position coordinates");
  if (L.n > 0) {
    auto vec_n = [&](const std::vector<double>& v, const std::string& key) {
      if (v.size() != static_cast<std::size_t>(L.n))
        throw InputError(sc.file, key, "expected " + std::to_string(L.n) + " numbers (3 per body)");
      return Vec(Eigen::Map<const Eigen::VectorXd>(v.data(), L.n));
    };
    if (t.position_start) start = vec_n(*t.position_start, "trajectory.position.start");
    else if (!sc.initial.position.empty())
      for (std::size_t i = 0; i < sc.initial.position.size() && 3 * i < static_cast<std::size_t>(L.n); ++i)
        start.segment<3>(3 * i) = sc.initial.position[i];
    if (!t.displacement.empty()) dx = vec_n(t.displacement, "trajectory.position.displacement");
  }
  return std::make_unique<trajectory::DesiredMotion>(t.duration, start, dx, std::move(att));
}

StateVec initial_state(const Scenario& sc, const systems::MechanicalSystem& plant, const trajectory::DesiredMotion& motion) {
  if (const int n = plant.joint_count(); n > 0) {  // an arm: s = [q; qdot]
    StateVec s = StateVec::Zero(plant.state_size());
    s.head(n) = initial_joints(sc, plant);
    if (sc.initial.qdot) s.tail(n) = joint_values(sc, *sc.initial.qdot, n, "initial.qdot");
    return s;
  }
  const int k = plant.free_body_count();
  if (k == 0) throw InputError(sc.file, "system.type", "an initial state for this system type");
  const bool translation = plant.layout().n > 0;
  const std::vector<int> quaternion_offset = plant.quaternion_blocks();
  const systems::Layout L = plant.layout();
  const InitialSpec& in = sc.initial;
  auto check_count = [&](std::size_t size, const char* key) {
    if (size != 0 && size != static_cast<std::size_t>(k))
      throw InputError(sc.file, std::string("initial.") + key, "expected " + std::to_string(k) + " entries (one per body)");
  };
  check_count(in.attitude.size(), "attitude");
  check_count(in.attitude_error.size(), "attitude_error");
  check_count(in.position.size(), "position");
  check_count(in.velocity.size(), "velocity");
  check_count(in.linear_velocity.size(), "linear_velocity");
  if (!translation && !in.position.empty()) throw InputError(sc.file, "initial.position", "not expected without translation");
  if (!translation && !in.linear_velocity.empty())
    throw InputError(sc.file, "initial.linear_velocity", "not expected without translation");

  trajectory::DesiredState d;
  motion.evaluate(0.0, d);
  StateVec s = StateVec::Zero(plant.state_size());
  const int nc = plant.coordinate_count();
  for (int i = 0; i < k; ++i) {
    if (translation) s.segment<3>(3 * i) = in.position.empty() ? Vector3d(d.X_d.x.segment<3>(3 * i)) : in.position[i];
    Quaternion Q = d.X_d.Q[i];
    if (!in.attitude.empty()) Q = in.attitude[i];
    if (!in.attitude_error.empty()) {
      // eps~_d(0) given with eta~_d(0) > 0: Q~_d = Q^-1 * Q_d, so Q = Q_d * Q~_d^-1.
      const Vector3d e = in.attitude_error[i];
      const Quaternion Qt(std::sqrt(1.0 - e.squaredNorm()), e);
      Q = d.X_d.Q[i] * Qt.inverse();
    }
    s.segment<4>(quaternion_offset[static_cast<std::size_t>(i)]) = Q.to_vector();
    if (!in.velocity.empty()) s.segment<3>(nc + L.n + 3 * i) = in.velocity[i];
    if (!in.linear_velocity.empty()) s.segment<3>(nc + 3 * i) = in.linear_velocity[i];
  }
  return s;
}

}  // namespace ofc::scenario
