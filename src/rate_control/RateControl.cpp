#include "fullact/rate_control/RateControl.hpp"

namespace fullact {

namespace {
// Above this rate error the integrator gain fades to zero, so large transients (flips, gusts) do
// not wind it up (PX4 uses the same 400 deg/s).
constexpr float kIntegratorFadeRate = deg2rad(400.f);
}  // namespace

Result RateControlParams::validate() const {
  if (!nonNegativeFinite(gain_p) || !nonNegativeFinite(gain_i) || !nonNegativeFinite(gain_d)) {
    return Result::failure("MC_*RATE_P/I/D, MC_*RATE_K: rate gains must be finite and >= 0");
  }
  if (!nonNegativeFinite(int_lim)) {
    return Result::failure("MC_*_INT_LIM: integrator limits must be finite and >= 0");
  }
  if (!nonNegativeFinite(gain_ff)) {
    return Result::failure("MC_*RATE_FF: feed-forward gains must be finite and >= 0");
  }
  return Result::success();
}

Result RateControl::setParams(const RateControlParams& params) {
  const Result r = params.validate();
  if (!r) {
    return r;
  }
  params_ = params;
  for (int k = 0; k < 3; ++k) {
    rate_int_(k) = clampf(rate_int_(k), -params_.int_lim(k), params_.int_lim(k));
  }
  return Result::success();
}

Result RateControl::setPidGains(const Vec3& p, const Vec3& i, const Vec3& d) {
  RateControlParams n = params_;
  n.gain_p = p;
  n.gain_i = i;
  n.gain_d = d;
  return setParams(n);
}

Result RateControl::setIntegratorLimit(const Vec3& limit) {
  RateControlParams n = params_;
  n.int_lim = limit;
  return setParams(n);
}

Result RateControl::setFeedForwardGain(const Vec3& ff) {
  RateControlParams n = params_;
  n.gain_ff = ff;
  return setParams(n);
}

Vec3 RateControl::update(const Vec3& rate, const Vec3& rate_sp, const Vec3& angular_accel, float dt,
                         bool landed) {
  if (!rate.allFinite() || !rate_sp.allFinite() || !angular_accel.allFinite() ||
      !std::isfinite(dt)) {
    return Vec3::Zero();
  }
  const Vec3 rate_error = rate_sp - rate;
  // D acts on the measurement (no derivative kick on setpoint steps).
  const Vec3 torque = params_.gain_p.cwiseProduct(rate_error) + rate_int_ -
                      params_.gain_d.cwiseProduct(angular_accel) +
                      params_.gain_ff.cwiseProduct(rate_sp);
  if (!landed && dt > 0.f) {
    updateIntegral(rate_error, dt);
  }
  return torque;
}

void RateControl::updateIntegral(Vec3 rate_error, float dt) {
  for (int i = 0; i < 3; ++i) {
    // Anti-windup: do not integrate further into a direction the allocation cannot produce.
    if (saturation_.positive & (1u << i)) {
      rate_error(i) = fminOf(rate_error(i), 0.f);
    }
    if (saturation_.negative & (1u << i)) {
      rate_error(i) = fmaxOf(rate_error(i), 0.f);
    }
    const float r = rate_error(i) / kIntegratorFadeRate;
    const float i_factor = fmaxOf(0.f, 1.f - r * r);
    const float next = rate_int_(i) + i_factor * params_.gain_i(i) * rate_error(i) * dt;
    if (std::isfinite(next)) {
      rate_int_(i) = clampf(next, -params_.int_lim(i), params_.int_lim(i));
    }
  }
}

}  // namespace fullact
