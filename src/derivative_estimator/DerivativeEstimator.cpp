#include "fullact/derivative_estimator/DerivativeEstimator.hpp"

namespace fullact {

Result DerivativeEstimator::setCutoff(float cutoff_hz) {
  if (!(cutoff_hz >= 0.f) || !std::isfinite(cutoff_hz)) {
    return Result::failure("derivative filter cutoff must be finite and >= 0");
  }
  cutoff_hz_ = cutoff_hz;
  return Result::success();
}

void DerivativeEstimator::reset() {
  primed_ = false;
  derivative_.setZero();
}

const Vec3& DerivativeEstimator::update(float dt, const Vec3& x) {
  if (!x.allFinite()) {
    return derivative_;
  }
  if (primed_ && dt > 0.f) {
    const Vec3 raw = (x - previous_) / dt;
    // First-order low-pass at the cutoff for this step: alpha = dt / (dt + RC).
    const float alpha = cutoff_hz_ > 0.f ? dt / (dt + 1.f / (2.f * kPi * cutoff_hz_)) : 1.f;
    derivative_ += alpha * (raw - derivative_);
  }
  previous_ = x;
  primed_ = true;
  return derivative_;
}

}  // namespace fullact
