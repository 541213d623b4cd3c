// Multicopter position control with PX4's semantics (PX4 src/modules/mc_pos_control
// PositionControl): P on position, PID on velocity with tracking anti-windup on the horizontal
// integrator, velocity, tilt and thrust limits, vertical-thrust priority with a horizontal margin.
// NaN in a setpoint component means "not controlled" (the axis is then driven by the next
// derivative that is given).
//
// Output: the desired thrust F_des^I in NED, normalized (1 = maximum collective thrust, same unit
// on every axis) with gravity already compensated: hovering gives (0, 0, -hover_thrust). It is
// exactly PX4's thrust setpoint vector; turning it into an attitude and a body thrust is left to
// the attitude and thrust setpoint generators.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/position_control/PushLimit.hpp"

namespace fullact {

struct PositionControlStates {
  Vec3 position{0.f, 0.f, 0.f};      // [m] NED
  Vec3 velocity{0.f, 0.f, 0.f};      // [m/s] NED
  Vec3 acceleration{0.f, 0.f, 0.f};  // [m/s^2] NED, derivative of the velocity (for the D term)
  float yaw{0.f};                    // [rad]
};

// Gains and limits (PX4 defaults), all validated together: the thrust limits and the hover thrust
// constrain each other, so they can only be checked as a set.
struct PositionControlParams {
  Vec3 pos_p{0.95f, 0.95f, 1.f};  // MPC_XY_P, MPC_Z_P [1/s], >= 0
  Vec3 vel_p{1.8f, 1.8f, 4.f};    // MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC, >= 0, horizontal > 0
  Vec3 vel_i{0.4f, 0.4f, 2.f};    // MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC, >= 0
  Vec3 vel_d{0.2f, 0.2f, 0.f};    // MPC_XY_VEL_D_ACC, MPC_Z_VEL_D_ACC, >= 0
  float vel_max_xy{12.f};         // MPC_XY_VEL_MAX [m/s], > 0
  float vel_max_up{3.f};          // MPC_Z_VEL_MAX_UP [m/s], > 0
  float vel_max_down{1.5f};       // MPC_Z_VEL_MAX_DN [m/s], > 0
  float thr_min{0.12f};           // MPC_THR_MIN, normalized: 0 <= min < hover < max <= 1
  float thr_max{1.f};             // MPC_THR_MAX
  float hover_thrust{0.5f};       // MPC_THR_HOVER
  float thr_xy_margin{0.3f};      // MPC_THR_XY_MARG, [0, 1)
  float tilt_max{deg2rad(45.f)};  // MPC_TILTMAX_AIR [rad], (0, pi/2]

  Result validate() const;
};

// Reads the MPC_* values above from the store (no validation), and configure = read + setParams.
void readParams(const ParameterStore& store, PositionControlParams& out);

class PositionControl {
 public:
  // Refused (see PositionControlParams::validate) leaves every previous value in force. A new hover
  // thrust takes effect without a thrust step: the vertical integrator absorbs the change (PX4
  // updateHoverThrust behaviour).
  Result setParams(const PositionControlParams& params);
  const PositionControlParams& params() const { return params_; }

  // Single-group setters, each a setParams with the other values kept.
  Result setPositionGains(const Vec3& p);
  Result setVelocityGains(const Vec3& p, const Vec3& i, const Vec3& d);
  Result setVelocityLimits(float horizontal, float up, float down);
  Result setThrustLimits(float min, float max);
  Result setHorizontalThrustMargin(float margin);
  Result setTiltLimit(float tilt);
  Result setHoverThrust(float hover_thrust);

  void setState(const PositionControlStates& states) { states_ = states; }

  // The horizontal thrust (NED, normalized) the stages after this one will deliver of the last
  // demand when they cut it in a way no tilt can undo (a prescribed attitude held against the
  // lateral limit with the guard off): the tracking anti-windup counts the rest as saturation, so
  // the integrator does not wind up against it. NaN (the default): nothing is cut for good, only
  // this controller's own limits count. A cut that more tilt removes must not be fed here: the
  // integrator has to keep asking until the strategy tilts (docs/control.md, "Anti-windup").
  void setProducedHorizontalThrust(const Vec2& thrust_xy) { thr_xy_produced_ = thrust_xy; }

