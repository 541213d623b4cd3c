// The jerk-limited trajectory generator of the auto modes (the role of PX4's PositionSmoothing,
// our own design: docs/modes.md, "Trajectory generator"). Each update() moves a trajectory state
// (position, velocity, acceleration) one step toward a target point:
//
// - along the line to the target, approach() of VelocitySmoothing.hpp: the fastest motion within
//   the speed, acceleration and jerk limits of that direction that can still slow to the exit speed
//   at the target (zero for a stop, a corner speed when the next waypoint is given); the line is
//   fixed where it is taken up, and any offset from it is flown back to zero on the two axes
//   across it, each a 1-D approach of its own;
// - when the velocity crosses that line (after a corner, a reposition while flying elsewhere), it
// is
//   first turned toward the target: the velocity tracks PX4's velocity target (toward the target,
//   no faster than it can still slow down from, nor than it can turn from within half the
//   distance) within the limits, which bends the path; a target too close for that is reached by
//   stopping first and flying the line from rest;
// - the limits hold for the horizontal norm and the vertical component separately, as the PX4
//   parameters say: MPC_XY_CRUISE, MPC_ACC_HOR and MPC_JERK_AUTO horizontally, MPC_Z_V_AUTO_UP/DN,
//   MPC_ACC_UP_MAX / MPC_ACC_DOWN_MAX and MPC_JERK_AUTO vertically. Along a line the limits of both
//   bound the speed on it (a climbing diagonal is as fast as its slower part allows).
//
// The corner speed lets the vehicle turn on an arc tangent to both legs that starts within the
// acceptance radius of the corner, with MPC_ACC_HOR across the turn, and never exceeds what it can
// still stop from on the next leg.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/motion_planning/VelocitySmoothing.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct PositionSmoothingParams {
  float cruise_xy{5.f};  // MPC_XY_CRUISE [m/s], > 0
  float v_up{3.f};       // MPC_Z_V_AUTO_UP [m/s], > 0
  float v_down{1.5f};    // MPC_Z_V_AUTO_DN [m/s], > 0
  float acc_xy{3.f};     // MPC_ACC_HOR [m/s^2], > 0
  float acc_up{4.f};     // MPC_ACC_UP_MAX [m/s^2], > 0
  float acc_down{3.f};   // MPC_ACC_DOWN_MAX [m/s^2], > 0
  float jerk{4.f};       // MPC_JERK_AUTO [m/s^3], > 0

  Result validate() const;
};

// Reads the MPC_* values above (no validation).
void readParams(const ParameterStore& store, PositionSmoothingParams& out);

// Trajectory state (NED).
struct Motion3D {
  Vec3 x{0.f, 0.f, 0.f};
  Vec3 v{0.f, 0.f, 0.f};
  Vec3 a{0.f, 0.f, 0.f};
};

// The limits of the line along unit vector u: each the largest value whose horizontal part stays
// within the horizontal limit and whose vertical part within the vertical one (up or down by the
// sign of u.z()).
struct LineLimits {
  float v{0.f};
  float a{0.f};
  float j{0.f};
};
LineLimits lineLimits(const PositionSmoothingParams& p, const Vec3& u);

// One step of dt tracking v_target with the horizontal acceleration and jerk within acc_xy and
// jerk_xy (norm) and the vertical within acc_z and jerk_z: each axis follows its time-optimal
// profile, the horizontal limits shared between x and y so that both arrive together. For the
// manual modes' velocity smoothing and the generator's turns and cross-track braking.
Motion3D trackVelocity(const Motion3D& m, const Vec3& v_target, float acc_xy, float acc_z,
                       float jerk_xy, float jerk_z, float dt);

class PositionSmoothing {
 public:
  Result setParams(const PositionSmoothingParams& params);  // refused: previous ones kept
  const PositionSmoothingParams& params() const { return params_; }

  // Starts from a state (the vehicle's, or the last setpoint's). Non-finite parts become zero.
  void reset(const Vec3& position, const Vec3& velocity, const Vec3& acceleration);

  // One step of dt [s] toward `target` (finite). With a finite `next` the target is a corner: it is
  // passed at the corner speed for `acceptance_radius` [m]; else the trajectory stops there.
  const Motion3D& update(float dt, const Vec3& target, const Vec3& next, float acceptance_radius);

  const Motion3D& state() const { return state_; }
  // True once the trajectory rests at `target` (exactly: update() puts it there once within 1 mm
  // and below 5 mm/s).
  bool atRest(const Vec3& target) const;

  // Where the trajectory comes to rest braking now along its velocity.
  Vec3 stopPoint() const;
  // The exit speed at `target` coming along unit vector u_in, with `next` as above.
  float cornerSpeed(const Vec3& u_in, const Vec3& target, const Vec3& next,
                    float acceptance_radius) const;

 private:
  bool restsOnLine(const Vec3& target, const Vec3& next) const;

  PositionSmoothingParams params_{};
  Motion3D state_{};
  Vec3 direction_{1.f, 0.f, 0.f};  // last direction to the target, for when it is reached
  bool turning_{false};            // the velocity is being turned toward the target
  bool braking_{false};            // stopping: the target is too close to turn to
  bool line_valid_{false};         // the line being flown (fixed when it was taken up)
  Vec3 line_start_{0.f, 0.f, 0.f};
  Vec3 line_target_{0.f, 0.f, 0.f};
  float line_length_{0.f};
  Vec3 line_dir_{1.f, 0.f, 0.f};  // the line's frame: along it, and two axes across it
  Vec3 line_e2_{0.f, 1.f, 0.f};
  Vec3 line_e3_{0.f, 0.f, 1.f};
  Vec3 line_at_{0.f, 0.f, 0.f};  // the position in that frame from line_start_

  // Along the line to the target (the velocity along it).
  void step(float dt, const Vec3& target, const Vec3& next, float acceptance_radius);
  // Turning the velocity toward the target.
  void turn(float dt, const Vec3& target, const Vec3& next, float acceptance_radius);
};

Result configure(PositionSmoothing& module, const ParameterStore& store);

}  // namespace fullact
