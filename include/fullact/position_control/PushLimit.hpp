// Bounded push: a vehicle pressed against an obstacle makes no progress, so the position loop's
// integrator keeps raising its horizontal demand; with nothing to stop it, an attitude strategy
// that tilts for what its lateral thrust cannot give (minimum-tilt, the guarded prescribed ones)
// leans further and further into the obstacle until the contact flips it. While the vehicle is held
// still against a commanded velocity with a demand beyond what its strategy gives at its own
// attitude, the horizontal thrust is brought down to that capacity, and freed as soon as it moves
// again (docs/control.md, "Bounded push").
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

class PushLimit {
 public:
  // One position-loop step of dt [s]. position, velocity_sp, velocity: horizontal position [m],
  // velocity setpoint and estimate [m/s]; demand: the horizontal thrust asked for (normalized);
  // capacity: what the strategy gives without tilting further (infinity: no bound). Returns the
  // horizontal thrust limit now in force (infinity when free).
  float update(float dt, const Vec2& position, const Vec2& velocity_sp, const Vec2& velocity,
               float demand, float capacity);

  bool active() const { return limit_ < kFree; }
  float limit() const { return limit_; }
  void reset();

  // Held: slower than kStillSpeed while more than kCommandedSpeed is commanded, for kStuckTime,
  // with the demand beyond the capacity; freed once it moves along the commanded velocity at
  // kStillSpeed or nothing is commanded. Standing still against a push looks the same whether a
  // wall or a wind holds the vehicle; easing the push tells them apart: an obstacle keeps it where
  // it is (it springs back a little), a wind carries it off. Carried more than kDriftDistance back
  // from where it was held, it is freed, and not held back again before it has come back to its
  // setpoint (nothing commanded).
  static constexpr float kStillSpeed = 0.2f;      // [m/s]
  static constexpr float kCommandedSpeed = 0.5f;  // [m/s]
  static constexpr float kDriftDistance = 0.15f;  // [m]
  static constexpr float kStuckTime = 1.0f;       // [s]
  // The limit comes down from the demand to the capacity at this rate (no thrust step).
  static constexpr float kRate = 0.5f;  // [normalized thrust / s]

 private:
  static constexpr float kFree = std::numeric_limits<float>::infinity();
  float stuck_time_{0.f};
  float limit_{kFree};
  bool blocked_{false};     // a wind was taken for an obstacle: not again before the next setpoint
  Vec2 held_at_{0.f, 0.f};  // [m] where the vehicle stood when it was held
};

}  // namespace fullact
