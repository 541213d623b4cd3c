#include "fullact/flight_tasks/FlightTaskAuto.hpp"

namespace fullact {

namespace {
const PositionSetpointTriplet kNoTriplet{};
}  // namespace

Result FlightTaskAuto::setParams(const AutoTaskParams& params) {
  Result r = params.validate();
  if (r) {
    yaw_rate_max_ = params.yaw_rate_max;
    land_speed_ = params.land_speed;
    land_alt1_ = params.land_alt1;
    land_alt2_ = params.land_alt2;
    r = trajectory_.setParams(params.trajectory);
  }
  return r ? takeoff_.setParams(params.takeoff) : r;
}

AutoTaskParams FlightTaskAuto::params() const {
  AutoTaskParams p;
  p.trajectory = trajectory_.params();
  p.yaw_rate_max = yaw_rate_max_;
  p.land_speed = land_speed_;
  p.land_alt1 = land_alt1_;
  p.land_alt2 = land_alt2_;
  p.takeoff = takeoff_.params();
  return p;
}

void FlightTaskAuto::activate(const FlightTaskState& state) {
  trajectory_.reset(state.position, state.velocity, Vec3::Zero());
  target_seen_ = false;
  yaw_sp_ = state.yaw;
}

float FlightTaskAuto::landSpeed(float height) const {
  const float fast = trajectory_.params().v_down;
  const float slow = land_speed_;
  if (!std::isfinite(height) || height <= land_alt2_) {
    return slow;
  }
  if (height >= land_alt1_) {
    return fast;
  }
  const float span = land_alt1_ - land_alt2_;
  return slow + (fast - slow) * (height - land_alt2_) / span;
}

void FlightTaskAuto::startTarget(const PositionSetpoint& cur, const FlightTaskState& state) {
  descending_ = false;
  yaw_target_ = cur.yaw;
  if (cur.type == SetpointType::Takeoff) {
    const float yaw = std::isfinite(cur.yaw) ? cur.yaw : state.yaw;
    const float height = fmaxOf(state.position.z() - cur.position.z(), 0.f);
    if (!takeoff_.start(state.position, yaw, std::isfinite(height) ? height : 0.f)) {
      takeoff_.reset();  // (the position is finite in flight; nothing to climb from otherwise)
    }
    return;
  }
  const bool has_point = std::isfinite(cur.position.x()) && std::isfinite(cur.position.y()) &&
                         (cur.type == SetpointType::Land || std::isfinite(cur.position.z()));
  target_ = has_point && cur.valid ? cur.position : trajectory_.stopPoint();
}

void FlightTaskAuto::turnYaw(float dt, TrajectorySetpoint& sp) {
  float rate = 0.f;
  if (std::isfinite(yaw_target_) && dt > 0.f) {
    const float max_step = yaw_rate_max_ * dt;
    const float step = clampf(wrapPi(yaw_target_ - yaw_sp_), -max_step, max_step);
    yaw_sp_ = wrapPi(yaw_sp_ + step);
    rate = step / dt;
  }
  sp.yaw = yaw_sp_;
  sp.yawspeed = rate;
}

TrajectorySetpoint FlightTaskAuto::update(float dt, const FlightTaskState& state) {
  TrajectorySetpoint sp;
  const PositionSetpointTriplet& triplet = triplet_ != nullptr ? *triplet_ : kNoTriplet;
  if (!target_seen_ || triplet.id != target_id_) {
    target_id_ = triplet.id;
    target_seen_ = true;
    startTarget(triplet.current, state);
  }
  const PositionSetpoint& cur = triplet.current;
  const SetpointType type = cur.valid ? cur.type : SetpointType::Loiter;
  if (type == SetpointType::Takeoff && takeoff_.active()) {
    sp = takeoff_.update(dt, state.position);
    // The trajectory follows the vehicle, so whatever comes next starts from where it is.
    trajectory_.reset(state.position, state.velocity, Vec3::Zero());
    yaw_sp_ = sp.yaw;
    return sp;
  }
  if (type == SetpointType::Land) {
    const Vec3 approach(target_.x(), target_.y(), trajectory_.state().x.z());
    const Motion3D& m = trajectory_.update(dt, approach, nanVec3(), 0.f);
    descending_ = descending_ || trajectory_.atRest(approach);
    sp.position = Vec3(m.x.x(), m.x.y(), descending_ ? kNaN : m.x.z());
    sp.velocity = Vec3(m.v.x(), m.v.y(),
                       descending_ ? landSpeed(cur.position.z() - state.position.z()) : m.v.z());
    sp.acceleration = Vec3(m.a.x(), m.a.y(), descending_ ? kNaN : m.a.z());
    if (descending_) {
      trajectory_.reset(Vec3(m.x.x(), m.x.y(), state.position.z()),
                        Vec3(m.v.x(), m.v.y(), state.velocity.z()), Vec3(m.a.x(), m.a.y(), 0.f));
    }
  } else {
    const bool through = type == SetpointType::Position && triplet.next.valid;
    const float radius = std::isfinite(cur.acceptance_radius) ? cur.acceptance_radius : 0.f;
    const Motion3D& m =
        trajectory_.update(dt, target_, through ? triplet.next.position : nanVec3(), radius);
    sp.position = m.x;
    sp.velocity = m.v;
    sp.acceleration = m.a;
  }
  turnYaw(dt, sp);
  return sp;
}

}  // namespace fullact
