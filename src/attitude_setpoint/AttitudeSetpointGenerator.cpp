#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"

#include <cfloat>
#include <limits>

namespace fullact {

namespace {

const Vec3 kDown(0.f, 0.f, 1.f);  // k_I

// z axis of the setpoint tilted from k_I by the angle whose sine and cosine are given, so that the
// thrust axis -k_S leans toward the horizontal unit direction (cx, cy). This is Rodrigues' formula
// of the paper for the axis r = (cx, cy, 0) x k_I, written out: r . k_I = 0 and
// r x k_I = -(cx, cy, 0).
Vec3 tiltedBodyZ(float sin_angle, float cos_angle, float cx, float cy) {
  return Vec3(-cx * sin_angle, -cy * sin_angle, cos_angle);
}

bool isUnitQuat(const Quat& q) {
  const float n = q.squaredNorm();
  return isFinite(q) && n > 0.25f && n < 4.f;  // far from zero; normalized before use
}

}  // namespace

const char* toString(AttitudeStrategy s) {
  static constexpr const char* kNames[] = {"full_tilt",  "min_tilt",       "zero_tilt",
                                           "fixed_tilt", "fixed_attitude", "full_pose"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == kAttitudeStrategyCount, "one name each");
  return enumName(kNames, static_cast<int>(s));
}

Result AttitudeSetpointParams::validate() const {
  if (static_cast<int>(strategy) >= kAttitudeStrategyCount) {
    return Result::failure("FA_ATT_MODE: unknown attitude strategy (valid 0..5)");
  }
  if (!std::isfinite(tilt_angle) || tilt_angle < 0.f || tilt_angle > kPi / 2.f + 1e-6f) {
    return Result::failure("FA_TILT_ANG: fixed-tilt angle must be within [0, 90] deg");
  }
  if (!std::isfinite(tilt_direction) || std::fabs(tilt_direction) > kPi + 1e-6f) {
    return Result::failure("FA_TILT_DIR: tilt direction must be within [-180, 180] deg");
  }
  if (!std::isfinite(roll) || std::fabs(roll) > kPi / 2.f + 1e-6f) {
    return Result::failure("FA_ROLL: fixed-attitude roll must be within [-90, 90] deg");
  }
  if (!std::isfinite(pitch) || std::fabs(pitch) > kPi / 2.f + 1e-6f) {
    return Result::failure("FA_PITCH: fixed-attitude pitch must be within [-90, 90] deg");
  }
  if (!std::isfinite(switch_rate) || switch_rate <= 0.f) {
    return Result::failure("FA_SW_RATE: switch rate must be > 0");
  }
  return Result::success();
}

namespace {

// attitudeFromBodyZ for an upright z axis (z_z > 0), without building the matrix: in the frame
// turned by the yaw, the attitude is a pitch theta and then a roll phi (R = Rz(psi) Ry(theta)
// Rx(phi): the x axis y_C x k_S has no component along y_C), and the quaternion is the product of
// the three half-angle rotations. With a = k_S along the heading, b = k_S along y_C and
// h = sqrt(z_z^2 + a^2): cos(theta) = z_z / h, sin(theta) = a / h, cos(phi) = h, sin(phi) = -b.
// Both angles are within (-90, 90) deg, so their half-angle cosines are the positive roots.
Quat uprightFromBodyZ(const Vec3& z, float yaw) {
  const float c = std::cos(yaw);
  const float s = std::sin(yaw);
  // Half of the yaw from its cosine, by the root that does not cancel (the pair's sign does not
  // matter: the sign rule below decides the quaternion's).
  float ch = 0.f;
  float sh = 0.f;
  if (c >= 0.f) {
    ch = std::sqrt(0.5f * (1.f + c));
    sh = 0.5f * s / ch;
  } else {
    sh = std::sqrt(0.5f * (1.f - c));
    ch = 0.5f * s / sh;
  }
  const float a = c * z.x() + s * z.y();
  const float b = c * z.y() - s * z.x();
  const float h = std::sqrt(z.z() * z.z() + a * a);
  const float ct = std::sqrt(0.5f * (1.f + z.z() / h));  // cos(theta / 2)
  const float st = 0.5f * (a / h) / ct;                  // sin(theta / 2)
  const float cp = std::sqrt(0.5f * (1.f + h));          // cos(phi / 2)
  const float sp = -0.5f * b / cp;                       // sin(phi / 2)
  // q_y(theta) q_x(phi) = (w, x, y, z), then q_z(psi) times it.
  const float w = ct * cp;
  const float x = ct * sp;
  const float y = st * cp;
  const float zz = -st * sp;
  Quat q(ch * w - sh * zz, ch * x - sh * y, ch * y + sh * x, ch * zz + sh * w);
  // The sign Eigen's matrix conversion gives (the general path below): w > 0 when the rotation is
  // below 120 deg (trace > 0), else the component of the largest diagonal entry positive.
  float lead = q.w();
  if (4.f * q.w() * q.w() - 1.f <= 0.f) {
    const float ax = q.x() * q.x();
    const float ay = q.y() * q.y();
    const float az = q.z() * q.z();
    lead = ay > ax ? (az > ay ? q.z() : q.y()) : (az > ax ? q.z() : q.x());
  }
  if (lead < 0.f) {
    q.coeffs() = -q.coeffs();
  }
  return q;
}

}  // namespace

Quat attitudeFromBodyZ(Vec3 body_z, float yaw) {
  if (body_z.squaredNorm() < FLT_EPSILON) {
    body_z = kDown;  // no direction: level
  }
  body_z.normalize();
  if (body_z.z() >= 1e-6f) {
    return uprightFromBodyZ(body_z, yaw);  // the usual case, thrust upward
  }
  const Vec3 y_c(-std::sin(yaw), std::cos(yaw), 0.f);
  Vec3 body_x = y_c.cross(body_z);
  if (body_z.z() < 0.f) {
    body_x = -body_x;  // inverted: keep the nose to the front
  }
  if (std::fabs(body_z.z()) < 1e-6f) {
    body_x = kDown;  // thrust in the XY plane: yaw cannot be honoured, any orthogonal x will do
  }
  body_x.normalize();
  Mat3 r;
  r.col(0) = body_x;
  r.col(1) = body_z.cross(body_x);
  r.col(2) = body_z;
  return Quat(r).normalized();
}

AttitudeSetpointGenerator::Precomputed AttitudeSetpointGenerator::precompute(
    const AttitudeSetpointParams& p) {
  Precomputed pre;
  pre.fixed_tilt_z = tiltedBodyZ(std::sin(p.tilt_angle), std::cos(p.tilt_angle),
                                 std::cos(p.tilt_direction), std::sin(p.tilt_direction));
  pre.roll_pitch =
      Quat(Eigen::AngleAxisf(p.pitch, Vec3::UnitY()) * Eigen::AngleAxisf(p.roll, Vec3::UnitX()));
  return pre;
}

Quat AttitudeSetpointGenerator::target(const AttitudeSetpointParams& p, const Precomputed& pre,
                                       const AttitudeSetpointInput& in,
                                       const LateralThrustLimit* limit, uint16_t* flags) {
  uint16_t f = 0;
  const Vec3& thr = in.thrust_ned;
  const bool zero_thrust = thr.squaredNorm() < FLT_EPSILON;
  Quat q;
  switch (p.strategy) {
    case AttitudeStrategy::FullTilt:
      if (zero_thrust) {
        f |= kAttZeroThrust;
      }
      q = attitudeFromBodyZ(-thr, in.yaw);
      break;

    case AttitudeStrategy::MinimumTilt: {
      if (zero_thrust) {
        f |= kAttZeroThrust;
        q = quatFromYaw(in.yaw);
        break;
      }
      const float f_norm = thr.norm();
      const float f_hor = std::hypot(thr.x(), thr.y());
      // F_lmax in the direction of the horizontal demand. For small tilt that direction, seen in
      // the body, is the horizontal direction minus yaw, and the normal thrust is |F| cos(mu) =
      // sqrt(|F|^2 - F_lmax^2). One fixed-point pass settles a table limit well enough (it changes
      // slowly with normal thrust, and the Thrust Setpoint Generator bounds exactly afterwards).
      float l_max = 0.f;
      if (limit != nullptr && !limit->isTable()) {
        l_max = limit->constant();
      } else if (limit != nullptr) {
        const float dir_body = atan2Poly(thr.y(), thr.x()) - in.yaw;
        const float l0 = fminOf(limit->maxLateral(dir_body, f_norm), f_norm);
        l_max = limit->maxLateral(dir_body, std::sqrt(f_norm * f_norm - l0 * l0));
      }
      if (f_hor <= l_max) {
        f |= kAttMinTiltLateralOnly;
        q = quatFromYaw(in.yaw);
        break;
      }
      // lambda = chi - mu (paper eq. min-tilt), with chi measured from the upward vertical so that
      // a downward demand still gets the right angle. Its sine and cosine follow from those of chi
      // and mu by the angle-difference identities: no trigonometric call.
      const float sin_chi = f_hor / f_norm;
      const float cos_chi = -thr.z() / f_norm;
      const float sin_mu = l_max / f_norm;  // < 1: l_max < f_hor <= f_norm
      const float cos_mu = std::sqrt(1.f - sin_mu * sin_mu);
      q = attitudeFromBodyZ(
          tiltedBodyZ(sin_chi * cos_mu - cos_chi * sin_mu, cos_chi * cos_mu + sin_chi * sin_mu,
                      thr.x() / f_hor, thr.y() / f_hor),
          in.yaw);
      break;
    }

    case AttitudeStrategy::ZeroTilt: q = quatFromYaw(in.yaw); break;

    case AttitudeStrategy::FixedTilt: q = attitudeFromBodyZ(pre.fixed_tilt_z, in.yaw); break;

    case AttitudeStrategy::FixedAttitude:
      q = quatFromYaw(in.yaw) * pre.roll_pitch;  // Rz(psi) Ry(theta) Rx(phi)
      break;

    case AttitudeStrategy::FullPose: q = in.q_pose.normalized(); break;

    default: q = quatFromYaw(in.yaw); break;
  }
  if (flags != nullptr) {
    *flags = static_cast<uint16_t>(*flags | f);
  }
  return q;
}

Result AttitudeSetpointGenerator::setParams(const AttitudeSetpointParams& params) {
  const Result r = params.validate();
  if (!r) {
    return r;
  }
  // Switching the guard off drops its deviation: a change like any other, made bumpless.
  const bool changed =
      params.strategy != params_.strategy || params.tilt_angle != params_.tilt_angle ||
      params.tilt_direction != params_.tilt_direction || params.roll != params_.roll ||
      params.pitch != params_.pitch || params.guard != params_.guard;
  params_ = params;
  pre_ = precompute(params_);
  if (changed && have_last_) {
    transition_ = true;
  }
  return Result::success();
}

Result AttitudeSetpointGenerator::captureTilt(const Quat& q_measured) {
  if (!isUnitQuat(q_measured)) {
    return Result::failure("captureTilt: measured attitude is not a finite unit quaternion");
  }
  const Quat q = q_measured.normalized();
  const Tilt t = tiltOf(q);
  const Vec3 e = eulerFromQuat(q);
  AttitudeSetpointParams p = params_;
  p.tilt_angle = clampf(t.angle, 0.f, kPi / 2.f);
  p.tilt_direction = wrapPi(t.direction);
  p.roll = clampf(e.x(), -kPi / 2.f, kPi / 2.f);
  p.pitch = clampf(e.y(), -kPi / 2.f, kPi / 2.f);
  return setParams(p);
}

void AttitudeSetpointGenerator::reset() {
  have_last_ = false;
  transition_ = false;
  last_q_ = Quat::Identity();
  guard_angle_ = 0.f;
  guard_engaged_ = false;
}

namespace {

// How much of the lateral limit a body thrust uses (> 1: beyond it; a thrust pointing down uses
// it all and more). `limit_at` looks the limit up at the thrust, only when the answer needs it.
template <typename LimitAt>
float lateralUse(const Vec3& fb, LimitAt limit_at) {
  if (!(fb.z() <= 0.f)) {
    return 2.f;
  }
  const float n = Vec2(fb.x(), fb.y()).norm();
  if (n <= 1e-7f) {
    return 0.f;
  }
  const float l = limit_at();
  return l > 0.f ? n / l : 2.f;
}

// The guard takes over once holding the vehicle (hover thrust plus what the position loop's
// integrator has learnt) uses kGuardEngage of the limit at the prescribed attitude, or once the
// demand is beyond the limit while the vehicle accelerates against it faster than kCarriedAccel
// (a gust, an attitude it cannot hold: carried off, not manoeuvring); it lets go when holding needs
// less than kGuardRelease and the demand fits again. A demand beyond the limit while manoeuvring
// (accelerating along it, or braking) is the thrust method's to bound, as the paper has it.
constexpr float kGuardEngage = 0.7f;
constexpr float kGuardRelease = 0.5f;
constexpr float kCarriedAccel = 0.3f;  // [m/s^2]

}  // namespace

bool AttitudeSetpointGenerator::clearlyHolds(const Vec3& hold_body) const {
  // Below kGuardEngage of the smallest limit over all directions is below it in the holding
  // thrust's own direction (the table's interpolation never goes under its per-level minimum);
  // the 0.999 covers the rounding of both look-ups.
  if (limit_ == nullptr || !(hold_body.z() <= 0.f)) {
    return false;
  }
  const float l = 0.999f * kGuardEngage * limit_->minOverDirections(-hold_body.z());
  return hold_body.x() * hold_body.x() + hold_body.y() * hold_body.y() < l * l;
}

Quat AttitudeSetpointGenerator::guard(const Quat& q_p, const AttitudeSetpointInput& in,
                                      float* deviation) {
  // docs/strategies.md, "Feasibility guard". Engaged when the prescribed attitude can no longer
  // hold the vehicle with a margin left for manoeuvring. Then the thrust axis t_p turns toward
  // F_des about t_p x F_des until the lateral part of F_des in the body fits the limit, i.e. until
  // the angle between them is mu, with sin(mu) = F_lmax / |F_des|. That rotation keeps the lateral
  // direction in the body, so the limit is looked up in that direction only: the demand's
  // direction is located on the table once, and each look-up (its use, whether it fits, the two
  // passes of mu) is made only when the decision needs it.
  const Vec3& f_ned = in.thrust_ned;
  const Quat q_bi = q_p.conjugate();
  const Vec2 demand_xy(f_ned.x(), f_ned.y());
  const float d_n = demand_xy.norm();
  // Accelerating against the demand: carried off, if the demand is also beyond the limit.
  const bool against = d_n > 1e-6f && in.acceleration_ned.allFinite() &&
                       in.acceleration_ned.head<2>().dot(demand_xy) < -kCarriedAccel * d_n;
  if (!guard_engaged_ && !(guard_angle_ > 0.f) && !against &&
      clearlyHolds(q_bi * (in.thrust_hold_ned.allFinite() ? in.thrust_hold_ned : f_ned))) {
    // Idle, and it stays so: the usual update, decided without locating a direction. (The turn
    // axis is read only while the angle is above zero, which takes the path below.)
    guard_angle_ = 0.f;
    *deviation = 0.f;
    return q_p;
  }
  const Vec3 fb = q_bi * f_ned;  // F_des in the prescribed body
  LateralThrustLimit::Direction dir;
  bool located = false;
  auto demand_limit = [&](float normal) {
    if (limit_ == nullptr) {
      return 0.f;
    }
    if (!located) {
      dir = limit_->locate(Vec2(fb.x(), fb.y()));
      located = true;
    }
    return limit_->maxLateral(dir, normal);
  };
  float l_fb = 0.f;  // the limit at fb itself, once looked up
  bool have_l_fb = false;
  auto fb_limit = [&]() {
    if (!have_l_fb) {
      l_fb = demand_limit(-fb.z());
      have_l_fb = true;
    }
    return l_fb;
  };
  float fb_use = -1.f;  // the use of the limit by F_des, once computed
  auto use_fb = [&]() {
    if (fb_use < 0.f) {
      fb_use = lateralUse(fb, fb_limit);
    }
    return fb_use;
  };
  float use = 0.f;
  if (in.thrust_hold_ned.allFinite()) {
    const Vec3 hb = q_bi * in.thrust_hold_ned;
    use = lateralUse(hb, [&]() {
      return limit_ == nullptr ? 0.f : limit_->maxLateral(Vec2(hb.x(), hb.y()), -hb.z());
    });
  } else {
    use = use_fb();
  }
  auto beyond = [&]() { return use_fb() > 1.f + 1e-5f; };
  const bool carried = against && beyond();
  guard_engaged_ =
      use > kGuardEngage || carried || (guard_engaged_ && (use > kGuardRelease || beyond()));
  const float f = f_ned.norm();
  const Vec3 t_p = q_p * Vec3(0.f, 0.f, -1.f);
  const Vec3 c = t_p.cross(f_ned);
  const float c_n = c.norm();
  const float d = t_p.dot(f_ned);  // with c_n: the angle theta between t_p and F_des, times |F|
  float want = 0.f;
  if (guard_engaged_ && f > 1e-6f) {
    if (limit_ == nullptr || !LateralThrustLimit::admitsWith(fb, fb_limit())) {
      float sin_mu = 0.f;
      if (limit_ != nullptr) {
        // One fixed-point pass on the normal thrust, as minimum-tilt does.
        const float l0 = fminOf(demand_limit(f), f);
        sin_mu = fminOf(demand_limit(std::sqrt(f * f - l0 * l0)) / f, 1.f);
      }
      // theta - mu from the sines and cosines of both (the angle-difference identities): one
      // atan2 instead of atan2(c_n, d) - asin(sin_mu).
      const float cos_mu = std::sqrt(1.f - sin_mu * sin_mu);
      want = fmaxOf(atan2Poly(c_n * cos_mu - d * sin_mu, d * cos_mu + c_n * sin_mu), 0.f);
    }
  }
  if (c_n > 1e-6f * f) {
    guard_axis_ = c * (1.f / c_n);  // (kept when F_des is along t_p: the deviation only decays)
  }
  const float step = params_.switch_rate * in.dt;
  guard_angle_ = clampf(want, guard_angle_ - step, guard_angle_ + step);
  if (!(guard_angle_ > 0.f)) {
    guard_angle_ = 0.f;
    *deviation = 0.f;
    return q_p;
  }
  // Never past the thrust direction itself (it may have come closer since the last update): the
  // angle compared through its cosine (both within [0, pi]), theta computed only when it is the
  // smaller one. A zero demand has no direction to stop at: the angle only decays.
  float half_sin = 0.f;
  float half_cos = 1.f;
  sinCosSmall(0.5f * guard_angle_, &half_sin, &half_cos);
  float angle = guard_angle_;
  if (f > 1e-6f && (1.f - 2.f * half_sin * half_sin) * f < d) {
    angle = atan2Poly(c_n, d);
    if (angle < guard_angle_) {
      sinCosSmall(0.5f * angle, &half_sin, &half_cos);
    } else {
      angle = guard_angle_;
    }
  }
  *deviation = angle;
  const Quat turn(half_cos, half_sin * guard_axis_.x(), half_sin * guard_axis_.y(),
                  half_sin * guard_axis_.z());
  return (turn * q_p).normalized();
}

void AttitudeSetpointGenerator::checkHoverEnvelope(float hover_thrust) {
  beyond_hover_ = false;
  if (limit_ == nullptr || !(hover_thrust > 0.f)) {
    return;
  }
  const Vec3 hover(0.f, 0.f, -hover_thrust);
  if (params_.strategy == AttitudeStrategy::FixedAttitude) {
    // The heading does not change the body thrust of a vertical F_des.
    beyond_hover_ = !limit_->admits(pre_.roll_pitch.conjugate() * hover);
  } else if (params_.strategy == AttitudeStrategy::FixedTilt) {
    // The tilt direction is fixed in NED, so its direction in the body turns with the heading.
    for (int k = 0; k < 24 && !beyond_hover_; ++k) {
      const float yaw = deg2rad(15.f * static_cast<float>(k));
      beyond_hover_ =
          !limit_->admits(attitudeFromBodyZ(pre_.fixed_tilt_z, yaw).conjugate() * hover);
    }
  }
}

float AttitudeSetpointGenerator::horizontalCapacity(const AttitudeSetpointInput& in) const {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  AttitudeStrategy s = params_.strategy;
  const Vec3& f_ned = in.thrust_ned;
  const Vec2 f_xy(f_ned.x(), f_ned.y());
  const float h = f_xy.norm();
  if (!fully_actuated_ || s == AttitudeStrategy::FullTilt || !(h > 1e-6f) || !f_ned.allFinite()) {
    return kInf;
  }
  if (s == AttitudeStrategy::MinimumTilt || s == AttitudeStrategy::ZeroTilt) {
    // Level: F(k) = (k d, F_z) in the body is the demand's horizontal direction turned by -psi,
    // with the limit along it as the largest k.
    return limit_ == nullptr
               ? 0.f
               : fmaxOf(limit_->maxLateral(atan2Poly(f_xy.y(), f_xy.x()) - in.yaw, -f_ned.z()),
                        0.f);
  }
  // The fixed strategies' attitude depends on the heading alone: the last update's, if it was
  // exactly the prescribed one at this heading (no guard turn, no transition).
  const bool last_is_target = s != AttitudeStrategy::FullPose && have_last_ && !transition_ &&
                              !(guard_angle_ > 0.f) && last_strategy_ == s && last_yaw_ == in.yaw;
  const Quat q = last_is_target ? last_q_ : target(params_, pre_, in, limit_);
  // F(k) = (k d, F_z) with d the demand's horizontal direction, in the body: a + k b.
  const Vec3 a = q.conjugate() * Vec3(0.f, 0.f, f_ned.z());
  const Vec3 b = q.conjugate() * Vec3(f_xy.x() / h, f_xy.y() / h, 0.f);
  const Vec3 fb = a + h * b;
  const float l_max = limit_ == nullptr ? 0.f : limit_->maxLateral(Vec2(fb.x(), fb.y()), -fb.z());
  return fmaxOf(largestScaleWithin(Vec2(a.x(), a.y()), Vec2(b.x(), b.y()), l_max, kInf), 0.f);
}

AttitudeSetpoint AttitudeSetpointGenerator::update(const AttitudeSetpointInput& in) {
  AttitudeSetpoint out;
  if (beyond_hover_) {
    out.flags |= kAttBeyondHover;
  }
  AttitudeSetpointParams p = params_;
  if (!fully_actuated_ && p.strategy != AttitudeStrategy::FullTilt) {
    p.strategy = AttitudeStrategy::FullTilt;
    out.flags |= kAttUnderactuated;
  }
  out.strategy = p.strategy;

  // The guard's context may be "not given" (NaN), but never infinite.
  const bool hold_ok = (in.thrust_hold_ned.allFinite() || in.thrust_hold_ned.hasNaN()) &&
                       (in.acceleration_ned.allFinite() || in.acceleration_ned.hasNaN());
  const bool valid = isFinite(in.thrust_ned) && hold_ok && std::isfinite(in.yaw) &&
                     isUnitQuat(in.q_current) && std::isfinite(in.dt) && in.dt >= 0.f &&
                     (p.strategy != AttitudeStrategy::FullPose || isUnitQuat(in.q_pose));
  if (!valid) {
    out.flags |= kAttInputInvalid;
    if (have_last_) {
      out.q = last_q_;
    } else {
      // Nothing valid yet: level at the current heading (or North).
      float yaw = 0.f;
      if (isUnitQuat(in.q_current)) {
        yaw = eulerFromQuat(in.q_current.normalized()).z();
      }
      out.q = quatFromYaw(yaw);
    }
  } else {
    Quat q_target = target(p, pre_, in, limit_, &out.flags);
    if (p.guard && prescribesAttitude(p.strategy)) {
      q_target = guard(q_target, in, &out.guard_deviation);
      if (guard_engaged_ || out.guard_deviation > 0.f) {
        out.flags |= kAttGuardActive;
      }
    } else {
      guard_angle_ = 0.f;
      guard_engaged_ = false;
    }
    if (have_last_ && p.strategy != last_strategy_) {
      transition_ = true;
    }
    if (!have_last_ || !transition_) {
      out.q = q_target;
    } else {
      out.q = rotateToward(last_q_, q_target, p.switch_rate * in.dt);
      // Done once the setpoint has caught up with the (possibly moving) target.
      if (angleBetween(out.q, q_target) < 1e-4f) {
        transition_ = false;
        out.q = q_target;
      }
    }
    if (transition_) {
      out.flags |= kAttTransition;
    }
    last_q_ = out.q;
    last_yaw_ = in.yaw;
    last_strategy_ = p.strategy;
    have_last_ = true;
  }

  return out;
}

}  // namespace fullact
