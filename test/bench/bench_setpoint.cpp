// ns per call of each attitude strategy together with each thrust method (the paper's per-loop
// cost), with the paper's constant lateral limit and with the paper hexarotor's attainable-thrust
// table. The inputs lean up to 0.4 sideways, so the bounded methods do bound most of the time.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <random>
#include <string>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "param_file.hpp"

using namespace fullact;

namespace {

constexpr int kInputs = 1024;

struct Inputs {
  std::array<Vec3, kInputs> thrust;
  std::array<float, kInputs> yaw;
  std::array<Quat, kInputs> q;
  std::array<Vec3, kInputs> hold;  // the holding thrust (NaN: not given)
};

// Random demands: lateral part up to `lateral`, normal thrust `normal` +- `spread`, attitudes
// within `tilt` of level at a random heading; the holding thrust at `normal` with a lateral part up
// to `hold_lateral` (< 0: not given).
Inputs randomInputs(unsigned seed, float lateral, float normal, float spread, float tilt,
                    float hold_lateral) {
  Inputs v;
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < kInputs; ++i) {
    v.thrust[i] = Vec3(lateral * u(g), lateral * u(g), -normal - spread * u(g));
    v.yaw[i] = 3.f * u(g);
    v.q[i] = quatFromEuler(tilt * u(g), tilt * u(g), v.yaw[i]);
    v.hold[i] = hold_lateral < 0.f ? Vec3(kNaN, kNaN, kNaN)
                                   : Vec3(hold_lateral * u(g), hold_lateral * u(g), -normal);
  }
  return v;
}

const Inputs& inputs() {
  static const Inputs in = randomInputs(7u, 0.4f, 0.5f, 0.3f, 0.2f, -1.f);
  return in;
}

// Demands a flight mostly makes: within the lateral authority (up to 0.05 sideways, about 3 deg of
// equivalent tilt), around the paper hexarotor's hover thrust, which also holds the vehicle. The
// guard watches these but does not act.
const Inputs& inputsWithinAuthority() {
  static const Inputs in = randomInputs(8u, 0.05f, 0.53f, 0.1f, 0.05f, 0.01f);
  return in;
}

// The paper's constant limit, or the attainable-thrust table of the paper hexarotor computed from
// its airframe file, as the flight controller uses it with FA_LAT_MAX < 0.
LateralThrustLimit makeLimit(bool table) {
  LateralThrustLimit l;
  (void)l.setConstant(0.15f);  // (a valid constant)
  if (table) {
    ParameterStore store;
    AirframeGeometry geometry;
    Effectiveness eff;
    const std::string path =
        std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params";
    if (!board::loadParamFile(store, path).ok ||
        !geometryFromParameters(&ParameterStore::lookup, &store, geometry) ||
        !eff.setGeometry(geometry) || !computeLateralThrustLimit(eff, l)) {
      std::abort();
    }
  }
  return l;
}

void BM_Setpoint(benchmark::State& state) {
  const auto att_mode = static_cast<AttitudeStrategy>(state.range(0));
  const auto thr_mode = static_cast<ThrustStrategy>(state.range(1));
  const LateralThrustLimit limit = makeLimit(state.range(2) != 0);
  const bool guard = state.range(3) != 0;
  AttitudeSetpointParams ap;
  ap.guard = guard;
  ap.strategy = att_mode;
  ap.tilt_angle = 0.13f;
  ap.tilt_direction = 0.5f;
  ap.roll = 0.05f;
  ap.pitch = -0.04f;
  ThrustSetpointParams tp;
  tp.strategy = thr_mode;
  AttitudeSetpointGenerator att;
  ThrustSetpointGenerator thr;
  if (!att.setParams(ap) || !thr.setParams(tp)) {
    state.SkipWithError("strategy parameters refused");
    return;
  }
  att.setLateralLimit(&limit);
  thr.setLateralLimit(&limit);
  const Inputs& in = inputs();
  AttitudeSetpointInput a_in;
  a_in.dt = 0.004f;
  int i = 0;
  for (auto _ : state) {
    a_in.thrust_ned = in.thrust[i];
    a_in.yaw = in.yaw[i];
    a_in.q_current = in.q[i];
    a_in.q_pose = in.q[i];
    const AttitudeSetpoint a = att.update(a_in);
    const ThrustSetpoint t = thr.update(a_in.thrust_ned, a.q, a_in.q_current);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(t);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(toString(att_mode)) + "+" + toString(thr_mode) +
                 (state.range(2) ? " table" : " const") + (guard ? "" : " FA_GUARD=0"));
}

