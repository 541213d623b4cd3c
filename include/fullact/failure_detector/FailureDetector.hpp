// Rotor failure detector (the motor part of PX4's commander failure detector): the board reports
// which rotors its motor feedback (ESC telemetry, a simulator's failure model) says are gone, and a
// rotor counts as failed once the report has held for FA_FD_DELAY, so a single bad telemetry frame
// does not take a rotor out of the allocation. A rotor that reports healthy again for the same time
// comes back.
#pragma once

#include <cstdint>

#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct FailureDetectorParams {
  float delay{0.1f};  // [s] FA_FD_DELAY: how long a report must hold, [0, 10]

  Result validate() const;
};

void readParams(const ParameterStore& store, FailureDetectorParams& out);

class FailureDetector {
 public:
  Result setParams(const FailureDetectorParams& params);  // refused: previous ones kept
  const FailureDetectorParams& params() const { return params_; }

  // The board's latest report (bit i: rotor i reported failed), taken at the next update().
  void setReported(uint32_t mask) { reported_ = mask; }
  uint32_t reported() const { return reported_; }

  // One step at time_us (monotonic); returns failed().
  uint32_t update(uint64_t time_us);
  uint32_t failed() const { return failed_; }  // the confirmed mask
  void reset();

 private:
  FailureDetectorParams params_{};
  uint64_t delay_us_{100000};
  uint32_t reported_{0};
  uint32_t failed_{0};
  uint32_t pending_{0};        // reported_ as first seen differing from failed_
  uint64_t pending_since_{0};  // [us] when pending_ was first seen
  bool have_pending_{false};
};

Result configure(FailureDetector& module, const ParameterStore& store);

}  // namespace fullact
