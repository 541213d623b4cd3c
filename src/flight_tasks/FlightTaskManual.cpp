#include "fullact/flight_tasks/FlightTaskManual.hpp"

namespace fullact {

namespace {
Vec3 horizontal(const Vec3& v) { return Vec3(v.x(), v.y(), 0.f); }
}  // namespace

Result FlightTaskManualBase::setParams(const ManualTaskParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

void FlightTaskManualPosition::activate(const FlightTaskState& state) {
  xy_.x = horizontal(state.position);
  xy_.v = horizontal(state.velocity);
  xy_.a.setZero();
  altitude_.reset(state.position.z(), state.velocity.z());
  yaw_.reset(state.yaw);
}

TrajectorySetpoint FlightTaskManualPosition::update(float dt, const FlightTaskState& state) {
  TrajectorySetpoint sp;
  Vec2 stick(stickExpo(sticks_.pitch, params_.xy_expo, params_.hold_dz),
             stickExpo(sticks_.roll, params_.xy_expo, params_.hold_dz));
  if (stick.norm() > 1.f) {
    stick.normalize();
  }
  const bool centred = stick.isZero();
  const float c = std::cos(state.yaw);
  const float s = std::sin(state.yaw);
  const Vec3 v_target =
      Vec3(c * stick.x() - s * stick.y(), s * stick.x() + c * stick.y(), 0.f) * params_.vel_manual;
  if (!centred) {
    xy_.x = horizontal(state.position);  // braking, when it comes, starts from the vehicle
  }
  xy_ = trackVelocity(xy_, v_target, params_.acc_hor_max, params_.acc_hor_max, params_.jerk_max,
                      params_.jerk_max, dt);
  if (centred) {
    sp.position.x() = xy_.x.x();
    sp.position.y() = xy_.x.y();
  }
  sp.velocity.x() = xy_.v.x();
  sp.velocity.y() = xy_.v.y();
  sp.acceleration.x() = xy_.a.x();
  sp.acceleration.y() = xy_.a.y();
  altitude_.update(dt, sticks_.throttle, state.position.z(), params_, sp);
  yaw_.update(dt, sticks_.yaw, params_, sp);
  return sp;
}

void FlightTaskManualAltitude::activate(const FlightTaskState& state) {
  altitude_.reset(state.position.z(), state.velocity.z());
  yaw_.reset(state.yaw);
}

TrajectorySetpoint FlightTaskManualAltitude::update(float dt, const FlightTaskState& state) {
  TrajectorySetpoint sp;
  const Vec2 acc = stickAcceleration(sticks_, state.yaw, params_.tilt_max);
  sp.acceleration.x() = acc.x();
  sp.acceleration.y() = acc.y();
  altitude_.update(dt, sticks_.throttle, state.position.z(), params_, sp);
  yaw_.update(dt, sticks_.yaw, params_, sp);
  return sp;
}

void FlightTaskManualStabilized::activate(const FlightTaskState& state) { yaw_.reset(state.yaw); }

float FlightTaskManualStabilized::thrustOfThrottle(float throttle, const ManualTaskParams& p) {
  const float s = std::isfinite(throttle) ? clampf(throttle, -1.f, 1.f) : -1.f;
  return s < 0.f ? p.thr_min + (p.hover_thrust - p.thr_min) * (1.f + s)
                 : p.hover_thrust + (p.thr_max - p.hover_thrust) * s;
}

TrajectorySetpoint FlightTaskManualStabilized::update(float dt, const FlightTaskState& state) {
  TrajectorySetpoint sp;
  const Vec2 acc = stickAcceleration(sticks_, state.yaw, params_.tilt_max);
  // The acceleration whose hover-scaled thrust is the stick's: thrust = h (1 - a_z / g).
  const float thrust = thrustOfThrottle(sticks_.throttle, params_);
  sp.acceleration = Vec3(acc.x(), acc.y(), kGravity * (1.f - thrust / params_.hover_thrust));
  yaw_.update(dt, sticks_.yaw, params_, sp);
  return sp;
}

}  // namespace fullact
