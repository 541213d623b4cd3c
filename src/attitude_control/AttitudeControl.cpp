#include "fullact/attitude_control/AttitudeControl.hpp"

namespace fullact {

Result AttitudeControlParams::validate() const {
  if (!gain.allFinite() || (gain.array() < 0.f).any()) {
    return Result::failure(
        "MC_ROLL_P, MC_PITCH_P, MC_YAW_P: attitude gains must be finite and >= 0");
  }
  if (!(yaw_weight >= 0.f) || !(yaw_weight <= 1.f)) {
    return Result::failure("MC_YAW_WEIGHT: yaw weight must be in [0, 1]");
  }
  if (!rate_max.allFinite() || !(rate_max.array() > 0.f).all()) {
    return Result::failure("MC_*RATE_MAX: rate limits must be finite and > 0");
  }
  return Result::success();
}

Result AttitudeControl::setParams(const AttitudeControlParams& params) {
  const Result r = params.validate();
  if (!r) {
    return r;
  }
  params_ = params;
  proportional_gain_ = params_.gain;
  // The weight scales the yaw part of the error quaternion; dividing the gain restores p.z for an
  // error that is pure yaw (PX4 does the same).
  if (params_.yaw_weight > 1e-4f) {
    proportional_gain_.z() /= params_.yaw_weight;
  }
  return Result::success();
}

Result AttitudeControl::setProportionalGain(const Vec3& p, float yaw_weight) {
  AttitudeControlParams n = params_;
  n.gain = p;
  n.yaw_weight = yaw_weight;
  return setParams(n);
}

Result AttitudeControl::setRateLimit(const Vec3& rate_limit) {
  AttitudeControlParams n = params_;
  n.rate_max = rate_limit;
  return setParams(n);
}

Result AttitudeControl::setAttitudeSetpoint(const Quat& qd, float yawspeed_setpoint) {
  const float n = qd.norm();
  if (!isFinite(qd) || !(n > 1e-3f)) {
    return Result::failure("attitude setpoint must be a finite, non-zero quaternion");
  }
  attitude_setpoint_q_ = Quat(qd.coeffs() / n);
  yawspeed_setpoint_ = std::isfinite(yawspeed_setpoint) ? yawspeed_setpoint : 0.f;
  return Result::success();
}

Vec3 AttitudeControl::update(const Quat& q_in) const {
  const float qn = q_in.norm();
  if (!isFinite(q_in) || !(qn > 1e-3f)) {
    return Vec3::Zero();
  }
  const Quat q(q_in.coeffs() / qn);
  const Quat& qd = attitude_setpoint_q_;
  const Quat q_inv = q.inverse();

  // Reduced attitude: the smallest rotation that brings the current thrust axis onto the desired
  // one. (The body z axes in NED are the rotations' third columns: the compiler computes only
  // those entries, the same values as rotating the unit vector, with fewer operations.)
  const Vec3 e_z = q.toRotationMatrix().col(2);
  const Vec3 e_z_d = qd.toRotationMatrix().col(2);
  Quat qd_red;
  if (e_z.dot(e_z_d) < -1.f + 1e-5f) {
    // Upside down relative to the setpoint: the shortest tilt axis is undefined; use the full
    // attitude, yaw included.
    qd_red = qd;
  } else {
    qd_red = Quat::FromTwoVectors(e_z, e_z_d) * q;
  }

  // What is left is a rotation about the (desired) body z axis: apply only the yaw-weight fraction.
  Quat q_mix = qd_red.inverse() * qd;
  if (q_mix.w() < 0.f) {
    q_mix.coeffs() = -q_mix.coeffs();
  }
  const float w = clampf(q_mix.w(), -1.f, 1.f);
  const float z = clampf(q_mix.z(), -1.f, 1.f);
  const float c = std::cos(params_.yaw_weight * std::acos(w));
  const float s = std::sin(params_.yaw_weight * std::asin(z));
  // qd_red * (c, 0, 0, s), written out without the factor's two zero components (the same sums).
  const Quat qd_yaw(qd_red.w() * c - qd_red.z() * s, qd_red.x() * c + qd_red.y() * s,
                    qd_red.y() * c - qd_red.x() * s, qd_red.z() * c + qd_red.w() * s);

  // Error quaternion in the body frame, shortest way round.
  Quat qe = q_inv * qd_yaw;
  if (qe.w() < 0.f) {
    qe.coeffs() = -qe.coeffs();
  }
  const Vec3 eq = 2.f * qe.vec();
  Vec3 rate_sp = eq.cwiseProduct(proportional_gain_);

  // Yaw rate feed-forward is about NED down: express that axis in the body frame.
  rate_sp += q_inv.toRotationMatrix().col(2) * yawspeed_setpoint_;

  for (int i = 0; i < 3; ++i) {
    rate_sp(i) = clampf(rate_sp(i), -params_.rate_max(i), params_.rate_max(i));
  }
  return rate_sp;
}

}  // namespace fullact
