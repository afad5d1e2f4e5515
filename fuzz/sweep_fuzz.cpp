/// libFuzzer harness: a sweep file as `ofc sweep` reads it (io::load_sweep, its `base` resolved
/// in the harness's copy of configs/), then what `ofc sweep` does before its first run, bounded:
/// the campaign (base problem and model bounds) and, for sweeps of up to 64 runs (a fuzzed grid
/// may hold 10^9), every run's scenario with its overrides applied, parsed and assembled
/// (Sweep::validate). Only InputError may escape; anything else is a finding.
#include "campaign/sweep.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/sweep_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ofc::fuzz::write_input(data, size, "sweep_input.json");
  try {
    const ofc::campaign::SweepSpec spec = ofc::io::load_sweep(path);
    const ofc::campaign::Sweep sweep(spec, {});
    if (sweep.plan().run_count() <= 64) sweep.validate();  // every run's scenario, as `ofc sweep` before its first run
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
