// When each loop of the cascade runs: PX4 schedules its modules on work queues at their own rates;
// here one board call per rate-loop period drives them all, and each loop runs when its period has
// elapsed. Phase-locked, so the average rate is exact whatever the call jitter.
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"

namespace fullact {

class LoopTimer {
 public:
  // [Hz], finite and > 0; the period is rounded to whole microseconds.
  Result setRate(float hz);
  uint32_t periodUs() const { return period_us_; }

  // True when due at `now` (early by up to tolerance_us counts as due); *dt receives the time [s]
  // since the last run (one period on the first run after restart()).
  bool due(uint64_t now_us, uint32_t tolerance_us, float* dt);

  // The next call is a first run again (after arming, or a pause).
  void restart() { started_ = false; }

 private:
  uint32_t period_us_{1000};
  uint64_t next_us_{0};
  uint64_t last_us_{0};
  bool started_{false};
};

}  // namespace fullact
