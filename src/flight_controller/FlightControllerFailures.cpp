// The flight controller's rotor-failure side: the board's motor report through the failure
// detector, and the failed-rotor mask into the airframe, the allocation and the attitude generator
// (docs/control.md, "Rotor failures").
#include "fullact/flight_controller/FlightController.hpp"

namespace fullact {

Result FlightController::setFailedRotors(uint32_t mask) {
  Result r = initialized_ ? airframe_.setFailedRotors(mask)
                          : Result::failure("rotor failure refused: not initialized");
  if (r) {
    r = allocator_.setEffectiveness(airframe_.effectiveness());
    attitude_generator_.setFullyActuated(effectiveness().fullyActuated());
  }
  return r;
}

bool FlightController::updateFailures(uint64_t time_us) {
  if (const uint32_t d = failure_detector_.update(time_us); d != detected_failures_) {
    if (setFailedRotors(d)) detected_failures_ = d;  // (refused: a bit past the rotor count)
  }
  return failedRotors() != 0u;
}

}  // namespace fullact
