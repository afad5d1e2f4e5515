#include "io/robot_library.hpp"

#include "io/robot_file.hpp"

namespace ofc::io {

std::shared_ptr<const systems::RobotModel> RobotLibrary::get(const std::string& path) {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = models_[path];
  if (!slot) slot = std::make_shared<const systems::RobotModel>(load_robot_model(path));
  return slot;
}

}  // namespace ofc::io
