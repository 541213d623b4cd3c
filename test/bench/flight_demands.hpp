// A recorded flight's allocation demands: the paper hexarotor (ideal rigid body of the closed-loop
// tests, 1 kHz rate loop) pushed beyond what it can do, as in the firmware replay check's flight
// (zero-tilt, keep-vertical thrust, aggressive horizontal gains, a 17 m step), so the allocation
// saturates for seconds. Each entry is one rate-loop call's (torque, thrust) setpoint, in order:
// successive demands are as correlated as in flight.
#pragma once

#include <vector>

#include "flight_controller/rigid_body.hpp"

namespace fullact::test {

struct FlightDemand {
  Vec3 torque;
  Vec3 thrust;
};

// 6 s after takeoff (6000 demands); empty when the airframe or the controller refuses.
inline std::vector<FlightDemand> recordFlightDemands() {
  std::vector<FlightDemand> out;
  ParameterStore params;
  if (!loadAirframe(params, "paper_hexa.params") || !params.setInt(ParamId::FA_ATT_MODE, 2) ||
      !params.setInt(ParamId::FA_THR_MODE, 0) || !params.setFloat(ParamId::MPC_XY_VEL_MAX, 15.f) ||
      !params.setFloat(ParamId::MPC_XY_P, 2.f) ||
      !params.setFloat(ParamId::MPC_XY_VEL_P_ACC, 5.f)) {
    return out;
  }
  FlightController fc(params);
  if (!fc.init().ok || !fc.arm().ok) {
    return out;
  }
  RigidBody body;
  body.fromParameters(params);
  constexpr uint64_t kStepUs = 1000;
  const double dt = 1e-3;
  uint64_t t = 1000;
  auto fly = [&](int steps, bool record) {
    for (int k = 0; k < steps; ++k, t += kStepUs) {
      const FlightControllerOutput o = fc.update(t, body.state());
      if (record) {
        out.push_back({o.torque_sp, o.thrust_sp.thrust_body});
      }
      body.step(fc.effectiveness(), o, dt);
    }
  };
  fly(200, false);
  if (!fc.takeoff()) {
    return out;
  }
  fly(6000, false);
  TrajectorySetpoint sp;
  sp.position = Vec3(15.f, 8.f, -5.f);
  sp.yaw = deg2rad(30.f);
  fc.setSetpoint(sp);
  fly(6000, true);
  return out;
}

}  // namespace fullact::test
