// Attitude Setpoint Generator (paper section 3).
//
// From the desired thrust F_des^I (NED, gravity compensated, normalized), the desired yaw and the
// current attitude, builds the attitude setpoint of the selected attitude strategy. Switching the
// strategy or its parameters in flight is bumpless: the setpoint then rotates toward the new target
// at most FA_SW_RATE, never steps. Invalid input never reaches the output: the last valid setpoint
// is held (or level at the current yaw before the first valid input) and a flag says so.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

// Values of FA_ATT_MODE.
enum class AttitudeStrategy : uint8_t {
  FullTilt = 0,
  MinimumTilt = 1,
  ZeroTilt = 2,
  FixedTilt = 3,
  FixedAttitude = 4,
  FullPose = 5,
};
constexpr int kAttitudeStrategyCount = 6;
const char* toString(AttitudeStrategy s);

struct AttitudeSetpointParams {
  AttitudeStrategy strategy{AttitudeStrategy::FullTilt};  // FA_ATT_MODE
  float tilt_angle{0.f};      // FA_TILT_ANG [rad], fixed-tilt angle lambda_des, [0, pi/2]
  float tilt_direction{0.f};  // FA_TILT_DIR [rad], kappa_des from North toward East, [-pi, pi]
  float roll{0.f};            // FA_ROLL [rad], fixed-attitude phi_des, [-pi/2, pi/2]
  float pitch{0.f};           // FA_PITCH [rad], fixed-attitude theta_des, [-pi/2, pi/2]
  float switch_rate{deg2rad(30.f)};  // FA_SW_RATE [rad/s], > 0
  bool guard{true};                  // FA_GUARD: prescribed attitudes give way when infeasible

  Result validate() const;
};

// Reads this struct's values from the store (FA_* values), without validation.
void readParams(const ParameterStore& store, AttitudeSetpointParams& out);

struct AttitudeSetpointInput {
  Vec3 thrust_ned{0.f, 0.f, 0.f};  // F_des^I, normalized, gravity compensated
  // The part of F_des^I that holds the vehicle where it is (hover thrust plus the position loop's
  // integral term, i.e. gravity and the disturbances it has learnt), without the manoeuvre: what
  // the feasibility guard checks (docs/strategies.md). NaN: F_des^I itself.
  Vec3 thrust_hold_ned{kNaN, kNaN, kNaN};
  // Measured acceleration [m/s^2], NED, for the guard: a vehicle accelerating against its demand is
  // being carried off, not manoeuvring. NaN: unknown.
  Vec3 acceleration_ned{kNaN, kNaN, kNaN};
  float yaw{0.f};  // psi_des [rad]
  Quat q_current{Quat::Identity()};
  // Full-pose strategy only: the attitude of the 6-D setpoint. Ignored by the other strategies.
  Quat q_pose{Quat::Identity()};
  float dt{0.f};  // [s] since the previous update; used by the bumpless transition
};

// Status bits.
enum AttitudeSetpointFlags : uint16_t {
  kAttInputInvalid = 1u << 0,        // non-finite input: output held
  kAttTransition = 1u << 1,          // rotating toward a newly selected strategy / parameter set
  kAttUnderactuated = 1u << 2,       // airframe cannot make lateral thrust: forced to full-tilt
  kAttZeroThrust = 1u << 3,          // |F_des| ~ 0: level setpoint (PX4 behaviour)
  kAttMinTiltLateralOnly = 1u << 4,  // minimum-tilt demand fits the lateral limit: zero tilt
  kAttGuardActive = 1u << 5,  // the guard has taken over (holding needs most of the limit) or the
                              // prescribed attitude is still giving way (guard_deviation > 0)
  kAttBeyondHover = 1u << 6,  // warning: the fixed attitude cannot hold the hover thrust (the guard
                              // takes care of it in flight; checkHoverEnvelope)
};

// Whether a strategy prescribes the attitude (rather than deriving it from the thrust): the ones
// the feasibility guard watches.
constexpr bool prescribesAttitude(AttitudeStrategy s) {
  return s == AttitudeStrategy::ZeroTilt || s == AttitudeStrategy::FixedTilt ||
         s == AttitudeStrategy::FixedAttitude || s == AttitudeStrategy::FullPose;
}

// The status angles are computed on demand: logging runs slower than the attitude loop, and the
// five inverse trigonometric functions they take would cost more than the strategy itself.
struct AttitudeSetpoint {
  Quat q{Quat::Identity()};                               // attitude setpoint, body -> NED
  AttitudeStrategy strategy{AttitudeStrategy::FullTilt};  // strategy in force
  uint16_t flags{0};
  float guard_deviation{0.f};  // [rad] rotation the guard applies to the prescribed attitude

