#include "fullact/takeoff/Takeoff.hpp"

#include "fullact/motion_planning/VelocitySmoothing.hpp"

namespace fullact {

Result TakeoffParams::validate() const {
  if (!(speed > 0.f) || !std::isfinite(speed)) {
    return Result::failure("MPC_TKO_SPEED: takeoff speed must be > 0");
  }
  if (!(ramp_time >= 0.f) || !std::isfinite(ramp_time)) {
    return Result::failure("MPC_TKO_RAMP_T: takeoff ramp time must be >= 0");
  }
  if (!(altitude >= 0.f) || !std::isfinite(altitude)) {
    return Result::failure("MIS_TAKEOFF_ALT: takeoff altitude must be >= 0");
  }
  if (!(ramp_start_speed >= 0.f) || !std::isfinite(ramp_start_speed)) {
    return Result::failure("MPC_Z_VEL_P_ACC: takeoff ramp start speed must be finite and >= 0");
  }
  if (!(braking_acc > 0.f) || !(braking_jerk > 0.f) || !std::isfinite(braking_acc) ||
      !std::isfinite(braking_jerk)) {
    return Result::failure("MPC_ACC_UP_MAX, MPC_JERK_AUTO: takeoff braking limits must be > 0");
  }
  return Result::success();
}

Result Takeoff::setParams(const TakeoffParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

Result Takeoff::start(const Vec3& position, float yaw) {
  return start(position, yaw, params_.altitude);
}

Result Takeoff::start(const Vec3& position, float yaw, float height) {
  if (!isFinite(position) || !std::isfinite(yaw)) {
    return Result::failure("takeoff refused: position or heading unknown");
  }
  if (!(height >= 0.f) || !std::isfinite(height)) {
    return Result::failure("takeoff refused: height must be finite and >= 0");
  }
  target_ = Vec3(position.x(), position.y(), position.z() - height);
  yaw_ = yaw;
  time_ = 0.f;
  active_ = true;
  done_ = false;
  return Result::success();
}

TrajectorySetpoint Takeoff::update(float dt, const Vec3& position) {
  TrajectorySetpoint sp;
  sp.yaw = yaw_;
  if (done_ ||
      (std::isfinite(position.z()) && position.z() <= target_.z() + kTakeoffArrivalTolerance)) {
    done_ = true;
    sp.position = target_;
    return sp;
  }
  time_ += dt;
  sp.position = Vec3(target_.x(), target_.y(), kNaN);
  const float ramp = params_.ramp_time > 0.f ? clampf(time_ / params_.ramp_time, 0.f, 1.f) : 1.f;
  const float v0 = params_.ramp_start_speed;
  // The climb rate a stop at the target still allows (the auto trajectory's limits).
  const float remaining = std::isfinite(position.z()) ? position.z() - target_.z() : 0.f;
  const float v_stop =
      maxSpeedForDistance(remaining, 0.f, params_.braking_acc, params_.braking_jerk);
  const float climb = fminOf(params_.speed, v_stop);
  sp.velocity = Vec3(kNaN, kNaN, fmaxOf(v0 + (-params_.speed - v0) * ramp, -climb));
  return sp;
}

}  // namespace fullact
