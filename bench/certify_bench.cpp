// Cost of `ofc certify` (stability::certify, the whole certificate with its region) on the
// spacecraft and on the DH arm, against the targets of docs/reference/certify.md: under 2 s and
// under 10 s of one core. Measured on a shared machine: use the CPU time column.
#include <benchmark/benchmark.h>

#include "io/scenario.hpp"
#include "stability/certificate.hpp"

namespace {

void certify_config(benchmark::State& state, const char* name) {
  const ofc::scenario::Scenario sc = ofc::io::load_scenario(std::string(OFC_SOURCE_DIR) + "/configs/" + name + ".json");
  for (auto _ : state) {
    const ofc::stability::Certificate c = ofc::stability::certify(sc);
    benchmark::DoNotOptimize(c.model.spectral_radius);
  }
}

void BM_CertifySpacecraft(benchmark::State& state) { certify_config(state, "spacecraft_output_feedback"); }
void BM_CertifyArm(benchmark::State& state) { certify_config(state, "manipulator_output_feedback"); }

BENCHMARK(BM_CertifySpacecraft)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CertifyArm)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
