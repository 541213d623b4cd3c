// Bounded push: a vehicle pressed against an obstacle makes no progress, so the position loop keeps
// raising its horizontal demand; an attitude strategy that tilts for what its lateral thrust cannot
// give (minimum-tilt, the guarded prescribed ones) then leans into the obstacle until the contact's
// moment exceeds the attitude authority and the vehicle turns over. While the vehicle is held
// against a commanded velocity with a demand beyond what its strategy gives at its own attitude,
// the horizontal thrust is brought down to that capacity, and freed as soon as it moves on again
// (docs/control.md, "Bounded push").
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

class PushLimit {
 public:
  // Horizontal quantities of one position-loop step, NED.
  struct Input {
    Vec2 position{0.f, 0.f};         // [m]
    Vec2 velocity{0.f, 0.f};         // [m/s] estimate
    Vec2 velocity_sp{kNaN, kNaN};    // [m/s] the loop's velocity setpoint
    Vec2 acceleration{0.f, 0.f};     // [m/s^2] estimate (filtered derivative of the velocity)
    Vec2 acceleration_sp{0.f, 0.f};  // [m/s^2] the loop's acceleration demand
    float demand{0.f};               // horizontal thrust asked for (normalized)
    float capacity{0.f};  // what the strategy gives without tilting further (infinity: no bound)
  };

  // One step of dt [s]; returns the horizontal thrust limit now in force (infinity when free).
  float update(float dt, const Input& in);

  // Whether update() reads in.capacity: only while a horizontal speed is commanded (it resets
  // otherwise, whatever the capacity), so a caller can leave out an expensive one.
  static bool needsCapacity(float dt, const Input& in);

  bool active() const { return limit_ < kFree; }
  float limit() const { return limit_; }
  void reset();

  // Held: either stopped short against the demanded acceleration (an impact: decelerating harder
  // than kImpactAccel, which no wind does to a multirotor), or slower than kStillSpeed for
  // kStuckTime, while more than kCommandedSpeed is commanded and the demand is beyond the capacity.
  // Freed once it moves along the commanded velocity at kStillSpeed, or nothing is commanded.
  // Standing still against a push looks the same whether a wall or a wind holds the vehicle; easing
  // the push tells them apart: an obstacle keeps it where it is (it springs back a little), a wind
  // carries it off. Carried more than kDriftDistance back from where it was held, it is freed and
  // not held back again before it has come back to its setpoint (nothing commanded).
  static constexpr float kStillSpeed = 0.2f;      // [m/s]
  static constexpr float kCommandedSpeed = 0.5f;  // [m/s]
  static constexpr float kImpactAccel = 5.f;      // [m/s^2]
  static constexpr float kDriftDistance = 0.15f;  // [m]
  static constexpr float kStuckTime = 1.0f;       // [s]
  // The limit comes down from the demand to the capacity at this rate (no thrust step).
  static constexpr float kRate = 1.f;  // [normalized thrust / s]

 private:
  static constexpr float kFree = std::numeric_limits<float>::infinity();
  float stuck_time_{0.f};
  float limit_{kFree};
  bool blocked_{false};     // a wind was taken for an obstacle: not again before the next setpoint
  Vec2 held_at_{0.f, 0.f};  // [m] where the vehicle stood when it was held
};

}  // namespace fullact
