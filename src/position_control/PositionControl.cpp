#include "fullact/position_control/PositionControl.hpp"

namespace fullact {

namespace {

// PX4 semantics: a NaN setpoint takes the addition; a finite one adds a finite addition only.
void addIfNotNan(float& setpoint, float addition) {
  if (std::isfinite(setpoint) && std::isfinite(addition)) {
    setpoint += addition;
  } else if (!std::isfinite(setpoint)) {
    setpoint = addition;
  }
}
void addIfNotNan(Vec3& setpoint, const Vec3& addition) {
  for (int i = 0; i < 3; ++i) {
    addIfNotNan(setpoint(i), addition(i));
  }
}
void setZeroIfNan(Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v(i))) {
      v(i) = 0.f;
    }
  }
}

}  // namespace

namespace control_math {

void limitTilt(Vec3& body_unit, const Vec3& world_unit, float max_angle) {
  const float dot = clampf(body_unit.dot(world_unit), -1.f, 1.f);
  const float angle = std::acos(dot);
  if (angle <= max_angle) {
    return;
  }
  Vec3 rejection = body_unit - dot * world_unit;
  if (rejection.squaredNorm() < 1e-12f) {
    // Exactly opposite (or aligned): any perpendicular direction works; pick one deterministically.
    rejection = world_unit.unitOrthogonal();
  }
  body_unit = std::cos(max_angle) * world_unit + std::sin(max_angle) * rejection.normalized();
}

Vec2 constrainXY(const Vec2& v0, const Vec2& v1, float max) {
  const Vec2 sum = v0 + v1;
  if (sum.norm() <= max) {
    return sum;
  }
  const float n0 = v0.norm();
  if (n0 >= max) {
    return n0 > 1e-9f ? Vec2(v0 * (max / n0)) : Vec2::Zero();
  }
  // |v0 + s v1| = max, positive root of a s^2 + b s + c = 0 with c < 0, so the root is in (0, 1).
  const float a = v1.squaredNorm();
  if (a < 1e-12f) {
    return v0;
  }
  const float b = 2.f * v0.dot(v1);
  const float c = v0.squaredNorm() - max * max;
  const float s = (-b + std::sqrt(b * b - 4.f * a * c)) / (2.f * a);
  return v0 + clampf(s, 0.f, 1.f) * v1;
}

}  // namespace control_math

Result PositionControlParams::validate() const {
  if (!nonNegativeFinite(pos_p)) {
    return Result::failure("MPC_XY_P, MPC_Z_P: position gains must be finite and >= 0");
  }
  if (!nonNegativeFinite(vel_p) || !nonNegativeFinite(vel_i) || !nonNegativeFinite(vel_d)) {
    return Result::failure("MPC_*_VEL_*_ACC: velocity gains must be finite and >= 0");
  }
  if (!(vel_p.x() > 0.f) || !(vel_p.y() > 0.f)) {
    // The tracking anti-windup gain is 2 / P_xy.
    return Result::failure("MPC_XY_VEL_P_ACC: horizontal velocity P gain must be > 0");
  }
  if (!(vel_max_xy > 0.f) || !(vel_max_up > 0.f) || !(vel_max_down > 0.f) ||
      !std::isfinite(vel_max_xy) || !std::isfinite(vel_max_up) || !std::isfinite(vel_max_down)) {
    return Result::failure("MPC_XY_VEL_MAX, MPC_Z_VEL_MAX_UP/DN: velocity limits must be > 0");
  }
  if (!(thr_min >= 0.f) || !(thr_max <= 1.f) || !(thr_min < thr_max)) {
    return Result::failure("MPC_THR_MIN, MPC_THR_MAX: thrust limits need 0 <= min < max <= 1");
  }
  if (!(hover_thrust > thr_min) || !(hover_thrust < thr_max)) {
    return Result::failure(
        "MPC_THR_HOVER: hover thrust must lie strictly between MPC_THR_MIN and "
        "MPC_THR_MAX");
  }
  if (!(thr_xy_margin >= 0.f) || !(thr_xy_margin < 1.f)) {
    return Result::failure("MPC_THR_XY_MARG: horizontal thrust margin must be in [0, 1)");
  }
  if (!(tilt_max > 0.f) || !(tilt_max <= kPi / 2.f)) {
    return Result::failure("MPC_TILTMAX_AIR: tilt limit must be in (0, 90] deg");
  }
  return Result::success();
}

