// ns per allocation: paper hexarotor (6 rotors) and omnidirectional octorotor (8 rotors), each method,
// on a fixed set of random demands that are not attainable (the slow path) and on attainable ones.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "../control_allocation/airframe_files.hpp"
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

void runAllocation(benchmark::State& state, const char* file, AllocationMethod m, bool feasible) {
  ControlAllocator a;
  a.setEffectiveness(test::loadEffectiveness(file));
  const std::vector<Demand> set = demands(a, feasible);
  a.setMethod(m);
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
BENCHMARK_CAPTURE(runAllocation, hexa6_prioritized_feasible, "paper_hexa.params",
                  AllocationMethod::Prioritized, true);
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
BENCHMARK_CAPTURE(lateralTable, hexa6_startup_table, "paper_hexa.params")->Unit(benchmark::kMillisecond);