  Vec3 euler() const { return eulerFromQuat(q); }  // roll, pitch, yaw (ZYX), for logging
  // Angle between the setpoint's z axis and down, and the direction (rad from North toward East) in
  // which its thrust axis leans.
  Tilt tilt() const { return tiltOf(q); }
};

class AttitudeSetpointGenerator {
 public:
  // Refused parameters leave the previous ones in force.
  Result setParams(const AttitudeSetpointParams& params);
  const AttitudeSetpointParams& params() const { return params_; }

  // The limit object shared with the Thrust Setpoint Generator (minimum-tilt uses it). Must outlive
  // the generator; nullptr means no lateral capacity (minimum-tilt then equals full-tilt).
  void setLateralLimit(const LateralThrustLimit* limit) { limit_ = limit; }

  // An underactuated airframe (allocation rank < 6) can only fly full-tilt.
  void setFullyActuated(bool fully_actuated) { fully_actuated_ = fully_actuated; }

  // The reference fork's "estimate" mode: fly full-tilt into the wind, then call this to store the
  // measured tilt angle/direction as the fixed-tilt parameters and roll/pitch as the fixed-attitude
  // parameters. Refuses a non-finite attitude. The new values are returned by params().
  Result captureTilt(const Quat& q_measured);

  AttitudeSetpoint update(const AttitudeSetpointInput& in);

  // Checks whether the fixed strategies' parameters (fixed-tilt at any yaw, fixed-attitude) can
  // hold `hover_thrust` within the lateral limit, and raises kAttBeyondHover in every output if
  // not. The parameters are kept: in flight the guard gives way. Call after the parameters or the
  // limit changed (start-up work: a few dozen table look-ups).
  void checkHoverEnvelope(float hover_thrust);

  // The horizontal thrust (normalized, NED) the strategy can give along the horizontal direction of
  // `in.thrust_ned`, keeping its vertical component, at its own attitude: level for minimum-tilt
  // and zero-tilt, the prescribed one for the fixed strategies and full-pose, before any guard.
  // Full-tilt tilts for every demand: infinity. The position loop bounds a push that makes no
  // progress to it.
  float horizontalCapacity(const AttitudeSetpointInput& in) const;

  // What the fixed strategies need of their parameters, computed once per parameter change rather
  // than once per update: the fixed-tilt z axis and the fixed-attitude roll/pitch rotation.
  struct Precomputed {
    Vec3 fixed_tilt_z{0.f, 0.f, 1.f};
    Quat roll_pitch{Quat::Identity()};  // Ry(theta_des) Rx(phi_des)
  };
  static Precomputed precompute(const AttitudeSetpointParams& p);

  // Steady-state target of a strategy, without transition or input checks (input must be finite).
  // Public so tools and tests can evaluate a strategy directly.
  static Quat target(const AttitudeSetpointParams& p, const Precomputed& pre,
                     const AttitudeSetpointInput& in, const LateralThrustLimit* limit,
                     uint16_t* flags = nullptr);
  static Quat target(const AttitudeSetpointParams& p, const AttitudeSetpointInput& in,
                     const LateralThrustLimit* limit, uint16_t* flags = nullptr) {
    return target(p, precompute(p), in, limit, flags);
  }

  // Clears the history (held setpoint, transition), e.g. when the vehicle is disarmed.
  void reset();

 private:
  AttitudeSetpointParams params_{};
  Precomputed pre_{};
  const LateralThrustLimit* limit_{nullptr};
  bool fully_actuated_{true};

  // The guard's rotation of the prescribed attitude: angle (rate-limited) and NED axis.
  Quat guard(const Quat& q_prescribed, const AttitudeSetpointInput& in, float* deviation);
  // Whether holding (thrust in the prescribed body) is certainly below the engage threshold.
  bool clearlyHolds(const Vec3& hold_body) const;
  float guard_angle_{0.f};
  Vec3 guard_axis_{1.f, 0.f, 0.f};
  bool guard_engaged_{false};
  bool beyond_hover_{false};

  Quat last_q_{Quat::Identity()};
  float last_yaw_{0.f};  // the heading last_q_ was made for
  bool have_last_{false};
  bool transition_{false};
  AttitudeStrategy last_strategy_{AttitudeStrategy::FullTilt};
};

// PX4 bodyzToAttitude: the attitude whose z axis is `body_z` (NED, any length) and whose x axis
// points toward `yaw` as far as the tilt allows (paper: i_S = y_C x k_S, j_S = k_S x i_S). Zero
// vector: level. Inverted: nose kept to the front. z axis in the XY plane: x axis set to down.
Quat attitudeFromBodyZ(Vec3 body_z, float yaw);

// readParams, then setParams (refused: the previous parameters stay in force).
Result configure(AttitudeSetpointGenerator& module, const ParameterStore& store);

}  // namespace fullact
