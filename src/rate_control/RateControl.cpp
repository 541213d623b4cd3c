#include "fullact/rate_control/RateControl.hpp"

namespace fullact {

namespace {
bool nonNegative(const Vec3& v) { return v.allFinite() && (v.array() >= 0.f).all(); }
// Above this rate error the integrator gain fades to zero, so large transients (flips, gusts) do not
// wind it up (PX4 uses the same 400 deg/s).
constexpr float kIntegratorFadeRate = deg2rad(400.f);
}  // namespace

Result RateControl::setPidGains(const Vec3& p, const Vec3& i, const Vec3& d) {
  if (!nonNegative(p) || !nonNegative(i) || !nonNegative(d)) {
    return Result::failure("rate gains must be finite and >= 0");
  }
  gain_p_ = p;
  gain_i_ = i;
  gain_d_ = d;
  return Result::success();
}

Result RateControl::setIntegratorLimit(const Vec3& limit) {
  if (!nonNegative(limit)) {
    return Result::failure("integrator limits must be finite and >= 0");
  }
  lim_int_ = limit;
  for (int i = 0; i < 3; ++i) {
    rate_int_(i) = clampf(rate_int_(i), -lim_int_(i), lim_int_(i));
  }
  return Result::success();
}

Result RateControl::setFeedForwardGain(const Vec3& ff) {
  if (!nonNegative(ff)) {
    return Result::failure("feed-forward gains must be finite and >= 0");
  }
  gain_ff_ = ff;
  return Result::success();
}

Vec3 RateControl::update(const Vec3& rate, const Vec3& rate_sp, const Vec3& angular_accel, float dt,
                         bool landed) {
  if (!rate.allFinite() || !rate_sp.allFinite() || !angular_accel.allFinite() || !std::isfinite(dt)) {
    return Vec3::Zero();
  }
  const Vec3 rate_error = rate_sp - rate;
  // D acts on the measurement (no derivative kick on setpoint steps).
  const Vec3 torque = gain_p_.cwiseProduct(rate_error) + rate_int_ -
                      gain_d_.cwiseProduct(angular_accel) + gain_ff_.cwiseProduct(rate_sp);
  if (!landed && dt > 0.f) {
    updateIntegral(rate_error, dt);
  }
  return torque;
}

void RateControl::updateIntegral(Vec3 rate_error, float dt) {
  for (int i = 0; i < 3; ++i) {
    // Anti-windup: do not integrate further into a direction the allocation cannot produce.
    if (saturation_.positive & (1u << i)) {
      rate_error(i) = std::fmin(rate_error(i), 0.f);
    }
    if (saturation_.negative & (1u << i)) {
      rate_error(i) = std::fmax(rate_error(i), 0.f);
    }
    const float r = rate_error(i) / kIntegratorFadeRate;
    const float i_factor = std::fmax(0.f, 1.f - r * r);
    const float next = rate_int_(i) + i_factor * gain_i_(i) * rate_error(i) * dt;
    if (std::isfinite(next)) {
      rate_int_(i) = clampf(next, -lim_int_(i), lim_int_(i));
    }
  }
}

}  // namespace fullact
