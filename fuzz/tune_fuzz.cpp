/// libFuzzer harness: a tune file as `ofc tune` reads it (io::load_tune, its `base` resolved in
/// the harness's copy of configs/), then what `ofc tune` does before its first evaluation: the
/// algorithm names, the objective J (base scenario, parameter paths) and the scenario document at
/// the start point, parsed. No evaluation runs. Only io::InputError may escape.
#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/scenario.hpp"
#include "io/tune_file.hpp"
#include "tuning/objective.hpp"
#include "tuning/tuner.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ofc::fuzz::write_input(data, size, "tune_input.json");
  try {
    const ofc::io::TuneFile file = ofc::io::load_tune(path);
    ofc::tuning::check_algorithms(file.spec);
    const ofc::tuning::Objective J(file.spec, 1);
    (void)J.spec_with(J.start());
    // The tuned scenario `ofc tune` would write must read back.
    (void)ofc::io::parse_scenario(ofc::io::with_tuned_values(file.base_document, file.spec, J.start()), file.spec.base.file);
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
