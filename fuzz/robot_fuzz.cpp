/// libFuzzer harness: a robot model file as a manipulator scenario's `system.model` is read
/// (io::load_robot_model: the one text-to-JSON function, then parse_robot_model). Only
/// io::InputError may escape; anything else is a finding.
#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/robot_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ofc::fuzz::write_input(data, size, "robot_input.json");
  try {
    (void)ofc::io::load_robot_model(path);
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