Result PositionControl::setParams(const PositionControlParams& params) {
  const Result r = params.validate();
  if (!r) {
    return r;
  }
  // Keep the vertical thrust continuous: thr_z = acc_z h / g - h must not change when h does, so
  // the vertical integrator (part of acc_z) takes the difference.
  const float h_old = params_.hover_thrust;
  const float h_new = params.hover_thrust;
  if (h_new != h_old) {
    const float acc_z = std::isfinite(acc_sp_.z()) ? acc_sp_.z() : 0.f;
    vel_int_.z() += (h_new - h_old) / h_new * (kGravity - acc_z);
    vel_int_.z() = clampf(vel_int_.z(), -kGravity, kGravity);
  }
  params_ = params;
  tan_tilt_max_ = std::tan(params_.tilt_max);
  return Result::success();
}

Result PositionControl::setPositionGains(const Vec3& p) {
  PositionControlParams n = params_;
  n.pos_p = p;
  return setParams(n);
}

Result PositionControl::setVelocityGains(const Vec3& p, const Vec3& i, const Vec3& d) {
  PositionControlParams n = params_;
  n.vel_p = p;
  n.vel_i = i;
  n.vel_d = d;
  return setParams(n);
}

Result PositionControl::setVelocityLimits(float horizontal, float up, float down) {
  PositionControlParams n = params_;
  n.vel_max_xy = horizontal;
  n.vel_max_up = up;
  n.vel_max_down = down;
  return setParams(n);
}

Result PositionControl::setThrustLimits(float min, float max) {
  PositionControlParams n = params_;
  n.thr_min = min;
  n.thr_max = max;
  return setParams(n);
}

Result PositionControl::setHorizontalThrustMargin(float margin) {
  PositionControlParams n = params_;
  n.thr_xy_margin = margin;
  return setParams(n);
}

Result PositionControl::setTiltLimit(float tilt) {
  PositionControlParams n = params_;
  n.tilt_max = tilt;
  return setParams(n);
}

Result PositionControl::setHoverThrust(float hover_thrust) {
  PositionControlParams n = params_;
  n.hover_thrust = hover_thrust;
  return setParams(n);
}

void PositionControl::setInputSetpoint(const TrajectorySetpoint& setpoint) {
  pos_sp_ = setpoint.position;
  vel_sp_ = setpoint.velocity;
  acc_sp_ = setpoint.acceleration;
  yaw_sp_ = setpoint.yaw;
  yawspeed_sp_ = setpoint.yawspeed;
}

bool PositionControl::inputValid() const {
  // (Each value's finiteness taken once.)
  bool p[3];
  bool v[3];
  bool a[3];
  for (int i = 0; i < 3; ++i) {
    p[i] = std::isfinite(pos_sp_(i));
    v[i] = std::isfinite(vel_sp_(i));
    a[i] = std::isfinite(acc_sp_(i));
  }
  bool valid = p[0] == p[1] && v[0] == v[1] && a[0] == a[1];
  for (int i = 0; i < 3 && valid; ++i) {
    valid = (p[i] || v[i] || a[i]) && (!p[i] || std::isfinite(states_.position(i)));
    // A controlled position also runs the velocity PID, which needs velocity and its derivative.
    if (valid && (p[i] || v[i])) {
      valid = std::isfinite(states_.velocity(i)) && std::isfinite(states_.acceleration(i));
    }
  }
  return valid;
}

