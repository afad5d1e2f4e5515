/// libFuzzer harness: a scenario file as `ofc simulate` reads it (io::load_scenario: the one
/// text-to-JSON function, then parse_scenario), then the simulation setup it would run
/// (build_setup: plant, controller model, desired motion, gains, sensor channels, initial state),
/// without integrating. Only io::InputError may escape the loader; anything else is a finding.
#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/scenario.hpp"
#include "scenario/assembly.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ofc::fuzz::write_input(data, size, "scenario_input.json");
  try {
    const ofc::scenario::Scenario scenario = ofc::io::load_scenario(path);
    const ofc::scenario::Setup setup = ofc::scenario::build_setup(scenario);
    (void)setup;
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
