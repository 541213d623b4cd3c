// The tasks of the manual modes (PX4 FlightTaskManualPosition, FlightTaskManualAltitude and the
// stabilized mode). Sticks as in ManualControlSetpoint; pitch forward and roll right move the
// vehicle forward and right in its heading frame. What the sticks ask for is a translation (a
// velocity or an acceleration); the attitude strategy (FA_ATT_MODE) decides the attitude that
// produces it, so with zero-tilt the same sticks move the vehicle without tilting it.
#pragma once

#include "fullact/flight_tasks/FlightTask.hpp"

namespace fullact {

// What every manual task holds: its parameters (refused ones leave the previous in force) and the
// latest sticks.
class FlightTaskManualBase {
 public:
  Result setParams(const ManualTaskParams& params);
  const ManualTaskParams& params() const { return params_; }
  void setSticks(const ManualControlSetpoint& sticks) { sticks_ = sticks; }
  const ManualControlSetpoint& sticks() const { return sticks_; }

 protected:
  ManualTaskParams params_{};
  ManualControlSetpoint sticks_{};
};

// POSCTL. Sticks give a horizontal velocity up to MPC_VEL_MANUAL (dead zone MPC_HOLD_DZ, curve
// MPC_XY_MAN_EXPO), smoothed within MPC_ACC_HOR_MAX and MPC_JERK_MAX; the throttle a climb rate
// (StickAltitude); the yaw stick a yaw rate (StickYaw). Centred sticks brake along the smoothed
// trajectory and hold the position where it stops (its position is the setpoint while braking).
class FlightTaskManualPosition : public FlightTaskManualBase {
 public:
  void activate(const FlightTaskState& state);
  TrajectorySetpoint update(float dt, const FlightTaskState& state);

 private:
  Motion3D xy_{};  // the smoothed horizontal motion (z unused)
  StickAltitude altitude_{};
  StickYaw yaw_{};
};

// ALTCTL. Sticks give a horizontal acceleration (stickAcceleration, MPC_MAN_TILT_MAX) with neither
// velocity nor position held; throttle and yaw as in Position mode.
class FlightTaskManualAltitude : public FlightTaskManualBase {
 public:
  void activate(const FlightTaskState& state);
  TrajectorySetpoint update(float dt, const FlightTaskState& state);

 private:
  StickAltitude altitude_{};
  StickYaw yaw_{};
};

// MANUAL and STABILIZED (the same on a multicopter). Sticks give a horizontal acceleration as in
// Altitude mode, the throttle the vertical thrust directly: MPC_MANTHR_MIN at the bottom, the hover
// thrust at the centre, MPC_THR_MAX at the top (linear in each half, PX4's "rescale to hover"),
// expressed as the vertical acceleration that thrust gives at hover.
class FlightTaskManualStabilized : public FlightTaskManualBase {
 public:
  void activate(const FlightTaskState& state);
  TrajectorySetpoint update(float dt, const FlightTaskState& state);

  // The vertical thrust (normalized, upward) of a throttle stick position.
  static float thrustOfThrottle(float throttle, const ManualTaskParams& p);

 private:
  StickYaw yaw_{};
};

}  // namespace fullact
