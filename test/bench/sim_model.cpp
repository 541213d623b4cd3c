// Throughput of the SITL plant alone (no controller): the paper hexarotor at 1 kHz. The counter
// sim_s_per_wall_s is the real-time factor of the model; the closed loop adds the controller's
// cost.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "fullact_sim/Simulator.hpp"

namespace {

using namespace fullact::sim;

double hoverCommand(const VehicleDesc& v) {
  double fz = 0.0;
  for (const RotorDesc& r : v.rotors) {
    fz += -r.maxThrust() * r.axis.z();
  }
  return v.mass * kGravity / fz;
}

enum class Setup { Calm, Turbulent, WallContact };

void run(benchmark::State& bench, Setup setup) {
  const VehicleDesc v = paperHexarotor();
  EnvironmentDesc env;
  env.ground.enabled = false;  // stays airborne however long the benchmark runs
  if (setup != Setup::Calm) {
    env.wind.steady = Vec3d(4.0, 2.0, 0.0);
    env.wind.turbulence = DrydenTurbulence::lowAltitude(10.0, 8.0);
    env.wind.gusts.push_back({1.0, 2.0, Vec3d(0.0, 3.0, 0.0)});
  }
  if (setup == Setup::WallContact) {
    Wall w;
    w.point = Vec3d(0.6, 0.0, 0.0);  // the rod tip starts touching it
    env.walls.push_back(w);
  }
  Simulator sim;
  std::string why;
  if (!sim.init(v, env, 1.0e-3, why)) {
    bench.SkipWithError(why.c_str());
    return;
  }
  State s;
  s.position = Vec3d(0.0, 0.0, -1000.0);
  sim.setState(s);
  const double u_h = hoverCommand(v);
  Commands u{};
  for (int i = 0; i < 6; ++i) {
    u[static_cast<size_t>(i)] = u_h;
  }
  if (setup == Setup::WallContact) {
    sim.setExternalWrench(Vec3d(10.0, 0.0, 0.0), Vec3d::Zero());
  }
  for (auto _ : bench) {
    sim.step(u);
    benchmark::DoNotOptimize(sim.state());
  }
  bench.SetItemsProcessed(static_cast<int64_t>(bench.iterations()));
  bench.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(bench.iterations()) * sim.dt(), benchmark::Counter::kIsRate);
}

void BM_SimStepHexaCalm(benchmark::State& s) { run(s, Setup::Calm); }
void BM_SimStepHexaTurbulent(benchmark::State& s) { run(s, Setup::Turbulent); }
void BM_SimStepHexaWallContact(benchmark::State& s) { run(s, Setup::WallContact); }

}  // namespace

BENCHMARK(BM_SimStepHexaCalm);
BENCHMARK(BM_SimStepHexaTurbulent);
BENCHMARK(BM_SimStepHexaWallContact);
