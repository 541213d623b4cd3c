// What every flight task shares (PX4 flight_mode_manager's FlightTask base and its stick
// utilities): the estimate a task sees, the parameters of the manual and auto tasks, and the stick
// shaping. Each task is a small class with setters, activate() when it takes over and one update()
// per position-loop step that returns the TrajectorySetpoint the position controller flies (NaN =
// not controlled, PX4's rule).
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/motion_planning/PositionSmoothing.hpp"
#include "fullact/motion_planning/VelocitySmoothing.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/takeoff/Takeoff.hpp"

namespace fullact {

// The estimate a task works from (NED).
struct FlightTaskState {
  Vec3 position{0.f, 0.f, 0.f};  // [m]
  Vec3 velocity{0.f, 0.f, 0.f};  // [m/s]
  float yaw{0.f};                // [rad]
};

// The manual modes (Position, Altitude, Manual/Stabilized).
struct ManualTaskParams {
  float vel_manual{10.f};              // MPC_VEL_MANUAL, at most MPC_XY_VEL_MAX [m/s], > 0
  float acc_hor_max{5.f};              // MPC_ACC_HOR_MAX [m/s^2], > 0
  float jerk_max{8.f};                 // MPC_JERK_MAX [m/s^3], > 0
  float hold_dz{0.1f};                 // MPC_HOLD_DZ, [0, 1)
  float xy_expo{0.6f};                 // MPC_XY_MAN_EXPO, [0, 1]
  float z_expo{0.6f};                  // MPC_Z_MAN_EXPO, [0, 1]
  float yaw_expo{0.6f};                // MPC_YAW_EXPO, [0, 1]
  float vel_up{3.f};                   // MPC_Z_VEL_MAX_UP [m/s], > 0: full throttle up
  float vel_down{1.5f};                // MPC_Z_VEL_MAX_DN [m/s], > 0: full throttle down
  float acc_up{4.f};                   // MPC_ACC_UP_MAX [m/s^2], > 0
  float acc_down{3.f};                 // MPC_ACC_DOWN_MAX [m/s^2], > 0
  float yaw_rate_max{deg2rad(150.f)};  // MPC_MAN_Y_MAX [rad/s], >= 0
  float tilt_max{deg2rad(35.f)};       // MPC_MAN_TILT_MAX [rad], (0, 90 deg)
  float thr_min{0.08f};                // MPC_MANTHR_MIN: vertical thrust at the lowest throttle
  float hover_thrust{0.5f};            // MPC_THR_HOVER: at the centre; thr_min < hover < thr_max
  float thr_max{1.f};                  // MPC_THR_MAX: at the top

  Result validate() const;
};

// The auto modes (Mission, Hold, Return, Land, Takeoff).
struct AutoTaskParams {
  PositionSmoothingParams trajectory{};
  float yaw_rate_max{deg2rad(60.f)};  // MPC_YAWRAUTO_MAX [rad/s], > 0
  float land_speed{0.7f};             // MPC_LAND_SPEED [m/s], > 0
  float land_alt1{10.f};              // MPC_LAND_ALT1 [m], >= land_alt2
  float land_alt2{5.f};               // MPC_LAND_ALT2 [m], >= 0
  TakeoffParams takeoff{};

  Result validate() const;
};

struct FlightTasksParams {
  ManualTaskParams manual{};
  AutoTaskParams autos{};

  Result validate() const;
};

void readParams(const ParameterStore& store, FlightTasksParams& out);

// PX4's stick shaping: a dead zone around the centre (the rest rescaled to [0, 1]), then the
// exponential curve (1 - e) x + e x^3.
float stickExpo(float stick, float expo, float deadzone);

// The yaw stick as a yaw rate (MPC_MAN_Y_MAX, MPC_YAW_EXPO), integrated into a yaw setpoint that is
// held while the stick is centred (PX4 StickYaw).
class StickYaw {
 public:
  void reset(float yaw) { yaw_ = yaw; }
  // Writes yaw and yawspeed of `sp`.
  void update(float dt, float stick, const ManualTaskParams& p, TrajectorySetpoint& sp);

 private:
  float yaw_{0.f};
};

// The throttle stick as a climb rate (MPC_Z_VEL_MAX_UP/DN, MPC_Z_MAN_EXPO) smoothed with the
// acceleration and jerk limits; centred, the smoothed rate brakes to zero and the altitude where it
// ends is held (PX4 ManualVelocitySmoothingZ with its altitude lock).
class StickAltitude {
 public:
  void reset(float z, float vz);
  // Writes position.z, velocity.z and acceleration.z of `sp`.
  void update(float dt, float throttle, float z, const ManualTaskParams& p, TrajectorySetpoint& sp);

 private:
  VelocitySmoothing smoothing_{};
};

// Roll and pitch sticks as a horizontal acceleration in the heading frame, g tan(MPC_MAN_TILT_MAX)
// at full deflection (the stick vector limited to unit length).
Vec2 stickAcceleration(const ManualControlSetpoint& sticks, float yaw, float tilt_max);

}  // namespace fullact
