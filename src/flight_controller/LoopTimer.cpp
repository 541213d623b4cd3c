#include "fullact/flight_controller/LoopTimer.hpp"

namespace fullact {

Result LoopTimer::setRate(float hz) {
  if (!(hz > 0.f) || !std::isfinite(hz) || 1.0e6f / hz > 4.0e9f) {
    return Result::failure("loop rate must be finite and > 0");
  }
  period_us_ = static_cast<uint32_t>(1.0e6f / hz + 0.5f);
  return Result::success();
}

bool LoopTimer::due(uint64_t now, uint32_t tolerance_us, float* dt) {
  if (!started_) {
    started_ = true;
    last_us_ = now;
    next_us_ = now + period_us_;
    *dt = static_cast<float>(period_us_) * 1e-6f;
    return true;
  }
  if (now + tolerance_us < next_us_) {
    return false;
  }
  *dt = static_cast<float>(now - last_us_) * 1e-6f;
  last_us_ = now;
  next_us_ += period_us_;
  // Far behind (a pause, or a period change): restart the phase instead of catching up.
  if (next_us_ + period_us_ <= now) {
    next_us_ = now + period_us_;
  }
  return true;
}

}  // namespace fullact
