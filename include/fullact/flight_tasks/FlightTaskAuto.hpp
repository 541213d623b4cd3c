// The task of the auto modes (PX4 FlightTaskAuto): flies the navigator's current target with the
// jerk-limited trajectory generator (PositionSmoothing), its position, velocity and acceleration as
// the setpoint:
//
//   Position / Loiter  to the point (through it at the corner speed when a next one is given); a
//                      Loiter without a point stops where braking from the current motion ends
//   Takeoff            the smooth takeoff (Takeoff module) to the point's altitude
//   Land               to the point's x/y at constant altitude (without one, where braking ends),
//                      then down: MPC_Z_V_AUTO_DN above MPC_LAND_ALT1 over the ground, falling
//                      linearly to MPC_LAND_SPEED at MPC_LAND_ALT2 and below
//
// The heading turns to the target's yaw at no more than MPC_YAWRAUTO_MAX (held when it has none).
#pragma once

#include <cstdint>

#include "fullact/flight_tasks/FlightTask.hpp"

namespace fullact {

class FlightTaskAuto {
 public:
  Result setParams(const AutoTaskParams& params);
  AutoTaskParams params() const;
  // The targets the next update() flies, read there (not copied: the triplet must live until then;
  // the flight mode manager passes the navigator's). Without one, no target.
  void setTriplet(const PositionSetpointTriplet& triplet) { triplet_ = &triplet; }
  void setTriplet(const PositionSetpointTriplet&& triplet) = delete;
  // Starts the trajectory from the vehicle's state.
  void activate(const FlightTaskState& state);
  TrajectorySetpoint update(float dt, const FlightTaskState& state);

  const PositionSmoothing& trajectory() const { return trajectory_; }
  // The descent speed of a landing at `height` [m] over the ground (NaN: unknown: MPC_LAND_SPEED).
  float landSpeed(float height) const;

 private:
  void startTarget(const PositionSetpoint& cur, const FlightTaskState& state);
  void turnYaw(float dt, TrajectorySetpoint& sp);

  // The parameters trajectory_ and takeoff_ do not hold (params() puts them together).
  float yaw_rate_max_{AutoTaskParams{}.yaw_rate_max};
  float land_speed_{AutoTaskParams{}.land_speed};
  float land_alt1_{AutoTaskParams{}.land_alt1};
  float land_alt2_{AutoTaskParams{}.land_alt2};
  const PositionSetpointTriplet* triplet_{nullptr};
  PositionSmoothing trajectory_{};
  Takeoff takeoff_{};
  uint32_t target_id_{0};
  bool target_seen_{false};
  Vec3 target_{0.f, 0.f, 0.f};  // the point being flown to (a stop point where the target has none)
  bool descending_{false};      // a landing's horizontal approach is done
  float yaw_sp_{0.f};
  float yaw_target_{kNaN};
};

}  // namespace fullact
