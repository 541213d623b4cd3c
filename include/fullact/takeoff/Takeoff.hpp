// Smooth takeoff (PX4 mc_pos_control's Takeoff): climb from the ground to MIS_TAKEOFF_ALT (or a
// given height) above the point where it started, with the climb-rate setpoint ramped over
// MPC_TKO_RAMP_T from a descent rate whose velocity P term cancels gravity (so the thrust starts at
// its minimum, not at hover) up to MPC_TKO_SPEED. Near the target the climb rate is held to what
// the auto trajectory's limits (MPC_ACC_UP_MAX, MPC_JERK_AUTO) can still stop from, so the takeoff
// arrives nearly at rest and the hold that follows does not overshoot. Horizontal position and yaw
// are held where the takeoff started.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct TakeoffParams {
  float speed{1.5f};              // MPC_TKO_SPEED [m/s], > 0
  float ramp_time{3.f};           // MPC_TKO_RAMP_T [s], >= 0 (0: no ramp)
  float altitude{2.5f};           // MIS_TAKEOFF_ALT [m] above the start, >= 0
  float ramp_start_speed{2.45f};  // [m/s] downward: g / MPC_Z_VEL_P_ACC (0 when that gain is 0)
  float braking_acc{4.f};         // MPC_ACC_UP_MAX [m/s^2], > 0: slowing down before the target
  float braking_jerk{4.f};        // MPC_JERK_AUTO [m/s^3], > 0

  Result validate() const;
};

void readParams(const ParameterStore& store, TakeoffParams& out);

class Takeoff {
 public:
  Result setParams(const TakeoffParams& params);  // refused: previous ones kept
  const TakeoffParams& params() const { return params_; }

  // Begins a takeoff from `position` (NED) holding `yaw`, to MIS_TAKEOFF_ALT above it, or to
  // `height` [m] (>= 0) above it. Refused if any is not finite.
  Result start(const Vec3& position, float yaw);
  Result start(const Vec3& position, float yaw, float height);

  // The setpoint for the next position-loop step of dt [s] at the measured `position`. Once the
  // target altitude is reached (within 5 cm) done() is true and the setpoint holds the target
  // point.
  TrajectorySetpoint update(float dt, const Vec3& position);

  bool active() const { return active_; }
  bool done() const { return done_; }
  const Vec3& target() const { return target_; }  // [m] NED, the point the takeoff climbs to
  float yaw() const { return yaw_; }

  void reset() { active_ = done_ = false; }

 private:
  TakeoffParams params_{};
  Vec3 target_{0.f, 0.f, 0.f};
  float yaw_{0.f};
  float time_{0.f};
  bool active_{false};
  bool done_{false};
};

Result configure(Takeoff& module, const ParameterStore& store);

}  // namespace fullact