void Args(benchmark::internal::Benchmark* b) {
  for (int table = 0; table < 2; ++table) {
    for (int a = 0; a < kAttitudeStrategyCount; ++a) {
      for (int t = 0; t < kThrustStrategyCount; ++t) {
        b->Args({a, t, table, 1});
      }
    }
  }
  // The feasibility guard's cost: the strategies it applies to, table path, guard off (with the
  // default on above, side by side in one run).
  for (int a = static_cast<int>(AttitudeStrategy::ZeroTilt); a < kAttitudeStrategyCount; ++a) {
    b->Args({a, static_cast<int>(ThrustStrategy::KeepVertical), 1, 0});
  }
}

// The attitude generator alone, table path, FA_GUARD 1 and 0 side by side: the guard's own cost,
// without what its different attitude changes in the thrust method afterwards.
void BM_AttitudeSetpoint(benchmark::State& state) {
  const auto att_mode = static_cast<AttitudeStrategy>(state.range(0));
  const LateralThrustLimit limit = makeLimit(true);
  AttitudeSetpointParams ap;
  ap.guard = state.range(1) != 0;
  ap.strategy = att_mode;
  ap.tilt_angle = 0.13f;
  ap.tilt_direction = 0.5f;
  ap.roll = 0.05f;
  ap.pitch = -0.04f;
  AttitudeSetpointGenerator att;
  if (!att.setParams(ap)) {
    state.SkipWithError("strategy parameters refused");
    return;
  }
  att.setLateralLimit(&limit);
  const bool within = state.range(2) != 0;
  const Inputs& in = within ? inputsWithinAuthority() : inputs();
  AttitudeSetpointInput a_in;
  a_in.dt = 0.004f;
  int i = 0;
  for (auto _ : state) {
    a_in.thrust_ned = in.thrust[i];
    a_in.thrust_hold_ned = in.hold[i];
    a_in.yaw = in.yaw[i];
    a_in.q_current = in.q[i];
    a_in.q_pose = in.q[i];
    const AttitudeSetpoint a = att.update(a_in);
    benchmark::DoNotOptimize(a);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetLabel(std::string(toString(att_mode)) + " table" +
                 (within ? " within authority" : " leaning 0.4") + (ap.guard ? "" : " FA_GUARD=0"));
}

// Both input sets: leaning up to 0.4 (the guard engaged on most updates) and within the authority
// (the guard idle, as in most of a flight). Minimum-tilt, which the guard does not apply to, is
// the reference for an engaged update: its attitude is the least tilt that makes a demand feasible,
// the computation an engaged guard makes too.
void GuardArgs(benchmark::internal::Benchmark* b) {
  for (int within = 0; within < 2; ++within) {
    b->Args({static_cast<int>(AttitudeStrategy::MinimumTilt), 0, within});
    for (int a = static_cast<int>(AttitudeStrategy::ZeroTilt); a < kAttitudeStrategyCount; ++a) {
      b->Args({a, 1, within});
      b->Args({a, 0, within});
    }
  }
}

}  // namespace

BENCHMARK(BM_Setpoint)->Apply(Args);
BENCHMARK(BM_AttitudeSetpoint)->Apply(GuardArgs);
