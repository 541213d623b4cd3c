#include "fullact/flight_tasks/FlightTask.hpp"

namespace fullact {

namespace {
bool unitInterval(float v) { return v >= 0.f && v <= 1.f; }
}  // namespace

Result ManualTaskParams::validate() const {
  if (!positiveFinite(vel_manual) || !positiveFinite(vel_up) || !positiveFinite(vel_down)) {
    return Result::failure("MPC_VEL_MANUAL, MPC_Z_VEL_MAX_UP/DN: manual speeds must be > 0");
  }
  if (!positiveFinite(acc_hor_max) || !positiveFinite(acc_up) || !positiveFinite(acc_down) ||
      !positiveFinite(jerk_max)) {
    return Result::failure(
        "MPC_ACC_HOR_MAX, MPC_ACC_UP_MAX/DOWN_MAX, MPC_JERK_MAX: limits must be > 0");
  }
  if (!(hold_dz >= 0.f) || !(hold_dz < 1.f)) {
    return Result::failure("MPC_HOLD_DZ: stick dead zone must be in [0, 1)");
  }
  if (!unitInterval(xy_expo) || !unitInterval(z_expo) || !unitInterval(yaw_expo)) {
    return Result::failure("MPC_XY_MAN_EXPO, MPC_Z_MAN_EXPO, MPC_YAW_EXPO: must be in [0, 1]");
  }
  if (!(yaw_rate_max >= 0.f) || !std::isfinite(yaw_rate_max)) {
    return Result::failure("MPC_MAN_Y_MAX: manual yaw rate must be >= 0");
  }
  if (!(tilt_max > 0.f) || !(tilt_max < kPi / 2.f)) {
    return Result::failure("MPC_MAN_TILT_MAX: manual tilt must be in (0, 90) deg");
  }
  if (!(thr_min >= 0.f) || !(thr_min < hover_thrust) || !(hover_thrust < thr_max) ||
      !(thr_max <= 1.f)) {
    return Result::failure(
        "MPC_MANTHR_MIN: manual thrust needs MPC_MANTHR_MIN < MPC_THR_HOVER < MPC_THR_MAX");
  }
  return Result::success();
}

Result AutoTaskParams::validate() const {
  const Result t = trajectory.validate();
  if (!t) {
    return t;
  }
  if (!positiveFinite(yaw_rate_max)) {
    return Result::failure("MPC_YAWRAUTO_MAX: auto yaw rate must be > 0");
  }
  if (!positiveFinite(land_speed)) {
    return Result::failure("MPC_LAND_SPEED: landing speed must be > 0");
  }
  if (!(land_alt2 >= 0.f) || !(land_alt1 >= land_alt2) || !std::isfinite(land_alt1)) {
    return Result::failure(
        "MPC_LAND_ALT1, MPC_LAND_ALT2: need MPC_LAND_ALT1 >= MPC_LAND_ALT2 >= 0");
  }
  return takeoff.validate();
}

Result FlightTasksParams::validate() const {
  const Result r = manual.validate();
  return r ? autos.validate() : r;
}

float stickExpo(float stick, float expo, float deadzone) {
  if (!std::isfinite(stick)) {
    return 0.f;
  }
  const float s = clampf(stick, -1.f, 1.f);
  const float magnitude = std::fabs(s);
  if (magnitude <= deadzone) {
    return 0.f;
  }
  const float x = std::copysign((magnitude - deadzone) / (1.f - deadzone), s);
  return (1.f - expo) * x + expo * x * x * x;
}

void StickYaw::update(float dt, float stick, const ManualTaskParams& p, TrajectorySetpoint& sp) {
  const float rate = stickExpo(stick, p.yaw_expo, p.hold_dz) * p.yaw_rate_max;
  yaw_ = wrapPi(yaw_ + rate * dt);
  sp.yaw = yaw_;
  sp.yawspeed = rate;
}

void StickAltitude::reset(float z, float vz) {
  smoothing_.reset(Motion1D{z, std::isfinite(vz) ? vz : 0.f, 0.f});
}

void StickAltitude::update(float dt, float throttle, float z, const ManualTaskParams& p,
                           TrajectorySetpoint& sp) {
  const float t = stickExpo(throttle, p.z_expo, p.hold_dz);
  const float vz_target = t > 0.f ? -t * p.vel_up : -t * p.vel_down;  // throttle up: climb
  const bool centred = t == 0.f;
  if (!centred) {
    // The trajectory starts from the vehicle, so braking after the stick is released starts there.
    Motion1D m = smoothing_.state();
    m.x = z;
    smoothing_.reset(m);
  }
  const bool up = vz_target < 0.f || (centred && smoothing_.state().v < 0.f);
  (void)smoothing_.setLimits(up ? p.acc_up : p.acc_down, p.jerk_max);  // validated as a set
  const Motion1D& s = smoothing_.update(dt, vz_target);
  sp.position.z() = centred ? s.x : kNaN;
  sp.velocity.z() = s.v;
  sp.acceleration.z() = s.a;
}

Vec2 stickAcceleration(const ManualControlSetpoint& sticks, float yaw, float tilt_max) {
  Vec2 s(std::isfinite(sticks.pitch) ? sticks.pitch : 0.f,
         std::isfinite(sticks.roll) ? sticks.roll : 0.f);
  if (s.norm() > 1.f) {
    s.normalize();
  }
  const float c = std::cos(yaw);
  const float n = std::sin(yaw);
  const Vec2 ned(c * s.x() - n * s.y(), n * s.x() + c * s.y());
  return ned * (kGravity * std::tan(tilt_max));
}

}  // namespace fullact
