#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

namespace fullact {

namespace {

// Rounding allowance when deciding feasibility: a demand the minimum-tilt strategy puts exactly on
// the limit must not be rescaled because of the last bit.
constexpr float kRelTol = 1e-5f;

Vec2 lateralOf(const Vec3& v) { return Vec2(v.x(), v.y()); }

float limitAt(const LateralThrustLimit* limit, const Vec3& body) {
  return limit == nullptr ? 0.f : limit->maxLateral(lateralOf(body), -body.z());
}

bool fits(const Vec3& body, float l_max, float rel_tol = kRelTol) {
  return lateralOf(body).norm() <= l_max * (1.f + rel_tol) + 1e-7f;
}

// A table limit is an interpolation of start-up LPs on a 5 deg grid: settling its fixed point
// closer than 0.1 % buys nothing and costs table look-ups.
constexpr float kTableRelTol = 1e-3f;

// The same, looking the limit up only when there is lateral thrust to check.
bool fitsLimit(const Vec3& body, const LateralThrustLimit* limit, float rel_tol = kRelTol) {
  return lateralOf(body).squaredNorm() < 1e-14f || fits(body, limitAt(limit, body), rel_tol);
}

// Largest s in [0, 1] with |b + s d| <= l_max (b, d: lateral parts). The set of such s is the
// interval between the roots of |b + s d|^2 = l_max^2; false when it misses [0, 1].
bool upperScale(const Vec2& b, const Vec2& d, float l_max, float& s) {
  const float a = d.squaredNorm();
  if (a < 1e-12f) {
    s = 1.f;
    return fits(Vec3(b.x(), b.y(), 0.f), l_max);
  }
  const float half_b = b.dot(d);
  // Roots for the exact limit; only a tangent miss within rounding is retried with the tolerance.
  float l = l_max;
  float disc = half_b * half_b - a * (b.squaredNorm() - l * l);
  if (disc < 0.f) {
    l = l_max * (1.f + kRelTol) + 1e-7f;
    disc = half_b * half_b - a * (b.squaredNorm() - l * l);
    if (disc < 0.f) {
      return false;
    }
  }
  const float root = std::sqrt(disc);
  const float s_lo = (-half_b - root) / a;
  const float s_hi = (-half_b + root) / a;
  if (s_hi < -kRelTol || s_lo > 1.f) {
    return false;
  }
  s = clampf(s_hi, 0.f, 1.f);
  return true;
}

// base + s * delta with the largest s in [0, 1] whose lateral part fits the limit. Both methods
// reduce to this: Method 1 keeps base = vertical part, Method 2 keeps base = hover thrust. A
// direction and thrust dependent limit is re-evaluated at the candidate until it settles, then
// checked. l_full: the limit already looked up for base + delta, the unbounded demand.
Vec3 boundedSum(const Vec3& base, const Vec3& delta, const LateralThrustLimit* limit, float l_full,
                uint16_t& flags, float& l_used) {
  const Vec2 b = lateralOf(base);
  const Vec2 d = lateralOf(delta);
  float s = 0.f;
  float l_max = l_full;
  bool ok = upperScale(b, d, l_max, s);
  if (limit != nullptr && limit->isTable() && ok) {
    // The limit depends on where the candidate points: re-solve with the limit found there until
    // the candidate fits (one or two passes, the table is smooth), else bisect toward the base.
    bool settled = false;
    for (int i = 0; i < 3 && ok && !settled; ++i) {
      l_max = limitAt(limit, base + s * delta);
      settled = fits(base + s * delta, l_max, kTableRelTol);
      if (!settled) {
        // Aim a little inside the limit found there, so that the next look-up usually settles.
        ok = upperScale(b, d, l_max * (1.f - 0.5f * kTableRelTol), s);
      }
    }
    if (settled) {
      l_used = l_max;
      return base + s * delta;
    }
    if (!settled) {
      ok = fitsLimit(base, limit);
      float lo = 0.f;
      for (int i = 0; i < 12 && ok; ++i) {
        const float mid = 0.5f * (lo + s);
        (fitsLimit(base + mid * delta, limit, kTableRelTol) ? lo : s) = mid;
      }
      s = lo;
    }
  } else if (limit != nullptr && limit->isTable() && fitsLimit(base, limit)) {
    ok = true;  // no scale in (0, 1] fits, the base alone does
    s = 0.f;
  }
  if (!ok) {
    // No scale keeps the method's promise: even the part it keeps (vertical thrust / hover) is
    // beyond the limit at this tilt. Take the scale with the least lateral thrust and clip that.
    flags |= kThrBaselineInfeasible;
    const float a = d.squaredNorm();
    s = a > 1e-12f ? clampf(-b.dot(d) / a, 0.f, 1.f) : 0.f;
    Vec3 v = base + s * delta;
    l_max = limitAt(limit, v);
    const float n = lateralOf(v).norm();
    const float k = n > l_max ? l_max / n : 1.f;
    v.x() *= k;
    v.y() *= k;
    l_used = l_max;
    return v;
  }
  const Vec3 v = base + s * delta;
  l_used = (limit != nullptr && limit->isTable()) ? limitAt(limit, v) : l_max;  // rare paths only
  return v;
}

}  // namespace

const char* toString(ThrustStrategy s) {
  static constexpr const char* kNames[] = {"rotate", "keep_vertical", "keep_direction"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == kThrustStrategyCount, "one name each");
  return enumName(kNames, static_cast<int>(s));
}

Result ThrustSetpointParams::validate() const {
  if (static_cast<int>(strategy) >= kThrustStrategyCount) {
    return Result::failure("FA_THR_MODE: unknown thrust strategy (valid 0..2)");
  }
  if (projection != ProjectionAxes::Setpoint && projection != ProjectionAxes::Current) {
    return Result::failure("FA_PROJ_AXES: must be 0 (setpoint) or 1 (current)");
  }
  if (!std::isfinite(hover_thrust) || hover_thrust <= 0.f || hover_thrust > 1.f) {
    return Result::failure("MPC_THR_HOVER: hover thrust must be within (0, 1]");
  }
  return Result::success();
}

Result ThrustSetpointGenerator::setParams(const ThrustSetpointParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

ThrustSetpoint ThrustSetpointGenerator::compute(const ThrustSetpointParams& p,
                                                const Vec3& thrust_ned, const Quat& q_projection,
                                                const LateralThrustLimit* limit) {
  ThrustSetpoint out;
  out.strategy = p.strategy;
  const Mat3 r_bi = q_projection.normalized().toRotationMatrix().transpose();
  const Vec3 full = r_bi * thrust_ned;  // F_sp^B = R_BI F_des^I
  float l_max = limitAt(limit, full);

  if (p.strategy == ThrustStrategy::RotateOnly || fits(full, l_max)) {
    out.thrust_body = full;
    if (!fits(full, l_max)) {
      out.flags |= kThrLateralExceeded;
    }
  } else if (p.strategy == ThrustStrategy::KeepVertical) {
    // Method 1: F_ver^B keeps its lateral share, F_hor^B is scaled into what remains (F'_lmax).
    const Vec3 f_ver = r_bi.col(2) * thrust_ned.z();
    out.thrust_body = boundedSum(f_ver, full - f_ver, limit, l_max, out.flags, l_max);
    out.flags |= kThrLateralBounded;
  } else {
    // Method 2: hover thrust F_hov^B is the zero-acceleration baseline; F_des - F_hov is scaled as
    // a whole, so the direction of the commanded acceleration is kept. Below hover the same
    // baseline is used (the paper leaves this case open; docs/strategies.md explains the choice).
    const Vec3 f_hov = r_bi.col(2) * (-p.hover_thrust);
    out.thrust_body = boundedSum(f_hov, full - f_hov, limit, l_max, out.flags, l_max);
    out.flags |= kThrLateralBounded;
  }
  out.lateral = lateralOf(out.thrust_body).norm();
  out.lateral_limit = l_max;
  out.margin = l_max - out.lateral;
  return out;
}

ThrustSetpoint ThrustSetpointGenerator::update(const Vec3& thrust_ned, const Quat& q_setpoint,
                                               const Quat& q_current) {
  const Quat& q_proj = params_.projection == ProjectionAxes::Current ? q_current : q_setpoint;
  const float n = q_proj.squaredNorm();
  if (!isFinite(thrust_ned) || !isFinite(q_proj) || !(n > 0.25f && n < 4.f)) {
    ThrustSetpoint held = last_;
    if (!have_last_) {
      held = ThrustSetpoint{};
      held.thrust_body = Vec3(0.f, 0.f, -params_.hover_thrust);  // level hover until valid input
      held.strategy = params_.strategy;
    }
    held.flags = kThrInputInvalid;
    return held;
  }
  last_ = compute(params_, thrust_ned, q_proj, limit_);
  have_last_ = true;
  return last_;
}

void ThrustSetpointGenerator::reset() {
  have_last_ = false;
  last_ = ThrustSetpoint{};
}

}  // namespace fullact
