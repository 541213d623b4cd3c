// Multicopter position control with PX4's semantics (PX4 src/modules/mc_pos_control PositionControl):
// P on position, PID on velocity with tracking anti-windup on the horizontal integrator, velocity,
// tilt and thrust limits, vertical-thrust priority with a horizontal margin. NaN in a setpoint
// component means "not controlled" (the axis is then driven by the next derivative that is given).
//
// Output: the desired thrust F_des^I in NED, normalized (1 = maximum collective thrust, same unit on
// every axis) with gravity already compensated: hovering gives (0, 0, -hover_thrust). It is exactly
// PX4's thrust setpoint vector; turning it into an attitude and a body thrust is left to the
// attitude and thrust setpoint generators.
#pragma once

#include <cmath>
#include <limits>

#include "fullact/common/math.hpp"

namespace fullact {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// PX4's trajectory_setpoint: every component NaN = not controlled. `attitude` is FullAct's 6-D
// extension for the full-pose strategy (NaN quaternion = not given); PositionControl ignores it.
struct TrajectorySetpoint {
  Vec3 position{kNaN, kNaN, kNaN};      // [m] NED
  Vec3 velocity{kNaN, kNaN, kNaN};      // [m/s] NED, feed-forward when position is also given
  Vec3 acceleration{kNaN, kNaN, kNaN};  // [m/s^2] NED, feed-forward
  float yaw{kNaN};                      // [rad]
  float yawspeed{kNaN};                 // [rad/s]
  Quat attitude{kNaN, kNaN, kNaN, kNaN};  // body -> NED, full-pose only

  bool hasAttitude() const { return isFinite(attitude) && attitude.norm() > 0.5f; }
};

struct PositionControlStates {
  Vec3 position{0.f, 0.f, 0.f};      // [m] NED
  Vec3 velocity{0.f, 0.f, 0.f};      // [m/s] NED
  Vec3 acceleration{0.f, 0.f, 0.f};  // [m/s^2] NED, derivative of the velocity (for the D term)
  float yaw{0.f};                    // [rad]
};

class PositionControl {
 public:
  // Every setter refuses non-finite or out-of-range values and keeps the previous ones.
  Result setPositionGains(const Vec3& p);  // [1/s], >= 0
  Result setVelocityGains(const Vec3& p, const Vec3& i, const Vec3& d);  // >= 0, p.x > 0
  // [m/s] horizontal norm, upward and downward speed, all > 0.
  Result setVelocityLimits(float horizontal, float up, float down);
  // Normalized collective thrust: 0 <= min < max <= 1.
  Result setThrustLimits(float min, float max);
  Result setHorizontalThrustMargin(float margin);  // [0, 1)
  Result setTiltLimit(float tilt);  // [rad], (0, pi/2]
  // Hover thrust in (0, 1]. Takes effect without a thrust step: the vertical integrator absorbs the
  // change (PX4 updateHoverThrust behaviour).
  Result setHoverThrust(float hover_thrust);

  void setState(const PositionControlStates& states) { states_ = states; }

  // The horizontal thrust (NED, normalized) the stages after this one actually produced in the last
  // step: the Thrust Setpoint Generator bounds the lateral thrust and the allocation may cut it
  // further, neither of which this controller sees. The tracking anti-windup treats whatever they did
  // not produce as saturation, so the integrator does not wind up while pushing against a wall or a
  // lateral limit. NaN (the default) means unknown: only this controller's own limits count.
  void setProducedHorizontalThrust(const Vec2& thrust_xy) { thr_xy_produced_ = thrust_xy; }
  void setInputSetpoint(const TrajectorySetpoint& setpoint);

  // Runs the cascade for a time step dt [s] (> 0). Returns false when the setpoint combination is
  // invalid or a needed state is not finite (see inputValid()); the thrust setpoint and the integrator
  // then keep their previous values.
  bool update(float dt);

  // PX4's rule: each axis needs a position, velocity or acceleration setpoint; x and y come in
  // pairs; a controlled position needs a finite position estimate, and a controlled position or
  // velocity finite velocity and acceleration estimates.
  bool inputValid() const;

  void resetIntegral() {
    vel_int_.setZero();
    thr_xy_produced_ = Vec2(kNaN, kNaN);
  }

  const Vec3& thrustSetpoint() const { return thr_sp_; }        // F_des^I
  const Vec3& velocitySetpoint() const { return vel_sp_; }      // after limits (NaN: not used)
  const Vec3& accelerationSetpoint() const { return acc_sp_; }  // [m/s^2]
  const Vec3& integral() const { return vel_int_; }
  float yawSetpoint() const { return yaw_sp_; }
  float yawspeedSetpoint() const { return yawspeed_sp_; }
  float hoverThrust() const { return hover_thrust_; }
  float tiltLimit() const { return lim_tilt_; }
  float thrustMin() const { return lim_thr_min_; }
  float thrustMax() const { return lim_thr_max_; }

 private:
  void positionControl();
  void velocityControl(float dt);
  void accelerationControl();

  // Gains and limits: PX4 defaults (DESIGN.md section 7).
  Vec3 gain_pos_p_{0.95f, 0.95f, 1.f};
  Vec3 gain_vel_p_{1.8f, 1.8f, 4.f};
  Vec3 gain_vel_i_{0.4f, 0.4f, 2.f};
  Vec3 gain_vel_d_{0.2f, 0.2f, 0.f};
  float lim_vel_horizontal_{12.f};
  float lim_vel_up_{3.f};
  float lim_vel_down_{1.5f};
  float lim_thr_min_{0.12f};
  float lim_thr_max_{1.f};
  float lim_thr_xy_margin_{0.3f};
  float lim_tilt_{deg2rad(45.f)};
  float hover_thrust_{0.5f};

  PositionControlStates states_{};
  Vec3 pos_sp_{kNaN, kNaN, kNaN};
  Vec3 vel_sp_{kNaN, kNaN, kNaN};
  Vec3 acc_sp_{kNaN, kNaN, kNaN};
  Vec3 thr_sp_{0.f, 0.f, 0.f};
  float yaw_sp_{kNaN};
  float yawspeed_sp_{kNaN};
  Vec3 vel_int_{0.f, 0.f, 0.f};
  Vec2 thr_xy_produced_{kNaN, kNaN};
};

namespace control_math {

// Rotates the unit vector `body_unit` toward `world_unit` so that the angle between them is at most
// max_angle (PX4 ControlMath::limitTilt). Vectors exactly opposite tilt toward +x.
void limitTilt(Vec3& body_unit, const Vec3& world_unit, float max_angle);

// v0 + s * v1 with the largest s in [0, 1] whose norm is <= max; if v0 alone exceeds max, v0 scaled
// to max (PX4 ControlMath::constrainXY: v0 has priority over v1).
Vec2 constrainXY(const Vec2& v0, const Vec2& v1, float max);

}  // namespace control_math

}  // namespace fullact
