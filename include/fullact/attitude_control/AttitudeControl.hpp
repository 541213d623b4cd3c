// Quaternion attitude control with PX4's semantics (PX4 src/modules/mc_att_control AttitudeControl,
// after Brescianini, Hehn, D'Andrea 2013): the tilt (reduced attitude, body z axis) is corrected
// first, the yaw error only in proportion to the yaw weight; the error quaternion times a P gain
// gives the body rate setpoint, plus the yaw-rate feed-forward, limited per axis.
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

class AttitudeControl {
 public:
  // p: roll, pitch, yaw gains [1/s] (>= 0); yaw_weight in [0, 1]. As PX4, the yaw gain is divided by
  // the weight internally so that a pure yaw error is still corrected with gain p.z.
  Result setProportionalGain(const Vec3& p, float yaw_weight);
  Result setRateLimit(const Vec3& rate_limit);  // [rad/s] per body axis, > 0

  // qd: desired attitude (normalized internally; a non-finite or zero one is refused and the previous
  // setpoint kept). yawspeed: feed-forward yaw rate about NED down [rad/s] (NaN = 0).
  Result setAttitudeSetpoint(const Quat& qd, float yawspeed_setpoint);

  // Body rate setpoint [rad/s] for the current attitude q (body -> NED). A non-finite q gives zero.
  Vec3 update(const Quat& q) const;

  const Quat& attitudeSetpoint() const { return attitude_setpoint_q_; }
  float yawWeight() const { return yaw_w_; }

 private:
  Vec3 proportional_gain_{6.5f, 6.5f, 2.8f / 0.4f};
  Vec3 rate_limit_{deg2rad(220.f), deg2rad(220.f), deg2rad(200.f)};
  float yaw_w_{0.4f};
  Quat attitude_setpoint_q_{Quat::Identity()};
  float yawspeed_setpoint_{0.f};
};

}  // namespace fullact
