// The messages that pass between modules, named after the PX4 uORB topics they stand for.
// NaN in a setpoint component means "not controlled", as in PX4.
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

// PX4 trajectory_setpoint. `attitude` is FullAct's 6-D extension for the full-pose strategy (NaN
// quaternion = not given); PositionControl ignores it.
struct TrajectorySetpoint {
  Vec3 position{kNaN, kNaN, kNaN};        // [m] NED
  Vec3 velocity{kNaN, kNaN, kNaN};        // [m/s] NED, feed-forward when position is also given
  Vec3 acceleration{kNaN, kNaN, kNaN};    // [m/s^2] NED, feed-forward
  float yaw{kNaN};                        // [rad]
  float yawspeed{kNaN};                   // [rad/s]
  Quat attitude{kNaN, kNaN, kNaN, kNaN};  // body -> NED, full-pose only

  bool hasAttitude() const { return isFinite(attitude) && attitude.norm() > 0.5f; }
};

// The estimate the controller flies on (PX4 vehicle_local_position, vehicle_attitude and
// vehicle_angular_velocity together), NED / FRD.
struct VehicleState {
  Vec3 position{0.f, 0.f, 0.f};     // [m] NED
  Vec3 velocity{0.f, 0.f, 0.f};     // [m/s] NED
  Quat attitude{Quat::Identity()};  // body -> NED
  Vec3 body_rates{0.f, 0.f, 0.f};   // [rad/s] FRD
};

}  // namespace fullact
