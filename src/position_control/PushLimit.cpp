#include "fullact/position_control/PushLimit.hpp"

namespace fullact {

void PushLimit::reset() {
  stuck_time_ = 0.f;
  limit_ = kFree;
  blocked_ = false;
}

float PushLimit::update(float dt, const Vec2& position, const Vec2& velocity_sp,
                        const Vec2& velocity, float demand, float capacity) {
  const float commanded = velocity_sp.allFinite() ? velocity_sp.norm() : 0.f;
  if (!(commanded > kCommandedSpeed) || !std::isfinite(capacity) || !velocity.allFinite() ||
      !position.allFinite() || !(dt > 0.f)) {
    reset();  // not asked to move, or a strategy without a bound: nothing to hold back
    return limit_;
  }
  // Progress is motion along the commanded velocity; bouncing back off the obstacle is none.
  const float progress = velocity.dot(velocity_sp) / commanded;
  if (active()) {
    const float back = -(position - held_at_).dot(velocity_sp) / commanded;
    if (progress > kStillSpeed) {
      limit_ = kFree;  // moving again: the obstacle is gone
      stuck_time_ = 0.f;
    } else if (back > kDriftDistance) {
      // Carried away once the push eased: a wind, not an obstacle, was holding it.
      limit_ = kFree;
      stuck_time_ = 0.f;
      blocked_ = true;
    }
  } else if (!blocked_) {
    const bool held = velocity.norm() < kStillSpeed && demand > capacity;
    stuck_time_ = held ? stuck_time_ + dt : 0.f;
    if (stuck_time_ >= kStuckTime) {
      limit_ = demand;
      held_at_ = position;
    }
  }
  if (active()) {
    // Come down to the capacity (which may change with the demand's direction) without a step.
    limit_ = std::fmax(std::fmin(limit_, demand) - kRate * dt, std::fmax(capacity, 0.f));
  }
  return limit_;
}

}  // namespace fullact
