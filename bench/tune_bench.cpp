// A 1000-run spacecraft tuning, timed whole (target: at most 2 s on this 2-core machine):
// 125 evaluations of J x 8 search seeds of the paper's 3 s spacecraft run (12-bit + noise
// sensor), six log-scale gains, LN_BOBYQA with the tolerances off so the budget is spent, both
// threads. Once with the config's CVODE Adams and once with ARKODE ERK 4.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/tune_file.hpp"
#include "tuning/objective.hpp"
#include "tuning/tuner.hpp"

namespace {

using namespace ofc;
using nlohmann::json;

std::string write_tune(const char* integrator) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ofc_tune_bench";
  std::filesystem::create_directories(dir);
  json base = json::parse(std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/spacecraft_output_feedback.json"));
  base["simulation"]["integrator"] = integrator;
  std::ofstream(dir / "base.json") << base.dump(2);
  json t = json::parse(R"({"base": "base.json", "algorithm": "LN_BOBYQA", "max_evals": 125, "xtol_rel": 0, "ftol_rel": 0,
    "objective": {"weights": {"rms_att": 1, "chatter": 0.00035}}, "seeds": [1, 2, 3, 4, 5, 6, 7, 8],
    "parameters": {
      "controller.Kp": {"min": 400, "max": 6400, "log": true}, "controller.Kv": {"min": 8.75, "max": 140, "log": true},
      "controller.Lambda_d": {"min": 0.0025, "max": 0.04, "log": true}, "controller.Lp": {"min": 600, "max": 9600, "log": true},
      "controller.Lv": {"min": 30, "max": 480, "log": true}, "controller.Lambda_e": {"min": 0.0025, "max": 0.04, "log": true}}})");
  const std::string path = (dir / (std::string("tune_") + integrator + ".json")).string();
  std::ofstream(path) << t.dump(2);
  return path;
}

void BM_SpacecraftTuning1000Runs(benchmark::State& state, const char* integrator) {
  const tuning::TuneSpec spec = io::load_tune(write_tune(integrator)).spec;
  const tuning::Objective J(spec, 2);
  tuning::TuneResult r;
  for (auto _ : state) r = tuning::tune(J);
  state.counters["evaluations"] = static_cast<double>(r.evaluations.size());
  state.counters["runs"] = static_cast<double>(r.evaluations.size() * spec.seeds.size());
  state.counters["best_J"] = r.best ? r.evaluations[*r.best].J : 0.0;
}

BENCHMARK_CAPTURE(BM_SpacecraftTuning1000Runs, cvode, "cvode")->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_SpacecraftTuning1000Runs, arkode_erk, "arkode_erk")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
