#include "fullact/failure_detector/FailureDetector.hpp"

#include <cmath>

namespace fullact {

Result FailureDetectorParams::validate() const {
  if (!(std::isfinite(delay) && delay >= 0.f && delay <= 10.f)) {
    return Result::failure("FA_FD_DELAY out of range [0, 10] s");
  }
  return Result::success();
}

Result FailureDetector::setParams(const FailureDetectorParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
    // In whole microseconds once here, so update() compares integers only.
    delay_us_ = static_cast<uint64_t>(std::lround(params.delay * 1e6f));
  }
  return r;
}

uint32_t FailureDetector::update(uint64_t time_us) {
  if (reported_ == failed_) {
    have_pending_ = false;
    return failed_;
  }
  // A report that changes while pending restarts the wait: only a report that has held counts.
  if (!have_pending_ || reported_ != pending_ || time_us < pending_since_) {
    pending_ = reported_;
    pending_since_ = time_us;
    have_pending_ = true;
  }
  if (time_us - pending_since_ >= delay_us_) {
    failed_ = pending_;
    have_pending_ = false;
  }
  return failed_;
}

void FailureDetector::reset() {
  reported_ = 0;
  failed_ = 0;
  have_pending_ = false;
}

}  // namespace fullact
