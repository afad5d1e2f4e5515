#include "io/robot_library.hpp"

#include "io/robot_file.hpp"
#include "io/urdf_file.hpp"
#include "systems/robot_chain.hpp"

namespace ofc::io {

namespace {

/// A URDF robot as a RobotModel: the chain, and for 6 joints its per-joint data in the DH model's
/// fields too (systems/robot_model.hpp).
systems::RobotModel model_from_urdf(const std::string& path) {
  UrdfRobot urdf = load_urdf(path);
  systems::RobotModel m;
  const systems::RobotChain& c = urdf.chain;
  m.name = c.name;
  m.gravity = c.gravity;
  if (c.n() == systems::kArmJoints) {
    m.rotor_inertia = c.rotor_inertia;
    m.friction = {c.friction.Fv, c.friction.Fc, c.friction.Fs, c.friction.vs, c.friction.eps};
    m.q_rest = c.q_rest;
    for (int j = 0; j < c.n(); ++j) {
      m.limits.lower[j] = c.joints[j].lower;
      m.limits.upper[j] = c.joints[j].upper;
    }
  }
  m.notes = std::move(urdf.warnings);
  m.chain = std::make_shared<const systems::RobotChain>(std::move(urdf.chain));
  return m;
}

}  // namespace

std::shared_ptr<const systems::RobotModel> RobotLibrary::get(const std::string& path) {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = models_[path];
  if (!slot)
    slot = std::make_shared<const systems::RobotModel>(is_urdf_path(path) ? model_from_urdf(path) : load_robot_model(path));
  return slot;
}

}  // namespace ofc::io
