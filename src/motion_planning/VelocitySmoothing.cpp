#include "fullact/motion_planning/VelocitySmoothing.hpp"

namespace fullact {

namespace {

Motion1D constantJerk(const Motion1D& m, float j, float t) {
  Motion1D r;
  r.x = m.x + t * (m.v + t * (0.5f * m.a + t * (j / 6.f)));
  r.v = m.v + t * (m.a + t * (0.5f * j));
  r.a = m.a + t * j;
  return r;
}

float signOf(float v) { return v > 0.f ? 1.f : (v < 0.f ? -1.f : 0.f); }

}  // namespace

JerkProfile planVelocityChange(float a0, float v0, float v_target, float acc_max, float jerk_max) {
  JerkProfile p;
  if (!(acc_max > 0.f) || !(jerk_max > 0.f)) {
    return p;
  }
  const float j = jerk_max;
  // The velocity reached by bringing the acceleration to zero at once decides the direction.
  const float v_settle = v0 + a0 * std::fabs(a0) / (2.f * j);
  const float d = signOf(v_target - v_settle);
  if (d == 0.f) {
    p.jerk[2] = -signOf(a0) * j;
    p.duration[2] = std::fabs(a0) / j;
    return p;
  }
  const float a = d * a0;                // acceleration in direction d
  const float dv = d * (v_target - v0);  // velocity change still to make in direction d
  float peak;
  if (a > acc_max) {
    peak = acc_max;
    p.jerk[0] = -d * j;
    p.duration[0] = (a - acc_max) / j;
  } else {
    // Without a hold the peak satisfies dv = (peak^2 - a^2) / 2J + peak^2 / 2J.
    peak = fminOf(std::sqrt(fmaxOf(j * dv + 0.5f * a * a, 0.f)), acc_max);
    p.jerk[0] = d * j;
    p.duration[0] = fmaxOf(peak - a, 0.f) / j;
  }
  const float dv_ramps = 0.5f * (a + peak) * p.duration[0] + 0.5f * peak * peak / j;
  p.duration[1] = peak > 0.f ? fmaxOf(dv - dv_ramps, 0.f) / peak : 0.f;
  p.jerk[2] = -d * j;
  p.duration[2] = peak / j;
  return p;
}

Motion1D advance(const Motion1D& m, const JerkProfile& profile, float t) {
  Motion1D s = m;
  float left = fmaxOf(t, 0.f);
  for (int i = 0; i < 3; ++i) {
    const float dur = profile.duration[i];
    if (dur <= 0.f) {
      continue;
    }
    if (left < dur) {
      return constantJerk(s, profile.jerk[i], left);
    }
    s = constantJerk(s, profile.jerk[i], dur);
    left -= dur;
  }
  // The profile is over: the acceleration is zero (up to rounding) and the velocity is held.
  s.a = 0.f;
  s.x += s.v * left;
  return s;
}

float profileEnd(const Motion1D& m, const JerkProfile& profile) {
  return advance(m, profile, profile.total()).x;
}

float stoppingDistance(float v, float acc_max, float jerk_max) {
  const JerkProfile p = planVelocityChange(0.f, v, 0.f, acc_max, jerk_max);
  return profileEnd(Motion1D{0.f, v, 0.f}, p);
}

float maxSpeedForDistance(float d, float v_exit, float acc_max, float jerk_max) {
  // Slowing from v to v_exit is symmetric in time, so it covers (v + v_exit) / 2 per second for
  // T = (v - v_exit) / A + A / J (peak A reached) or 2 sqrt((v - v_exit) / J) (not reached).
  const float a = acc_max;
  const float j = jerk_max;
  d = fmaxOf(d, 0.f);
  // With the peak reached, w = v - v_exit solves w^2 / 2A + w (A / 2J + v_exit / A) +
  // v_exit A / J - d = 0.
  const float b = a / (2.f * j) + v_exit / a;
  const float c = v_exit * a / j - d;
  float w = 0.f;
  const float w_sat = a * a / j;  // the smallest change for which the peak is reached
  const float disc = b * b - 2.f * c / a;
  if (disc >= 0.f) {
    w = a * (-b + std::sqrt(disc));
  }
  if (w < w_sat) {
    // Peak not reached: d = (2 v_exit + w) sqrt(w / J); solved by Newton from above.
    w = fminOf(w_sat, std::cbrt(d * d * j));
    for (int k = 0; k < 12; ++k) {
      const float s = std::sqrt(fmaxOf(w, 1e-12f) / j);
      const float f = (2.f * v_exit + w) * s - d;
      const float df = s + (2.f * v_exit + w) / (2.f * j * s);
      w = fmaxOf(w - f / df, 0.f);
    }
  }
  return v_exit + fmaxOf(w, 0.f);
}

float restToRestTime(float d, float v_max, float acc_max, float jerk_max) {
  const float a = acc_max;
  const float j = jerk_max;
  // Time and distance to reach speed v from rest (and, by symmetry, to slow from it).
  auto ramp_time = [a, j](float v) {
    return v >= a * a / j ? v / a + a / j : 2.f * std::sqrt(v / j);
  };
  const float t_v = ramp_time(v_max);
  const float d_v = 0.5f * v_max * t_v;
  if (2.f * d_v <= d) {
    return 2.f * t_v + (d - 2.f * d_v) / v_max;
  }
  // The peak speed is not reached: d = v_p T(v_p).
  float v_p = 0.5f * (-a * a / j + std::sqrt(a * a * a * a / (j * j) + 4.f * a * d));
  if (v_p < a * a / j) {
    v_p = std::cbrt(0.25f * d * d * j);
  }
  return 2.f * ramp_time(v_p);
}

Motion1D approach(const Motion1D& m, float dist, float v_cruise, float v_exit, float acc_max,
                  float jerk_max, float dt) {
  v_exit = fminOf(v_exit, v_cruise);
  const float goal = m.x + dist;
  const JerkProfile cruise = planVelocityChange(m.a, m.v, v_cruise, acc_max, jerk_max);
  const Motion1D ahead = advance(m, cruise, dt);
  auto margin = [&](const Motion1D& s) {
    return goal - profileEnd(s, planVelocityChange(s.a, s.v, v_exit, acc_max, jerk_max));
  };
  const float margin_ahead = margin(ahead);
  if (margin_ahead >= 0.f) {
    return ahead;
  }
  // The switch lies where the margin of "cruise profile until t, then brake" crosses zero; the
  // margin is not linear in t, so the crossing is bracketed (regula falsi, Illinois variant) and
  // the last time with a non-negative margin is taken: at worst a hair early, never late.
  float t_lo = 0.f;
  float m_lo = margin(m);
  float t_hi = dt;
  float m_hi = margin_ahead;
  if (m_lo > 1e-6f * (1.f + std::fabs(goal))) {
    int side = 0;
    for (int i = 0; i < 8; ++i) {
      const float t = (t_lo * m_hi - t_hi * m_lo) / (m_hi - m_lo);
      const float mt = margin(advance(m, cruise, t));
      if (mt >= 0.f) {
        t_lo = t;
        m_lo = mt;
        if (side == -1) m_hi *= 0.5f;
        side = -1;
      } else {
        t_hi = t;
        m_hi = mt;
        if (side == 1) m_lo *= 0.5f;
        side = 1;
      }
    }
  }
  const float t_switch = t_lo;
  const Motion1D s = advance(m, cruise, t_switch);
  return advance(s, planVelocityChange(s.a, s.v, v_exit, acc_max, jerk_max), dt - t_switch);
}

Result VelocitySmoothing::setLimits(float acc_max, float jerk_max) {
  if (!(acc_max > 0.f) || !(jerk_max > 0.f) || !std::isfinite(acc_max) ||
      !std::isfinite(jerk_max)) {
    return Result::failure("velocity smoothing: acceleration and jerk limits must be > 0");
  }
  acc_max_ = acc_max;
  jerk_max_ = jerk_max;
  return Result::success();
}

const Motion1D& VelocitySmoothing::update(float dt, float v_target) {
  if (dt > 0.f && std::isfinite(v_target)) {
    state_ =
        advance(state_, planVelocityChange(state_.a, state_.v, v_target, acc_max_, jerk_max_), dt);
  }
  return state_;
}

}  // namespace fullact