bool PositionControl::update(float dt, const CapacitySource* capacity) {
  if (!(dt > 0.f) || !std::isfinite(dt) || !inputValid()) {
    return false;
  }
  const Vec3 thr_prev = thr_sp_;
  const Vec3 int_prev = vel_int_;
  positionControl();
  velocityControl(dt, capacity);
  yawspeed_sp_ = std::isfinite(yawspeed_sp_) ? yawspeed_sp_ : 0.f;
  yaw_sp_ = std::isfinite(yaw_sp_) ? yaw_sp_ : states_.yaw;
  if (!acc_sp_.allFinite() || !thr_sp_.allFinite() || !vel_int_.allFinite()) {
    thr_sp_ = thr_prev;
    vel_int_ = int_prev;
    return false;
  }
  return true;
}

void PositionControl::positionControl() {
  // P on position; a NaN position setpoint gives NaN here and leaves the feed-forward velocity
  // alone.
  Vec3 vel_sp_position = (pos_sp_ - states_.position).cwiseProduct(params_.pos_p);
  addIfNotNan(vel_sp_, vel_sp_position);
  setZeroIfNan(vel_sp_position);
  // The part of the velocity that corrects the position error has priority over the feed-forward.
  const Vec2 xy = control_math::constrainXY(
      vel_sp_position.head<2>(), (vel_sp_ - vel_sp_position).head<2>(), params_.vel_max_xy);
  vel_sp_.x() = xy.x();
  vel_sp_.y() = xy.y();
  vel_sp_.z() = clampf(vel_sp_.z(), -params_.vel_max_up, params_.vel_max_down);  // NaN stays NaN
}

void PositionControl::velocityControl(float dt, const CapacitySource* capacity) {
  Vec3 vel_error = vel_sp_ - states_.velocity;
  const Vec3 acc_sp_velocity = vel_error.cwiseProduct(params_.vel_p) + vel_int_ -
                               states_.acceleration.cwiseProduct(params_.vel_d);
  addIfNotNan(acc_sp_, acc_sp_velocity);

  accelerationControl();

  // Vertical anti-windup: freeze the integrator while the collective is at a limit and the error
  // pushes further into it.
  if ((thr_sp_.z() >= -params_.thr_min && vel_error.z() >= 0.f) ||
      (thr_sp_.z() <= -params_.thr_max && vel_error.z() <= 0.f)) {
    vel_error.z() = 0.f;
  }

  // Vertical thrust has priority, but a horizontal margin is kept.
  const Vec2 thr_xy = thr_sp_.head<2>();
  const float thr_xy_norm = thr_xy.norm();
  const float thr_max_sq = params_.thr_max * params_.thr_max;
  const float xy_reserved = fminOf(thr_xy_norm, params_.thr_xy_margin);
  const float thr_z_max = std::sqrt(fmaxOf(thr_max_sq - xy_reserved * xy_reserved, 0.f));
  thr_sp_.z() = fmaxOf(thr_sp_.z(), -thr_z_max);
  const float thr_xy_max_sq = thr_max_sq - thr_sp_.z() * thr_sp_.z();
  float thr_xy_max = thr_xy_max_sq > 0.f ? std::sqrt(thr_xy_max_sq) : 0.f;
  // Cutting the vertical part could lean the vector past the tilt limit (PX4 lets that happen);
  // FullAct keeps the limit on the final vector too, since the strategies take its direction.
  if (params_.tilt_max < kPi / 2.f - 1e-3f) {
    thr_xy_max = fminOf(thr_xy_max, -thr_sp_.z() * tan_tilt_max_);
  }
  // Bounded push: held still against an obstacle, no more than the strategy gives without tilting.
  PushLimit::Input push;
  push.position = states_.position.head<2>();
  push.velocity = states_.velocity.head<2>();
  push.velocity_sp = vel_sp_.head<2>();
  push.acceleration = states_.acceleration.head<2>();
  push.acceleration_sp = acc_sp_.head<2>();
  push.demand = fminOf(thr_xy_norm, thr_xy_max);
  push.capacity = capacity != nullptr && PushLimit::needsCapacity(dt, push)
                      ? capacity->horizontalCapacity()
                      : capacity_;
  const float push_max = push_.update(dt, push);
  thr_xy_max = fminOf(thr_xy_max, push_max);
  if (thr_xy_norm > thr_xy_max) {
    const Vec2 limited = thr_xy * (thr_xy_max / thr_xy_norm);
    thr_sp_.x() = limited.x();
    thr_sp_.y() = limited.y();
  }

  // Tracking anti-windup (Rundqwist 1990) on the horizontal integrator: feed back the part of the
  // acceleration demand that the saturated thrust does not produce.
  Vec2 thr_produced_xy = thr_sp_.head<2>();
  if (isFinite(thr_xy_produced_) &&
      thr_xy_produced_.squaredNorm() < thr_produced_xy.squaredNorm()) {
    thr_produced_xy = thr_xy_produced_;  // cut further downstream (lateral limit, allocation)
  }
  const Vec2 acc_produced_xy = thr_produced_xy * (kGravity / params_.hover_thrust);
  const Vec2 acc_sp_xy = acc_sp_.head<2>();
  const Vec2 acc_limited_xy =
      (acc_sp_xy.squaredNorm() > acc_produced_xy.squaredNorm()) ? acc_produced_xy : acc_sp_xy;
  const float arw_gain = 2.f / params_.vel_p.x();
  vel_error.x() -= arw_gain * (acc_sp_xy.x() - acc_limited_xy.x());
  vel_error.y() -= arw_gain * (acc_sp_xy.y() - acc_limited_xy.y());

  setZeroIfNan(vel_error);  // axes without a velocity setpoint do not integrate
  vel_int_ += vel_error.cwiseProduct(params_.vel_i) * dt;
  vel_int_.z() = clampf(vel_int_.z(), -kGravity, kGravity);
}

