// Real-time factor of the SITL: simulated seconds per wall-clock second for the paper hexarotor at
// 1 kHz, model and the whole controller included, the runner as fullact_sitl flies it: without
// files, and with the files fullact_sitl writes by default (flight.csv and flight.ulg at 100 Hz,
// summary.json) into a temporary folder.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "SitlRunner.hpp"

using namespace fullact::sitl;

namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void run(benchmark::State& state, bool files) {
  Scenario sc;
  std::string error;
  const std::string path = std::string(FULLACT_SOURCE_DIR) + "/boards/sitl/scenarios/" +
                           (state.range(0) == 0 ? "paper_waypoints.yaml" : "zero_tilt_gusts.yaml");
  if (!loadScenario(path, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR))) {
    state.SkipWithError(error.c_str());
    return;
  }
  RunOptions opt;
  opt.overrides = {{"FA_ATT_MODE", static_cast<double>(state.range(1))}};
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fullact_bench_sitl_" + std::to_string(::getpid()));
  if (files) {
    opt.out_dir = dir.string();
  }
  double simulated = 0.0;
  const double thread_start = threadCpuSeconds();
  for (auto _ : state) {
    const RunResult r = runScenario(sc, nullptr, opt);
    if (!r.ok) {
      state.SkipWithError(r.error.c_str());
      break;
    }
    simulated += r.summary.simTimeS();
  }
  const double thread_s = threadCpuSeconds() - thread_start;
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  // Counter divided by the wall time (UseRealTime below): simulated seconds per second, as a user
  // waits for them. The CPU column is the whole process's, the log writer's thread included.
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  // The same per CPU second of the run's own thread: the wall-time figure of a machine with a core
  // free for the writer, and less sensitive to other load than the wall time.
  state.counters["sim_s_per_run_thread_s"] = simulated / thread_s;
  state.counters["run_thread_ms"] =
      benchmark::Counter(1e3 * thread_s / static_cast<double>(state.iterations()));
  state.SetLabel(std::string(state.range(0) == 0 ? "paper_waypoints" : "zero_tilt_gusts") +
                 " FA_ATT_MODE=" + std::to_string(state.range(1)) + (files ? " with files" : ""));
}

void BM_SitlRealTimeFactor(benchmark::State& state) { run(state, false); }
void BM_SitlRealTimeFactorWithFiles(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_SitlRealTimeFactor)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SitlRealTimeFactorWithFiles)
    ->Args({0, 0})
    ->Args({0, 2})
    ->Args({1, 2})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
