// One controller step in ns.
//   BM_FullStep        every loop in every call (position + attitude and thrust setpoint generators
//   +
//                      attitude + rate + allocation), replaying the states of a real closed-loop
//                      flight (ideal rigid body, paper hexarotor, 2 m step): the 1 us
//                      target.
//   BM_FullStepMission, BM_FullStepPosctl  the same with a flight mode's task: a mission (the
//                      jerk-limited trajectory), Position mode with a stick held.
//   BM_RateLoopStep    the same flight with the default 50/250/1000 Hz rates, per 1 kHz call
//                      (BM_RateLoopStepMission: in mission mode).
//   BM_FullStepSaturated  every loop, with inconsistent wobbling states that saturate the
//   allocation
//                      (the prioritized LP path): a worst case, not a flight.
#include <benchmark/benchmark.h>

#include <optional>
#include <string>
#include <vector>

#include "flight_controller/rigid_body.hpp"  // the closed-loop tests' ideal rigid body
#include "fullact/attitude_control/AttitudeControl.hpp"
#include "fullact/flight_controller/FlightController.hpp"
#include "fullact/position_control/PositionControl.hpp"
#include "fullact/rate_control/RateControl.hpp"

using namespace fullact;

namespace {

// The paper hexarotor with the given loop rates and attitude strategy; skips the benchmark when the
// airframe does not load.
bool benchParams(benchmark::State& st, ParameterStore& params, float pos_hz, float att_hz,
                 float rate_hz, int att_mode) {
  if (!test::loadAirframe(params, "paper_hexa.params")) {
    st.SkipWithError("cannot load paper_hexa.params");
    return false;
  }
  if (!params.setFloat(ParamId::FA_POS_LOOP_HZ, pos_hz) ||
      !params.setFloat(ParamId::FA_ATT_LOOP_HZ, att_hz) ||
      !params.setFloat(ParamId::FA_RATE_LOOP_HZ, rate_hz) ||
      !params.setInt(ParamId::FA_ATT_MODE, att_mode)) {
    st.SkipWithError("loop rates or strategy refused");
    return false;
  }
  return true;
}

bool initAndArm(benchmark::State& st, FlightController& fc) {
  if (!fc.init().ok || !fc.arm().ok) {
    st.SkipWithError("init failed");
    return false;
  }
  return true;
}

// A slowly wobbling hovering state, so no call sees exactly the previous input.
VehicleState wobble(int k) {
  VehicleState s;
  const float t = static_cast<float>(k) * 1e-3f;
  s.position =
      Vec3(0.3f * std::sin(t), 0.2f * std::cos(0.7f * t), -2.5f + 0.1f * std::sin(1.3f * t));
  s.velocity = Vec3(0.3f * std::cos(t), -0.14f * std::sin(0.7f * t), 0.13f * std::cos(1.3f * t));
  s.attitude = quatFromEuler(0.05f * std::sin(2.f * t), 0.04f * std::cos(1.7f * t), 0.3f);
  s.body_rates = Vec3(0.1f * std::cos(2.f * t), -0.07f * std::sin(1.7f * t), 0.01f);
  return s;
}

void flightStep(benchmark::State& st, float pos_hz, float att_hz, float rate_hz, uint64_t step_us,
                int att_mode) {
  ParameterStore params;
  if (!benchParams(st, params, pos_hz, att_hz, rate_hz, att_mode)) {
    return;
  }
  FlightController fc(params);
  if (!initAndArm(st, fc)) {
    return;
  }
  uint64_t t = 1000;
  fc.update(t, wobble(0));
  if (!fc.takeoff()) {
    st.SkipWithError("takeoff refused");
    return;
  }
  TrajectorySetpoint sp;
  sp.position = Vec3(1.f, -1.f, -2.5f);
  sp.yaw = 0.3f;
  std::array<VehicleState, 1024> states;
  for (int k = 0; k < 1024; ++k) states[static_cast<size_t>(k)] = wobble(k);
  // Leave the takeoff state so the user setpoint is flown.
  for (int k = 0; k < 20; ++k) {
    t += step_us;
    fc.update(t, states[static_cast<size_t>(k)]);
  }
  fc.setSetpoint(sp);
  size_t k = 0;
  for (auto _ : st) {
    t += step_us;
    benchmark::DoNotOptimize(fc.update(t, states[k & 1023]));
    ++k;
  }
}

void BM_FullStepSaturated(benchmark::State& st) {
  flightStep(st, 500.f, 500.f, 500.f, 2000, static_cast<int>(st.range(0)));
}
BENCHMARK(BM_FullStepSaturated)->DenseRange(0, 5)->ArgName("FA_ATT_MODE");

// Flies the rigid body: takeoff, then a step to (2, 1, -3); records the controller at the start of
// the step and the states it then sees, so the benchmark replays exactly that flight.
struct Recording {
  std::optional<FlightController> snapshot;
  std::vector<VehicleState> states;
  std::vector<uint64_t> times;
};

// What the replayed flight flies after the takeoff: the raw setpoint (a step, no flight task's
// work), a mission in AUTO_MISSION (the jerk-limited trajectory), or Position mode with the pitch
// stick held forward (stick shaping and velocity smoothing; the sticks sent at 50 Hz).
enum class Flown { Raw, Mission, Posctl };

void replay(benchmark::State& st, float pos_hz, float att_hz, float rate_hz, uint64_t step_us,
            int att_mode, Flown flown = Flown::Raw) {
  ParameterStore params;
  if (!benchParams(st, params, pos_hz, att_hz, rate_hz, att_mode)) {
    return;
  }
  FlightController fc(params);
  if (!initAndArm(st, fc)) {
    return;
  }
  test::RigidBody body;
  body.fromParameters(params);
  const double dt = static_cast<double>(step_us) * 1e-6;
  uint64_t t = 1000;
  auto fly = [&](double seconds) {
    for (int k = 0; k < static_cast<int>(seconds / dt); ++k, t += step_us) {
      body.step(fc.effectiveness(), fc.update(t, body.state()), dt);
    }
  };
  fly(0.2);
  if (!fc.takeoff()) {
    st.SkipWithError("takeoff refused");
    return;
  }
  fly(8.0);
  ManualControlSetpoint sticks;
  sticks.pitch = 0.5f;
  const uint64_t sticks_every = 20000 / step_us;  // 50 Hz
  if (flown == Flown::Raw) {
    TrajectorySetpoint sp;
    sp.position = Vec3(2.f, 1.f, -3.f);
    sp.yaw = 0.3f;
    if (att_mode == 5) sp.attitude = quatFromEuler(deg2rad(3.f), 0.f, 0.3f);
    fc.setSetpoint(sp);
  } else if (flown == Flown::Mission) {
    MissionItem items[2];
    items[0].position = Vec3(2.f, 1.f, -3.f);
    items[0].yaw = 0.3f;
    items[1].position = Vec3(4.f, -1.f, -2.5f);
    if (!fc.setMission(items, 2) || !fc.setMode(NavState::AutoMission)) {
      st.SkipWithError("mission refused");
      return;
    }
  } else {
    sticks.timestamp_us = t;
    fc.setManualControl(sticks);
    if (!fc.setMode(NavState::Posctl)) {
      st.SkipWithError("Position mode refused");
      return;
    }
  }
  Recording rec;
  rec.snapshot.emplace(fc);
  const int n = static_cast<int>(4.0 / dt);
  for (int k = 0; k < n; ++k, t += step_us) {
    rec.states.push_back(body.state());
    rec.times.push_back(t);
    if (flown == Flown::Posctl && k % sticks_every == 0) {
      sticks.timestamp_us = t;
      fc.setManualControl(sticks);
    }
    body.step(fc.effectiveness(), fc.update(t, body.state()), dt);
  }
  std::optional<FlightController> run;
  run.emplace(*rec.snapshot);
  size_t k = 0;
  for (auto _ : st) {
    if (k == rec.states.size()) {
      st.PauseTiming();
      run.emplace(*rec.snapshot);
      k = 0;
      st.ResumeTiming();
    }
    if (flown == Flown::Posctl && k % sticks_every == 0) {
      sticks.timestamp_us = rec.times[k];
      run->setManualControl(sticks);
    }
    benchmark::DoNotOptimize(run->update(rec.times[k], rec.states[k]));
    ++k;
  }
  if (fc.navState() != (flown == Flown::Mission  ? NavState::AutoMission
                        : flown == Flown::Posctl ? NavState::Posctl
                                                 : NavState::AutoLoiter)) {
    st.SkipWithError("the recorded flight left its mode");
  }
}

void BM_FullStep(benchmark::State& st) {
  replay(st, 500.f, 500.f, 500.f, 2000, static_cast<int>(st.range(0)));
}
BENCHMARK(BM_FullStep)->DenseRange(0, 5)->ArgName("FA_ATT_MODE");

void BM_FullStepMission(benchmark::State& st) {
  replay(st, 500.f, 500.f, 500.f, 2000, static_cast<int>(st.range(0)), Flown::Mission);
}
BENCHMARK(BM_FullStepMission)->DenseRange(0, 5)->ArgName("FA_ATT_MODE");

void BM_FullStepPosctl(benchmark::State& st) {
  replay(st, 500.f, 500.f, 500.f, 2000, static_cast<int>(st.range(0)), Flown::Posctl);
}
BENCHMARK(BM_FullStepPosctl)->DenseRange(0, 5)->ArgName("FA_ATT_MODE");

void BM_RateLoopStepMission(benchmark::State& st) {
  replay(st, 50.f, 250.f, 1000.f, 1000, 1, Flown::Mission);
}
BENCHMARK(BM_RateLoopStepMission);

void BM_RateLoopStep(benchmark::State& st) { replay(st, 50.f, 250.f, 1000.f, 1000, 1); }
BENCHMARK(BM_RateLoopStep);

const std::array<VehicleState, 1024>& wobbleStates() {
  static const std::array<VehicleState, 1024> states = [] {
    std::array<VehicleState, 1024> a;
    for (int k = 0; k < 1024; ++k) a[static_cast<size_t>(k)] = wobble(k);
    return a;
  }();
  return states;
}

void BM_PositionControl(benchmark::State& st) {
  const auto& states = wobbleStates();
  PositionControl pc;
  TrajectorySetpoint sp;
  sp.position = Vec3(1.f, 2.f, -3.f);
  size_t k = 0;
  for (auto _ : st) {
    const VehicleState& v = states[k++ & 1023];
    PositionControlStates s;
    s.position = v.position;
    s.velocity = v.velocity;
    pc.setState(s);
    pc.setInputSetpoint(sp);
    benchmark::DoNotOptimize(pc.update(0.02f));
    benchmark::DoNotOptimize(pc.thrustSetpoint());
  }
}
BENCHMARK(BM_PositionControl);

void BM_AttitudeControl(benchmark::State& st) {
  const auto& states = wobbleStates();
  AttitudeControl ac;
  if (!ac.setAttitudeSetpoint(quatFromEuler(0.1f, -0.2f, 1.f), 0.1f)) {
    st.SkipWithError("attitude setpoint refused");
    return;
  }
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(ac.update(states[k++ & 1023].attitude));
  }
}
BENCHMARK(BM_AttitudeControl);

void BM_RateControl(benchmark::State& st) {
  const auto& states = wobbleStates();
  RateControl rc;
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        rc.update(states[k++ & 1023].body_rates, Vec3(0.1f, 0.f, 0.f), Vec3::Zero(), 1e-3f, false));
  }
}
BENCHMARK(BM_RateControl);

}  // namespace
