// In-process cost of whole closed-loop runs (issue targets: the 3 s spacecraft run under 1 ms
// with ARKODE ERK and under 7 ms with CVODE; the 22 s arm run under 0.2 s), and of one
// controller step. Counters: integrator steps and RHS evaluations per control sample.
#include <benchmark/benchmark.h>

#include "io/scenario.hpp"
#include "scenario/assembly.hpp"
#include "scenario/knob.hpp"

namespace {

using namespace ofc;

scenario::Scenario scenario(const std::string& config, const char* integrator, bool friction = true) {
  scenario::Scenario sc = io::load_scenario(std::string(OFC_SOURCE_DIR) + "/configs/" + config);
  scenario::Knob::compile("simulation.integrator", sc).apply(sc, scenario::KnobValue::of_word(integrator));
  if (!friction) sc.system.friction = systems::Friction{};  // as `"friction": "none"`
  return sc;
}

void run_scenario(benchmark::State& state, const scenario::Scenario& sc) {
  simulation::RunResult r;
  for (auto _ : state) {
    r = scenario::simulate(sc);  // setup + run, as `ofc simulate` does minus parsing and CSV
    benchmark::DoNotOptimize(r.data.data());
  }
  state.counters["samples"] = static_cast<double>(r.samples);
  state.counters["steps_per_sample"] = static_cast<double>(r.stats.steps) / static_cast<double>(r.samples - 1);
  state.counters["rhs_per_sample"] = static_cast<double>(r.stats.rhs_evals) / static_cast<double>(r.samples - 1);
  if (!r.ok()) state.SkipWithError(r.status.c_str());
}

void BM_SpacecraftOutputFeedback(benchmark::State& st, const char* integ) {
  run_scenario(st, scenario("spacecraft_output_feedback.json", integ));
}
void BM_SpacecraftPassivityFilter(benchmark::State& st, const char* integ) {
  run_scenario(st, scenario("spacecraft_passivity_filter.json", integ));
}
void BM_ArmOutputFeedback(benchmark::State& st, const char* integ, bool friction) {
  run_scenario(st, scenario("manipulator_output_feedback.json", integ, friction));
}
/// The arm with other integrator settings than the config's (docs/arm_speed.md): `table` empty
/// for ARKODE's default table of `order`.
void BM_ArmOutputFeedbackWith(benchmark::State& st, const char* table, int order, double rtol, double atol) {
  scenario::Scenario sc = scenario("manipulator_output_feedback.json", "arkode_erk");
  sc.simulation.table = table;
  sc.simulation.order = order;
  sc.simulation.rtol = rtol;
  sc.simulation.atol = atol;
  run_scenario(st, sc);
}

BENCHMARK_CAPTURE(BM_SpacecraftOutputFeedback, arkode_erk, "arkode_erk")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpacecraftOutputFeedback, cvode, "cvode")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpacecraftPassivityFilter, arkode_erk, "arkode_erk")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpacecraftPassivityFilter, cvode, "cvode")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ArmOutputFeedback, arkode_erk_no_friction, "arkode_erk", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_ArmOutputFeedback, arkode_erk_friction, "arkode_erk", true)->Unit(benchmark::kMillisecond)->Iterations(1);
// Same-tolerance figure (rtol 1e-8, atol 1e-10, default order-4 table) and the tight reference
// (rtol 1e-10, atol 1e-12, order 5) the shipped setting is checked against.
BENCHMARK_CAPTURE(BM_ArmOutputFeedbackWith, erk4_rtol1e - 8, "", 4, 1e-8, 1e-10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_ArmOutputFeedbackWith, erk5_rtol1e - 10_reference, "", 5, 1e-10, 1e-12)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
