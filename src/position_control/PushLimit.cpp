#include "fullact/position_control/PushLimit.hpp"

namespace fullact {

void PushLimit::reset() {
  stuck_time_ = 0.f;
  limit_ = kFree;
  blocked_ = false;
}

bool PushLimit::needsCapacity(float dt, const Input& in) {
  return in.velocity_sp.allFinite() &&
         in.velocity_sp.squaredNorm() > kCommandedSpeed * kCommandedSpeed &&
         in.velocity.allFinite() && in.position.allFinite() && dt > 0.f;
}

float PushLimit::update(float dt, const Input& in) {
  if (!needsCapacity(dt, in) || !std::isfinite(in.capacity)) {
    reset();  // not asked to move, or a strategy without a bound: nothing to hold back
    return limit_;
  }
  const Vec2 direction = in.velocity_sp.normalized();
  if (active()) {
    if (in.velocity.dot(direction) > kStillSpeed) {
      limit_ = kFree;  // moving on along the command (moving back off the obstacle is not that)
      stuck_time_ = 0.f;
    } else if (-(in.position - held_at_).dot(direction) > kDriftDistance) {
      // Carried away once the push eased: a wind, not an obstacle, was holding it.
      limit_ = kFree;
      stuck_time_ = 0.f;
      blocked_ = true;
    }
  } else if (!blocked_ && in.demand > in.capacity) {
    const float a_sp = in.acceleration_sp.allFinite() ? in.acceleration_sp.norm() : 0.f;
    const bool impact = a_sp > 0.f && in.acceleration.allFinite() &&
                        in.acceleration.dot(in.acceleration_sp) / a_sp < -kImpactAccel;
    stuck_time_ = in.velocity.norm() < kStillSpeed ? stuck_time_ + dt : 0.f;
    if (impact || stuck_time_ >= kStuckTime) {
      limit_ = in.demand;
      held_at_ = in.position;
    }
  } else {
    stuck_time_ = 0.f;
  }
  if (active()) {
    // Come down to the capacity (which may change with the demand's direction) without a step.
    limit_ = fmaxOf(fminOf(limit_, in.demand) - kRate * dt, fmaxOf(in.capacity, 0.f));
  }
  return limit_;
}

}  // namespace fullact
