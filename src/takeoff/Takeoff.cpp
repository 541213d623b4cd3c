#include "fullact/takeoff/Takeoff.hpp"

namespace fullact {

namespace {
// Within this of the target altitude the climb is over (the position loop takes over from there).
constexpr float kArrivalTolerance = 0.05f;  // [m]
}  // namespace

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
  if (!isFinite(position) || !std::isfinite(yaw)) {
    return Result::failure("takeoff refused: position or heading unknown");
  }
  target_ = Vec3(position.x(), position.y(), position.z() - params_.altitude);
  yaw_ = yaw;
  time_ = 0.f;
  active_ = true;
  done_ = false;
  return Result::success();
}

TrajectorySetpoint Takeoff::update(float dt, const Vec3& position) {
  TrajectorySetpoint sp;
  sp.yaw = yaw_;
  if (done_ || (std::isfinite(position.z()) && position.z() <= target_.z() + kArrivalTolerance)) {
    done_ = true;
    sp.position = target_;
    return sp;
  }
  time_ += dt;
  sp.position = Vec3(target_.x(), target_.y(), kNaN);
  const float ramp = params_.ramp_time > 0.f ? clampf(time_ / params_.ramp_time, 0.f, 1.f) : 1.f;
  const float v0 = params_.ramp_start_speed;
  sp.velocity = Vec3(kNaN, kNaN, v0 + (-params_.speed - v0) * ramp);
  return sp;
}

}  // namespace fullact
