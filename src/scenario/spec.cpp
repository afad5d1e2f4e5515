#include "scenario/spec.hpp"

namespace ofc::scenario {

const char* name(SystemType type) {
  switch (type) {
    case SystemType::rigid_body:
      return "rigid_body";
    case SystemType::rigid_bodies:
      return "rigid_bodies";
    case SystemType::manipulator:
      return "manipulator";
  }
  return "?";
}

const char* name(ControllerType type) { return type == ControllerType::output_feedback ? "output_feedback" : "passivity"; }

const char* name(controllers::VelocitySource source) {
  switch (source) {
    case controllers::VelocitySource::true_velocity:
      return "true";
    case controllers::VelocitySource::quaternion_filter:
      return "quaternion_filter";
    case controllers::VelocitySource::difference:
      return "difference";
  }
  return "?";
}

}  // namespace ofc::scenario
