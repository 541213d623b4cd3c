// ns per allocation: paper hexarotor (6 rotors) and omnidirectional octorotor (8 rotors), each
// method, on a fixed set of random demands that are not attainable (the slow path) and on
// attainable ones; the prioritised method warm-started (default) and cold. hexa6_flight: a
// recorded flight's demand sequence in order (flight_demands.hpp), most of it saturated.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "../control_allocation/airframe_files.hpp"
#include "flight_demands.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"

using namespace fullact;

namespace {

struct Demand {
  Vec3 torque;
  Vec3 thrust;
};

std::vector<Demand> demands(ControlAllocator& a, bool feasible) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  std::uniform_real_distribution<float> Z(0.05f, 1.05f);
  std::vector<Demand> out;
  a.setMethod(AllocationMethod::Prioritized);
  while (out.size() < 1024) {
    Demand d{Vec3(0.25f * U(rng), 0.25f * U(rng), 0.12f * U(rng)),
             Vec3(0.35f * U(rng), 0.35f * U(rng), -Z(rng))};
    if (feasible) {
      d.torque *= 0.1f;
      d.thrust.head<2>() *= 0.1f;
      d.thrust.z() = -0.3f - 0.3f * std::fabs(U(rng));
    }
    if (a.allocate(d.torque, d.thrust).saturated != feasible) {
      out.push_back(d);
    }
  }
  return out;
}

void runAllocation(benchmark::State& state, const char* file, AllocationMethod m, bool feasible,
                   bool warm = true) {
  ControlAllocator a;
  if (!a.setEffectiveness(test::loadEffectiveness(file))) {
    state.SkipWithError("no valid effectiveness");
    return;
  }
  const std::vector<Demand> set = demands(a, feasible);
  a.setMethod(m);
  a.setWarmStart(warm);
  size_t k = 0;
  double pivots = 0.;
  for (auto _ : state) {
    const Demand& d = set[k++ & 1023];
    const AllocationOutput out = a.allocate(d.torque, d.thrust);
    pivots += out.iterations;
    benchmark::DoNotOptimize(out);
  }
  state.counters["pivots"] = benchmark::Counter(pivots, benchmark::Counter::kAvgIterations);
}

// Latency per demand rather than the mean: every call is timed on its own (the clock adds some
// tens of ns), the demands in the same order as above. Each demand's time is its median over the
// passes; the counters give the distribution of those medians over the 1024 demands (ns).
void allocationLatency(benchmark::State& state, const char* file) {
  ControlAllocator a;
  if (!a.setEffectiveness(test::loadEffectiveness(file))) {
    state.SkipWithError("no valid effectiveness");
    return;
  }
  const std::vector<Demand> set = demands(a, false);
  std::vector<std::vector<float>> times(set.size());
  size_t k = 0;
  for (auto _ : state) {
    const Demand& d = set[k];
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(a.allocate(d.torque, d.thrust));
    const auto t1 = std::chrono::steady_clock::now();
    times[k].push_back(std::chrono::duration<float, std::nano>(t1 - t0).count());
    k = (k + 1) & 1023;
  }
  std::vector<float> medians;
  for (std::vector<float>& t : times) {
    if (!t.empty()) {
      std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() / 2), t.end());
      medians.push_back(t[t.size() / 2]);
    }
  }
  std::sort(medians.begin(), medians.end());
  auto at = [&](double q) {
    const double last = static_cast<double>(medians.size() - 1);
    return static_cast<double>(medians[static_cast<size_t>(q * last)]);
  };
  state.counters["p50_ns"] = at(0.5);
  state.counters["p90_ns"] = at(0.9);
  state.counters["p99_ns"] = at(0.99);
  state.counters["max_ns"] = at(1.0);
}

