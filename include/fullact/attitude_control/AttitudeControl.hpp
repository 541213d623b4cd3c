// Quaternion attitude control with PX4's semantics (PX4 src/modules/mc_att_control AttitudeControl,
// after Brescianini, Hehn, D'Andrea 2013): the tilt (reduced attitude, body z axis) is corrected
// first, the yaw error only in proportion to the yaw weight; the error quaternion times a P gain
// gives the body rate setpoint, plus the yaw-rate feed-forward, limited per axis.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct AttitudeControlParams {
  Vec3 gain{6.5f, 6.5f, 2.8f};  // MC_ROLL_P, MC_PITCH_P, MC_YAW_P [1/s], >= 0
  float yaw_weight{0.4f};       // MC_YAW_WEIGHT, [0, 1]
  Vec3 rate_max{deg2rad(220.f), deg2rad(220.f), deg2rad(200.f)};  // MC_*RATE_MAX [rad/s], > 0

  Result validate() const;
};

void readParams(const ParameterStore& store, AttitudeControlParams& out);

class AttitudeControl {
 public:
  // As PX4, the yaw gain is divided by the weight internally so that a pure yaw error is still
  // corrected with gain p.z. Refused values keep the previous ones.
  Result setParams(const AttitudeControlParams& params);
  const AttitudeControlParams& params() const { return params_; }
  Result setProportionalGain(const Vec3& p, float yaw_weight);  // setParams, other values kept
  Result setRateLimit(const Vec3& rate_limit);

  // qd: desired attitude (normalized internally; a non-finite or zero one is refused and the
  // previous setpoint kept). yawspeed: feed-forward yaw rate about NED down [rad/s] (NaN = 0).
  Result setAttitudeSetpoint(const Quat& qd, float yawspeed_setpoint);

  // Body rate setpoint [rad/s] for the current attitude q (body -> NED). A non-finite q gives zero.
  Vec3 update(const Quat& q) const;

  const Quat& attitudeSetpoint() const { return attitude_setpoint_q_; }
  float yawWeight() const { return params_.yaw_weight; }

 private:
  AttitudeControlParams params_{};
  Vec3 proportional_gain_{6.5f, 6.5f, 2.8f / 0.4f};  // params_.gain, yaw divided by the weight
  Quat attitude_setpoint_q_{Quat::Identity()};
  float yawspeed_setpoint_{0.f};
};

Result configure(AttitudeControl& module, const ParameterStore& store);

}  // namespace fullact
