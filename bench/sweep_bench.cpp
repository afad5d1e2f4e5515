// Throughput of a sweep through the campaign API as `ofc sweep` drives it (campaign::Sweep +
// campaign::ordered_parallel, every row formatted as its CSV line), without file output, on 1
// and 2 threads. Counters: runs_per_s (wall clock), and on the multi-thread rows the parallel
// efficiency rate_N / (N rate_1) against the 1-thread row of the same sweep measured just before;
// cores_used (process CPU time / wall time) and runs_per_cpu_s tell how much of the machine the
// threads actually got when others share it.
//
//   gains:  configs/sweep_spacecraft_gains.json, 392 runs of the paper's 3 s spacecraft case
//   short:  a 400-run Monte Carlo over the paper's gains with 0.5 s runs (per-run overhead shows)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "campaign/ordered_pool.hpp"
#include "campaign/sweep.hpp"
#include "io/sweep_csv.hpp"
#include "io/sweep_file.hpp"

namespace {

using namespace ofc;

/// 400 runs of 0.5 s: a Monte Carlo over the paper's gains, 4 seeds, base = the paper's case.
std::string write_short_sweep() {
  const auto dir = std::filesystem::temp_directory_path() / "ofc_sweep_bench";
  std::filesystem::create_directories(dir);
  nlohmann::json base;
  std::ifstream(std::string(OFC_SOURCE_DIR) + "/configs/spacecraft_output_feedback.json") >> base;
  base["simulation"]["t_final"] = 0.5;
  std::ofstream(dir / "base.json") << base.dump(2);
  std::ofstream(dir / "short_mc.json") << R"({ "name": "bench_short_mc", "base": "base.json",
  "monte_carlo": { "runs": 100, "seed": 7, "parameters": {
      "controller.Kp": {"log_uniform": [800, 3200]}, "controller.Lv": {"log_uniform": [60, 240]} } },
  "seeds": [1, 2, 3, 4] })";
  return (dir / "short_mc.json").string();
}

/// CPU seconds of the whole process (every thread), user + system.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::map<std::string, double>& one_thread_rate() {
  static std::map<std::string, double> r;
  return r;
}

void BM_Sweep(benchmark::State& state, const std::string& name, const std::string& file) {
  const int jobs = static_cast<int>(state.range(0));
  const campaign::SweepSpec spec = io::load_sweep(file);
  const campaign::Sweep sweep(spec);
  sweep.validate();
  const long runs = sweep.plan().run_count();
  const std::atomic<bool> stop{false};
  long failed = 0, bytes = 0;
  const std::function<campaign::SweepRow(long)> work = [&](long k) { return sweep.run(k); };
  const std::function<void(long, campaign::SweepRow&)> emit = [&](long, campaign::SweepRow& row) {
    bytes += static_cast<long>(io::csv_line(io::sweep_row_fields(row, campaign::SweepOptions{})).size());
    failed += row.outcome != simulation::Outcome::ok;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    failed = bytes = 0;
    const long done = campaign::ordered_parallel<campaign::SweepRow>(runs, jobs, stop, work, emit);
    if (done != runs) state.SkipWithError("not every run was emitted");
    benchmark::DoNotOptimize(bytes);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = process_cpu_seconds() - cpu0;
  const double rate = static_cast<double>(runs) * static_cast<double>(state.iterations()) / wall;
  // On a shared machine the threads may not get their cores: cores_used = CPU time / wall time
  // says how many they had, runs_per_cpu_s is the throughput per core actually received.
  state.counters["cores_used"] = cpu / wall;
  state.counters["runs_per_cpu_s"] = static_cast<double>(runs) * static_cast<double>(state.iterations()) / cpu;
  state.counters["runs"] = static_cast<double>(runs);
  state.counters["failed"] = static_cast<double>(failed);
  state.counters["runs_per_s"] = rate;
  if (jobs == 1) one_thread_rate()[name] = rate;
  else if (one_thread_rate().count(name))
    state.counters["efficiency"] = rate / (jobs * one_thread_rate()[name]);
}

void BM_SweepGains(benchmark::State& state) {
  BM_Sweep(state, "gains", std::string(OFC_SOURCE_DIR) + "/configs/sweep_spacecraft_gains.json");
}
void BM_SweepShort(benchmark::State& state) { BM_Sweep(state, "short", write_short_sweep()); }

BENCHMARK(BM_SweepGains)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_SweepShort)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
