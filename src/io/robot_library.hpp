#pragma once
/// Robot model files loaded once and shared: a campaign parses thousands of scenario variants
/// that name the same robot file, and none of them may touch the disk again (the runs of a sweep
/// read no file). Thread-safe: lookups take a mutex (a file is loaded once, under the lock).
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "systems/robot_model.hpp"

namespace ofc::io {

class RobotLibrary {
 public:
  /// The model at `path` (resolved, as written into a SystemSpec), loaded on first use. Throws
  /// InputError for a missing or invalid file.
  std::shared_ptr<const systems::RobotModel> get(const std::string& path);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const systems::RobotModel>> models_;
};

}  // namespace ofc::io
