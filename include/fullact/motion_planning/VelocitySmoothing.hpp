// Jerk-limited motion along one axis (the idea of PX4's VelocitySmoothing, derived here in
// docs/modes.md, "Trajectory generator"): the time-optimal change of a velocity with the
// acceleration bounded by A and the jerk by J, ending with zero acceleration. It has at most three
// constant-jerk phases: the acceleration ramps toward a peak, holds it, and ramps back to zero.
//
// The same profile, aimed at a lower speed, is the shortest way to slow down, so it also gives the
// braking distance; approach() uses it to fly toward a goal as fast as the limits let it while it
// can still slow to its exit speed there.
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

// Position (along the axis), velocity and acceleration.
struct Motion1D {
  float x{0.f};
  float v{0.f};
  float a{0.f};
};

// Constant-jerk phases, run in order; after the last the velocity stays constant.
struct JerkProfile {
  float jerk[3]{0.f, 0.f, 0.f};
  float duration[3]{0.f, 0.f, 0.f};

  float total() const { return duration[0] + duration[1] + duration[2]; }
};

// The time-optimal profile from (a0, v0) to velocity v_target with |a| <= acc_max, |jerk| <=
// jerk_max (both > 0), ending with a = 0. An a0 beyond acc_max is first brought back inside.
JerkProfile planVelocityChange(float a0, float v0, float v_target, float acc_max, float jerk_max);

// The motion `t` [s] along `profile` from `m` (exact integration of each phase).
Motion1D advance(const Motion1D& m, const JerkProfile& profile, float t);

// The position at which `profile` from `m` ends (its velocity then held).
float profileEnd(const Motion1D& m, const JerkProfile& profile);

// Distance needed to slow from speed v >= 0 (zero acceleration) to rest.
float stoppingDistance(float v, float acc_max, float jerk_max);

// The largest speed v >= v_exit from which, with zero acceleration, the vehicle can still slow to
// v_exit within distance d >= 0.
float maxSpeedForDistance(float d, float v_exit, float acc_max, float jerk_max);

// Duration of the time-optimal straight segment of length d from rest to rest with speed limit
// v_max, acceleration limit acc_max and jerk limit jerk_max (the closed form of docs/modes.md).
float restToRestTime(float d, float v_max, float acc_max, float jerk_max);

// One step of dt toward a goal `dist` >= 0 ahead of m.x (measured from m.x), passing it at
// v_exit: accelerate toward v_cruise as long as the profile that slows to v_exit still ends before
// the goal, then follow that profile. The switch inside the step is placed by interpolating the
// braking margin, so the goal is met without chattering.
Motion1D approach(const Motion1D& m, float dist, float v_cruise, float v_exit, float acc_max,
                  float jerk_max, float dt);

// A velocity tracked with bounded acceleration and jerk (PX4 VelocitySmoothing's role): each
// update() plans the time-optimal profile to the target and follows it for dt.
class VelocitySmoothing {
 public:
  // Refused unless both are finite and > 0.
  Result setLimits(float acc_max, float jerk_max);
  void reset(const Motion1D& state) { state_ = state; }
  const Motion1D& update(float dt, float v_target);
  const Motion1D& state() const { return state_; }

 private:
  float acc_max_{1.f};
  float jerk_max_{1.f};
  Motion1D state_{};
};

}  // namespace fullact
