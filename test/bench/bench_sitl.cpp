// Real-time factor of the SITL: simulated seconds per wall-clock second for the paper hexarotor at
// 1 kHz, model and the whole controller included (the runner as fullact_sitl flies it, without
// writing files).
#include <benchmark/benchmark.h>

#include "SitlRunner.hpp"

using namespace fullact::sitl;

namespace {

void BM_SitlRealTimeFactor(benchmark::State& state) {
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
  double simulated = 0.0;
  for (auto _ : state) {
    const RunResult r = runScenario(sc, nullptr, opt);
    if (!r.ok) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    simulated += r.summary.simTimeS();
  }
  // Counter divided by the measured (CPU) time: simulated seconds per second of computation.
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(state.range(0) == 0 ? "paper_waypoints" : "zero_tilt_gusts") +
                 " FA_ATT_MODE=" + std::to_string(state.range(1)));
}

}  // namespace

BENCHMARK(BM_SitlRealTimeFactor)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond);