void PositionControl::accelerationControl() {
  // Planned thrust direction from the acceleration demand plus gravity, limited in tilt.
  const float z_specific_force = -kGravity + acc_sp_.z();
  // A demand to fall faster than gravity would point the thrust downward, which rotors cannot do:
  // keep the direction in the upper half (PX4 with coupled acceleration could tilt arbitrarily
  // here).
  Vec3 body_z(-acc_sp_.x(), -acc_sp_.y(), fmaxOf(-z_specific_force, 0.f));
  const float n = body_z.norm();
  body_z = (n > 1e-6f) ? Vec3(body_z / n) : Vec3(0.f, 0.f, 1.f);
  control_math::limitTilt(body_z, Vec3(0.f, 0.f, 1.f), params_.tilt_max);
  // Hover thrust produces one g; the vertical demand is met along the planned direction, with at
  // least the minimum collective thrust.
  const float thrust_ned_z = acc_sp_.z() * (params_.hover_thrust / kGravity) - params_.hover_thrust;
  const float cos_ned_body = body_z.z();
  const float collective = fminOf(thrust_ned_z / cos_ned_body, -params_.thr_min);
  thr_sp_ = body_z * collective;
}

TrajectorySetpoint failsafeSetpoint(const Vec3& velocity_estimate, float yaw) {
  TrajectorySetpoint fs;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(velocity_estimate(i))) {
      fs.velocity(i) = 0.f;
    } else {
      fs.acceleration(i) = 0.f;
    }
  }
  if (fs.velocity.head<2>().hasNaN()) {
    fs.velocity.x() = kNaN;
    fs.velocity.y() = kNaN;
    fs.acceleration.x() = 0.f;
    fs.acceleration.y() = 0.f;
  }
  fs.yaw = yaw;
  return fs;
}

}  // namespace fullact
