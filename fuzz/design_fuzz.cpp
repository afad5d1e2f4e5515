/// libFuzzer harness: a design file as `ofc design` reads it (io::load_design, its `base`
/// resolved in the harness's copy of configs/), then what `ofc design` does before its first run:
/// the parameter knobs compiled against the base and the corners made (design::Evaluator), the
/// base with the per-run requirements applied (torque limit, delay), and the designed scenario at
/// the parameters' start values. No simulation runs (the feasibility check runs one: it is left out so that
/// an execution takes milliseconds). Only io::InputError may escape; anything else (a crash, a
/// sanitizer report, another exception) is a finding.
#include <vector>

#include "design/evaluation.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/design_file.hpp"
#include "io/input_error.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ofc::fuzz::write_input(data, size, "design_input.json");
  try {
    const ofc::io::DesignFile file = ofc::io::load_design(path);
    const ofc::design::Evaluator evaluator(file.spec);
    (void)ofc::design::with_run_requirements(file.spec);
    std::vector<double> start;  // the start point the search begins from (the reader checked min <= start <= max)
    for (const auto& p : file.spec.parameters) start.push_back(p.start);
    (void)evaluator.designed_scenario(start);
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
