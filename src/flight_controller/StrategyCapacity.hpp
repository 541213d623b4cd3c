// The attitude strategy's horizontal capacity for the position loop's bounded push, computed only
// when the position loop asks for it (FlightController's wiring, private to this module).
#pragma once

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/position_control/PositionControl.hpp"

namespace fullact {

class StrategyCapacity final : public PositionControl::CapacitySource {
 public:
  // The last demand: thrust F_des^I, yaw and pose setpoints.
  StrategyCapacity(const AttitudeSetpointGenerator& generator, const Vec3& thrust_ned, float yaw,
                   const Quat& pose)
      : generator_(generator) {
    last_.thrust_ned = thrust_ned;
    last_.yaw = yaw;
    last_.q_pose = pose;
  }
  StrategyCapacity(const StrategyCapacity&) = delete;
  StrategyCapacity& operator=(const StrategyCapacity&) = delete;

  float horizontalCapacity() const override { return generator_.horizontalCapacity(last_); }

 private:
  const AttitudeSetpointGenerator& generator_;
  AttitudeSetpointInput last_;
};

}  // namespace fullact
