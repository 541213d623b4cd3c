#include "fullact/motion_planning/PositionSmoothing.hpp"

namespace fullact {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Across-the-line speeds at which the generator starts turning the velocity toward the target, and
// at which it flies the line again.
constexpr float kTurnSpeed = 0.1f;      // [m/s]
constexpr float kAlignedSpeed = 0.05f;  // [m/s]
// Offsets from the line below this (rounding) are left alone; larger ones are flown back with this
// share of the limits of the axis across the line.
constexpr float kCrossDeadband = 3e-4f;  // [m], [m/s], [m/s^2]: below the 1 mm of arrival
constexpr float kCrossShare = 0.25f;
constexpr float kSlack = 1.0001f;

// The largest k in [0, 1] that keeps `along + k cross` inside the jerk cylinder of half-height and
// radius `limit` (the line's change is within it on its own).
float crossShare(const Vec3& along, const Vec3& cross, float limit) {
  auto inside = [&](float k) {
    const Vec3 d = along + k * cross;
    return d.head<2>().norm() <= limit * 1.0001f && std::fabs(d.z()) <= limit * 1.0001f;
  };
  if (inside(1.f)) {
    return 1.f;
  }
  float lo = 0.f;
  float hi = 1.f;
  for (int i = 0; i < 10; ++i) {
    const float mid = 0.5f * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

// approach() toward a goal on either side: the axis is flipped when the goal is behind.
Motion1D approachSigned(const Motion1D& m, float to_goal, float v_cruise, float v_exit, float acc,
                        float jerk, float dt) {
  if (to_goal >= 0.f) {
    return approach(m, to_goal, v_cruise, v_exit, acc, jerk, dt);
  }
  const Motion1D r =
      approach(Motion1D{-m.x, -m.v, -m.a}, -to_goal, v_cruise, v_exit, acc, jerk, dt);
  return Motion1D{-r.x, -r.v, -r.a};
}

// Projects v onto the cylinder |v_xy| <= xy, -up <= v_z <= down.
Vec3 clampCylinder(Vec3 v, float xy, float up, float down) {
  const float h = v.head<2>().norm();
  if (h > xy && h > 0.f) {
    v.x() *= xy / h;
    v.y() *= xy / h;
  }
  v.z() = clampf(v.z(), -up, down);
  return v;
}

}  // namespace

Result PositionSmoothingParams::validate() const {
  if (!positiveFinite(cruise_xy) || !positiveFinite(v_up) || !positiveFinite(v_down)) {
    return Result::failure("MPC_XY_CRUISE, MPC_Z_V_AUTO_UP/DN: auto speeds must be > 0");
  }
  if (!positiveFinite(acc_xy) || !positiveFinite(acc_up) || !positiveFinite(acc_down)) {
    return Result::failure("MPC_ACC_HOR, MPC_ACC_UP_MAX/DOWN_MAX: accelerations must be > 0");
  }
  if (!positiveFinite(jerk)) {
    return Result::failure("MPC_JERK_AUTO: jerk limit must be > 0");
  }
  return Result::success();
}

LineLimits lineLimits(const PositionSmoothingParams& p, const Vec3& u) {
  const float h = std::hypot(u.x(), u.y());
  const float z = std::fabs(u.z());
  const bool up = u.z() < 0.f;
  auto limit = [h, z](float lim_xy, float lim_z, float fallback) {
    float r = kInf;
    if (h > 1e-6f) r = lim_xy / h;
    if (z > 1e-6f) r = fminOf(r, lim_z / z);
    return std::isfinite(r) ? r : fallback;
  };
  LineLimits l;
  l.v = limit(p.cruise_xy, up ? p.v_up : p.v_down, p.cruise_xy);
  l.a = limit(p.acc_xy, up ? p.acc_up : p.acc_down, p.acc_xy);
  l.j = limit(p.jerk, p.jerk, p.jerk);
  return l;
}

Motion3D trackVelocity(const Motion3D& m, const Vec3& v_target, float acc_xy, float acc_z,
                       float jerk_xy, float jerk_z, float dt) {
  Motion3D r = m;
  if (!(dt > 0.f)) {
    return r;
  }
  // Horizontally the limits are shared between x and y in proportion to the velocity change each
  // must make (or, on target, to the acceleration each must remove), so that both finish together
  // and the vector stays within the norm limits (PX4's time synchronization). A small floor keeps
  // an axis with little but something to do from taking forever to remove its acceleration.
  const Vec2 dv = (v_target - m.v).head<2>();
  const Vec2 a_xy = m.a.head<2>();
  Vec2 w = dv.norm() > 1e-6f
               ? Vec2(dv.cwiseAbs() / dv.norm())
               : (a_xy.norm() > 1e-6f ? Vec2(a_xy.cwiseAbs() / a_xy.norm()) : Vec2(0.f, 0.f));
  for (int i = 0; i < 2; ++i) {
    const bool busy = std::fabs(dv(i)) > 1e-6f || std::fabs(a_xy(i)) > 1e-6f;
    if (busy && w(i) < 0.1f) w(i) = 0.1f;
  }
  if (w.norm() > 1.f) w /= w.norm();
  for (int i = 0; i < 3; ++i) {
    const float acc = i < 2 ? acc_xy * w(i) : acc_z;
    const float jerk = i < 2 ? jerk_xy * w(i) : jerk_z;
    const Motion1D s0{m.x(i), m.v(i), m.a(i)};
    const Motion1D s = advance(s0, planVelocityChange(s0.a, s0.v, v_target(i), acc, jerk), dt);
    r.x(i) = s.x;
    r.v(i) = s.v;
    r.a(i) = s.a;
  }
  // An axis that starts with more acceleration than its new share first ramps it down; until then
  // the sum could exceed the norm limit: projected back (a projection never lengthens the change,
  // so the jerk limit still holds).
  r.a = clampCylinder(r.a, acc_xy, acc_z, acc_z);
  return r;
}

Result PositionSmoothing::setParams(const PositionSmoothingParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

void PositionSmoothing::reset(const Vec3& position, const Vec3& velocity,
                              const Vec3& acceleration) {
  turning_ = false;
  braking_ = false;
  line_valid_ = false;
  auto finite = [](const Vec3& v) { return isFinite(v) ? v : Vec3(Vec3::Zero()); };
  state_.x = finite(position);
  state_.v = finite(velocity);
  state_.a = finite(acceleration);
}

float PositionSmoothing::cornerSpeed(const Vec3& u_in, const Vec3& target, const Vec3& next,
                                     float acceptance_radius) const {
  if (!isFinite(next) || !isFinite(target)) {
    return 0.f;
  }
  const Vec3 leg = next - target;
  const float length = leg.norm();
  if (length < 1e-3f) {
    return 0.f;
  }
  const Vec3 u_out = leg / length;
  const float turn = std::acos(clampf(u_in.dot(u_out), -1.f, 1.f));
  // Arc tangent to both legs, touching them at the acceptance radius from the corner: radius
  // r / tan(turn / 2), crossed with MPC_ACC_HOR across it. Turning back is a stop.
  float v_turn = kInf;
  if (turn > kPi - 1e-3f) {
    v_turn = 0.f;
  } else if (turn > 1e-3f) {
    v_turn = std::sqrt(params_.acc_xy * fmaxOf(acceptance_radius, 0.f) / std::tan(0.5f * turn));
  }
  const LineLimits out = lineLimits(params_, u_out);
  const float v_stop = maxSpeedForDistance(length, 0.f, out.a, out.j);
  return fmaxOf(fminOf(fminOf(v_turn, out.v), v_stop), 0.f);
}

const Motion3D& PositionSmoothing::update(float dt, const Vec3& target, const Vec3& next,
                                          float acceptance_radius) {
  if (!(dt > 0.f) || !isFinite(target)) {
    return state_;
  }
  // Moving across the line to the target (a corner just passed, a reposition while flying
  // elsewhere): turn the velocity toward the target first, or, when the target is too close for
  // that (braking takes more than half the distance), stop; once the velocity is along the line
  // (or zero), fly the line. (Hysteresis between the two cross-track speeds.)
  if (!braking_ && restsOnLine(target, next)) {
    turning_ = false;
    return state_;  // what step() computes from here: rest on the target (hover's every update)
  }
  const Vec3 d = target - state_.x;
  const float dist = d.norm();
  const Vec3 u = dist > 1e-6f ? Vec3(d / dist) : direction_;
  const float cross = (state_.v - state_.v.dot(u) * u).norm();
  if (!braking_ && cross > (turning_ ? kAlignedSpeed : kTurnSpeed)) {
    const float speed = state_.v.norm();
    const LineLimits lv = lineLimits(params_, state_.v / speed);
    braking_ = stoppingDistance(speed, lv.a, lv.j) > 0.5f * dist;
    turning_ = !braking_;
  } else {
    turning_ = false;
  }
  line_valid_ = line_valid_ && !braking_ && !turning_;
  if (braking_) {
    // Each axis brakes on its own, with no position to chase, so this cannot circle.
    const float acc_z = fmaxOf(params_.acc_up, params_.acc_down);
    state_ =
        trackVelocity(state_, Vec3::Zero(), params_.acc_xy, acc_z, params_.jerk, params_.jerk, dt);
    state_.v = clampCylinder(state_.v, params_.cruise_xy, params_.v_up, params_.v_down);
    braking_ = state_.v.norm() > 1e-3f || state_.a.norm() > params_.jerk * dt;
  } else if (turning_) {
    turn(dt, target, next, acceptance_radius);
  } else {
    step(dt, target, next, acceptance_radius);
  }
  return state_;
}

// At rest exactly on the target at the end of its line, with no corner after it. step() would plan
// the along-line approach from rest over no distance (which stays at rest), leave the across-line
// axes alone (inside the deadband) and put the state back on the target, with the line's position
// at its end: the state it starts from. Its end point is checked as step() checks it (it is off the
// target by the rounding of the line's construction only).
bool PositionSmoothing::restsOnLine(const Vec3& target, const Vec3& next) const {
  const Vec3 zero = Vec3::Zero();
  return line_valid_ && state_.v == zero && state_.a == zero && state_.x == target &&
         target == line_target_ && line_at_ == Vec3(line_length_, 0.f, 0.f) && !isFinite(next) &&
         (target - (line_start_ + line_length_ * line_dir_)).norm() < 1e-3f;
}

void PositionSmoothing::turn(float dt, const Vec3& target, const Vec3& next,
                             float acceptance_radius) {
  const Motion3D m = state_;
  const Vec3 d = target - m.x;
  const float dist = d.norm();
  const Vec3 u = dist > 1e-6f ? Vec3(d / dist) : direction_;
  direction_ = u;
  const LineLimits line = lineLimits(params_, u);
  const float v_exit = cornerSpeed(u, target, next, acceptance_radius);
  // The velocity it aims for: toward the target, no faster than it can still slow down from there
  // (PX4's velocity target of the auto modes), and slow enough to turn on a radius of at most half
  // the distance (v^2 / a), or it would circle the target instead of reaching it.
  const float v_turn = std::sqrt(0.5f * fminOf(params_.acc_xy, line.a) * dist);
  const Vec3 v_des =
      u * fminOf(fminOf(line.v, v_turn), maxSpeedForDistance(dist, v_exit, line.a, line.j));
  const float acc_z = fmaxOf(params_.acc_up, params_.acc_down);
  Motion3D n = trackVelocity(m, v_des, params_.acc_xy, acc_z, params_.jerk, params_.jerk, dt);
  n.a = clampCylinder(n.a, params_.acc_xy, acc_z, acc_z);
  n.v = clampCylinder(n.v, params_.cruise_xy, params_.v_up, params_.v_down);
  state_ = n;
}

void PositionSmoothing::step(float dt, const Vec3& target, const Vec3& next,
                             float acceptance_radius) {
  const Motion3D m = state_;
  // The line is fixed from where it was taken up to the target, so that each axis of its frame is
  // a 1-D motion of its own (a frame turning with the position would make them chase each other),
  // and the position is kept as distances along and across it (summing small steps onto a large
  // position in float would drift off the line by millimetres over 100 m).
  if (!line_valid_ || target != line_target_) {
    const Vec3 d = target - m.x;
    line_valid_ = true;
    line_target_ = target;
    line_start_ = m.x;
    line_length_ = d.norm();
    line_dir_ = line_length_ > 1e-6f ? Vec3(d / line_length_) : direction_;
    // Across: horizontal where the line is not vertical; for a (nearly) vertical line any axis
    // orthogonal to it.
    const Vec3 side = std::fabs(line_dir_.z()) < 0.999f ? Vec3(Vec3::UnitZ().cross(line_dir_))
                                                        : Vec3(Vec3::UnitX().cross(line_dir_));
    line_e2_ = side.normalized();
    line_e3_ = line_dir_.cross(line_e2_);
    line_at_ = Vec3::Zero();
  }
  const Vec3& u = line_dir_;
  direction_ = u;
  const LineLimits line = lineLimits(params_, u);
  const float v_exit = cornerSpeed(u, target, next, acceptance_radius);

  // Along the line. A corner is entered at the corner speed at the acceptance radius (where the
  // turn's arc starts) and crossed at that speed until the navigator moves on to the next waypoint.
  const Motion1D along{line_at_.x(), m.v.dot(u), m.a.dot(u)};
  const float to_go = line_length_ - along.x;
  const float to_arc = v_exit > 0.f ? to_go - fmaxOf(acceptance_radius, 0.f) : to_go;
  const Motion1D s =
      v_exit > 0.f && to_arc <= 0.f
          ? advance(along, planVelocityChange(along.a, along.v, v_exit, line.a, line.j), dt)
          : approachSigned(along, to_arc, line.v, v_exit, line.a, line.j, dt);

  // Across it: back onto the line, at rest there.
  const Vec3* axes[2] = {&line_e2_, &line_e3_};
  Motion1D c0[2];
  Motion1D c1[2];
  for (int i = 0; i < 2; ++i) {
    const Vec3& e = *axes[i];
    c0[i] = Motion1D{line_at_(i + 1), m.v.dot(e), m.a.dot(e)};
    c1[i] = c0[i];
    if (std::fabs(c0[i].x) < kCrossDeadband && std::fabs(c0[i].v) < kCrossDeadband &&
        std::fabs(c0[i].a) < kCrossDeadband) {
      c1[i].x = c0[i].x + c0[i].v * dt;  // on the line (rounding): nothing to correct
      continue;
    }
    const LineLimits lc = lineLimits(params_, e);
    c1[i] = approachSigned(c0[i], -c0[i].x, kCrossShare * lc.v, 0.f, kCrossShare * lc.a,
                           kCrossShare * lc.j, dt);
  }
  // A line's own motion never exceeds its limits; a cross-track correction gets what they leave:
  // its change is cut so that the sum keeps to the jerk limit, and the sum is held to the
  // acceleration limit (vertically the larger of the two, so that turning from a climb to a descent
  // does not cut the acceleration in a step).
  const Vec3 da_cross = (c1[0].a - c0[0].a) * line_e2_ + (c1[1].a - c0[1].a) * line_e3_;
  const float k = crossShare((s.a - along.a) * u, da_cross, params_.jerk * dt);
  Motion3D n;
  n.v = s.v * u;
  n.a = s.a * u;
  line_at_.x() = s.x;
  for (int i = 0; i < 2; ++i) {
    const Vec3& e = *axes[i];
    const float free_x = c0[i].x + c0[i].v * dt;
    line_at_(i + 1) = free_x + k * (c1[i].x - free_x);
    n.v += (c0[i].v + k * (c1[i].v - c0[i].v)) * e;
    n.a += (c0[i].a + k * (c1[i].a - c0[i].a)) * e;
  }
  n.x = line_start_ + line_at_.x() * u + line_at_.y() * line_e2_ + line_at_.z() * line_e3_;
  // (With a little slack: rounding must not trim the line's own motion at its limit, or the trimmed
  // velocity would slowly carry the position off the line.)
  const float acc_z = fmaxOf(params_.acc_up, params_.acc_down) * kSlack;
  n.a = clampCylinder(n.a, params_.acc_xy * kSlack, acc_z, acc_z);
  n.v = clampCylinder(n.v, params_.cruise_xy * kSlack, params_.v_up * kSlack,
                      params_.v_down * kSlack);
  // Arrived: rest exactly on the target (a jump of at most 1 mm, and of the acceleration by no
  // more than the jerk limit allows in one step).
  if (!isFinite(next) && (target - n.x).norm() < 1e-3f && n.v.norm() < 5e-3f &&
      m.a.norm() <= params_.jerk * dt) {
    n.x = target;
    n.v.setZero();
    n.a.setZero();
    line_at_ = Vec3(line_length_, 0.f, 0.f);
  }
  state_ = n;
}

bool PositionSmoothing::atRest(const Vec3& target) const {
  return state_.x == target && state_.v.isZero() && state_.a.isZero();
}

Vec3 PositionSmoothing::stopPoint() const {
  const float speed = state_.v.norm();
  if (speed < 1e-6f) {
    return state_.x;
  }
  const Vec3 u = state_.v / speed;
  const LineLimits line = lineLimits(params_, u);
  const Motion1D s{0.f, speed, state_.a.dot(u)};
  return state_.x + profileEnd(s, planVelocityChange(s.a, s.v, 0.f, line.a, line.j)) * u;
}

}  // namespace fullact