// The flight's demands in their order; counters: pivots per call and the saturated share.
void flightSequence(benchmark::State& state, bool warm) {
  const std::vector<test::FlightDemand> seq = test::recordFlightDemands();
  ControlAllocator a;
  if (seq.empty() || !a.setEffectiveness(test::loadEffectiveness("paper_hexa.params"))) {
    state.SkipWithError("flight not recorded");
    return;
  }
  a.setWarmStart(warm);
  // FULLACT_FLIGHT_DEMANDS=FILE writes the sequence (torque xyz, thrust xyz per line, normalized),
  // for benchmarks outside this binary (the side-by-side one with the paper's fork).
  if (const char* path = std::getenv("FULLACT_FLIGHT_DEMANDS")) {
    if (FILE* f = std::fopen(path, "w")) {
      for (const test::FlightDemand& d : seq) {
        std::fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", static_cast<double>(d.torque.x()),
                     static_cast<double>(d.torque.y()), static_cast<double>(d.torque.z()),
                     static_cast<double>(d.thrust.x()), static_cast<double>(d.thrust.y()),
                     static_cast<double>(d.thrust.z()));
      }
      std::fclose(f);
    }
  }
  size_t saturated = 0;
  for (const test::FlightDemand& d : seq) {
    saturated += a.allocate(d.torque, d.thrust).saturated ? 1u : 0u;
  }
  size_t k = 0;
  double pivots = 0.;
  for (auto _ : state) {
    const test::FlightDemand& d = seq[k];
    k = k + 1 == seq.size() ? 0 : k + 1;
    const AllocationOutput out = a.allocate(d.torque, d.thrust);
    pivots += out.iterations;
    benchmark::DoNotOptimize(out);
  }
  state.counters["pivots"] = benchmark::Counter(pivots, benchmark::Counter::kAvgIterations);
  state.counters["saturated"] = static_cast<double>(saturated) / static_cast<double>(seq.size());
}

void lateralTable(benchmark::State& state, const char* file) {
  const Effectiveness eff = test::loadEffectiveness(file);
  LateralThrustLimit lim;
  for (auto _ : state) {
    benchmark::DoNotOptimize(computeLateralThrustLimit(eff, lim));
  }
}

}  // namespace

BENCHMARK_CAPTURE(runAllocation, hexa6_prioritized_infeasible, "paper_hexa.params",
                  AllocationMethod::Prioritized, false);
BENCHMARK_CAPTURE(runAllocation, hexa6_prioritized_cold_infeasible, "paper_hexa.params",
                  AllocationMethod::Prioritized, false, false);
BENCHMARK_CAPTURE(runAllocation, hexa6_prioritized_feasible, "paper_hexa.params",
                  AllocationMethod::Prioritized, true);
BENCHMARK_CAPTURE(flightSequence, hexa6_flight_prioritized, true);
BENCHMARK_CAPTURE(flightSequence, hexa6_flight_prioritized_cold, false);
BENCHMARK_CAPTURE(runAllocation, hexa6_pinv_clip_infeasible, "paper_hexa.params",
                  AllocationMethod::PseudoInverseClip, false);
BENCHMARK_CAPTURE(runAllocation, hexa6_seq_desat_infeasible, "paper_hexa.params",
                  AllocationMethod::SequentialDesaturation, false);
BENCHMARK_CAPTURE(runAllocation, octo8_prioritized_infeasible, "omni_octo.params",
                  AllocationMethod::Prioritized, false);
BENCHMARK_CAPTURE(runAllocation, octo8_prioritized_feasible, "omni_octo.params",
                  AllocationMethod::Prioritized, true);
BENCHMARK_CAPTURE(runAllocation, octo8_pinv_clip_infeasible, "omni_octo.params",
                  AllocationMethod::PseudoInverseClip, false);
BENCHMARK_CAPTURE(runAllocation, octo8_seq_desat_infeasible, "omni_octo.params",
                  AllocationMethod::SequentialDesaturation, false);
BENCHMARK_CAPTURE(allocationLatency, hexa6_prioritized_infeasible, "paper_hexa.params");
BENCHMARK_CAPTURE(allocationLatency, octo8_prioritized_infeasible, "omni_octo.params");
BENCHMARK_CAPTURE(lateralTable, hexa6_startup_table, "paper_hexa.params")
    ->Unit(benchmark::kMillisecond);