  // What the attitude strategy delivers horizontally without tilting further, along the current
  // demand (normalized; infinity: no bound), for the bounded push (PushLimit).
  void setHorizontalCapacity(float capacity) { capacity_ = capacity; }
  // The same, asked of a source during update() only when the bounded push needs it (a horizontal
  // speed is commanded): the strategy's capacity costs table look-ups.
  class CapacitySource {
   public:
    virtual float horizontalCapacity() const = 0;

   protected:
    ~CapacitySource() = default;
  };
  bool pushLimited() const { return push_.active(); }
  void setInputSetpoint(const TrajectorySetpoint& setpoint);

  // Runs the cascade for a time step dt [s] (> 0). Returns false when the setpoint combination is
  // invalid or a needed state is not finite (see inputValid()); the thrust setpoint and the
  // integrator then keep their previous values. `capacity`, if given, replaces the value of
  // setHorizontalCapacity() for this call.
  bool update(float dt, const CapacitySource* capacity = nullptr);

  // PX4's rule: each axis needs a position, velocity or acceleration setpoint; x and y come in
  // pairs; a controlled position needs a finite position estimate, and a controlled position or
  // velocity finite velocity and acceleration estimates.
  bool inputValid() const;

  void resetIntegral() {
    vel_int_.setZero();
    thr_xy_produced_ = Vec2(kNaN, kNaN);
    push_.reset();
  }

  const Vec3& thrustSetpoint() const { return thr_sp_; }  // F_des^I
  // The thrust that holds the vehicle still against gravity and what the integrator has learnt of
  // the disturbances: F_des^I for an acceleration equal to the integral term alone (normalized,
  // NED, no limits applied).
  Vec3 holdThrust() const {
    return Vec3(vel_int_.x(), vel_int_.y(), vel_int_.z() - kGravity) *
           (params_.hover_thrust / kGravity);
  }
  const Vec3& velocitySetpoint() const { return vel_sp_; }      // after limits (NaN: not used)
  const Vec3& accelerationSetpoint() const { return acc_sp_; }  // [m/s^2]
  const Vec3& integral() const { return vel_int_; }
  float yawSetpoint() const { return yaw_sp_; }
  float yawspeedSetpoint() const { return yawspeed_sp_; }
  float hoverThrust() const { return params_.hover_thrust; }
  float tiltLimit() const { return params_.tilt_max; }
  float thrustMin() const { return params_.thr_min; }
  float thrustMax() const { return params_.thr_max; }

 private:
  void positionControl();
  void velocityControl(float dt, const CapacitySource* capacity);
  void accelerationControl();

  PositionControlParams params_{};
  PositionControlStates states_{};
  Vec3 pos_sp_{kNaN, kNaN, kNaN};
  Vec3 vel_sp_{kNaN, kNaN, kNaN};
  Vec3 acc_sp_{kNaN, kNaN, kNaN};
  Vec3 thr_sp_{0.f, 0.f, 0.f};
  float yaw_sp_{kNaN};
  float yawspeed_sp_{kNaN};
  Vec3 vel_int_{0.f, 0.f, 0.f};
  Vec2 thr_xy_produced_{kNaN, kNaN};
  float capacity_{std::numeric_limits<float>::infinity()};
  float tan_tilt_max_{std::tan(PositionControlParams{}.tilt_max)};  // of params_, for each update
  PushLimit push_{};
};

Result configure(PositionControl& module, const ParameterStore& store);

// PX4's failsafe for a setpoint that cannot be flown: stop (zero velocity) on the axes that have a
// velocity estimate, else only balance gravity (zero acceleration); x and y go together.
TrajectorySetpoint failsafeSetpoint(const Vec3& velocity_estimate, float yaw);

namespace control_math {

// Rotates the unit vector `body_unit` toward `world_unit` so that the angle between them is at most
// max_angle (PX4 ControlMath::limitTilt). Vectors exactly opposite tilt toward +x.
void limitTilt(Vec3& body_unit, const Vec3& world_unit, float max_angle);

// v0 + s * v1 with the largest s in [0, 1] whose norm is <= max; if v0 alone exceeds max, v0 scaled
// to max (PX4 ControlMath::constrainXY: v0 has priority over v1).
Vec2 constrainXY(const Vec2& v0, const Vec2& v1, float max);

}  // namespace control_math

}  // namespace fullact
