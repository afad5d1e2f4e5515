/// libFuzzer harness: a URDF robot file as a manipulator scenario's `system.model` names it
/// (io::load_urdf: tinyxml2 for well-formedness and lines, urdfdom, the chain reader, and the side
/// file `<stem>.robot.json`). The input up to its first NUL byte is the URDF; what follows the NUL,
/// if there is one, is the side file (no NUL: no side file), so both readers and their interplay
/// (tip_link, friction and rest_configuration per joint) are fuzzed. A chain that loads is then
/// used as the simulator uses it: forward dynamics at the rest configuration, which must be finite
/// for finite inputs or the reader let a non-physical value through. Only io::InputError may
/// escape; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/urdf_file.hpp"
#include "systems/forward_dynamics.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t urdf_size = nul ? static_cast<std::size_t>(nul - data) : size;
  const std::string path = ofc::fuzz::write_input(data, urdf_size, "urdf_input.urdf");
  const std::string side = ofc::io::urdf_side_path(path);
  if (nul) (void)ofc::fuzz::write_input(nul + 1, size - urdf_size - 1, "urdf_input.robot.json");
  else
    std::remove(side.c_str());
  try {
    const ofc::io::UrdfRobot robot = ofc::io::load_urdf(path);
    const ofc::systems::RobotChain& c = robot.chain;
    if (c.n() < 1 || c.n() > ofc::systems::kMaxJoints) std::abort();  // the reader promises a usable chain
    const ofc::systems::JointVec zero = ofc::systems::JointVec::Zero(c.n());
    const ofc::systems::JointVec qdd = ofc::systems::forward_dynamics(c, c.q_rest, zero, zero);
    if (!qdd.allFinite()) std::abort();  // a singular mass matrix or a non-finite value passed the reader
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
