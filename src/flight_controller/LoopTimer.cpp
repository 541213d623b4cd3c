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
  // (A 32-bit difference converts in one instruction on the Cortex-M4F, a 64-bit one is a library
  // call; the same value below 71 minutes.)
  const uint64_t elapsed = now - last_us_;
  *dt = (elapsed <= UINT32_MAX ? static_cast<float>(static_cast<uint32_t>(elapsed))
                               : static_cast<float>(elapsed)) *
        1e-6f;
  last_us_ = now;
  next_us_ += period_us_;
  // Far behind (a pause, or a period change): restart the phase instead of catching up.
  if (next_us_ + period_us_ <= now) {
    next_us_ = now + period_us_;
  }
  return true;
}

}  // namespace fullact
