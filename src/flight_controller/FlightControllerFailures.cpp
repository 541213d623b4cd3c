// The flight controller's rotor-failure side: the board's motor report through the failure
// detector, the failed-rotor mask into the airframe, the allocation and the attitude generator,
// and the failure flight over the generators' setpoints (docs/control.md, "Rotor failures").
#include "fullact/flight_controller/FlightController.hpp"

namespace fullact {

Result FlightController::setFailedRotors(uint32_t mask) {
  // First with zero minimums, to find the rotors that zero torque needs stopped (none when the
  // failure flight is off), then with those stopped too and the rotors' own minimums.
  Result r = initialized_ ? airframe_.setFailedRotors(mask, 0.f)
                          : Result::failure("rotor failure refused: not initialized");
  if (r) {
    r = airframe_.setFailedRotors(mask | failure_flight_.rotorsToStop(effectiveness()));
  }
  if (r) {
    r = allocator_.setEffectiveness(airframe_.effectiveness());
    attitude_generator_.setFullyActuated(effectiveness().fullyActuated());
    failed_request_ = mask;
    syncFailureFlight();
  }
  return r;
}

void FlightController::syncFailureFlight() {
  failure_flight_.setEffectiveness(effectiveness());
  if (effectiveness().failedRotors() == 0u) failed_request_ = 0u;  // (a new geometry clears it)
  // The failure flight needs roll and pitch kept first and yaw alone in its level, so that an
  // unattainable yaw sign ends at the edge of the yaw range instead of scaling the torque down.
  allocator_.setPriority(failure_flight_.active() ? AllocationPriority::RollPitchYawThrustLateral
                                                  : ca_priority_);
}

Result FlightController::setFailureFlightParams(const FailureFlightParams& params) {
  const bool changed = params.enabled != failure_flight_.params().enabled;
  Result r = failure_flight_.setParams(params);
  if (r && changed && initialized_ && failed_request_ != 0u) {
    r = setFailedRotors(failed_request_);  // (the stopped rotors follow the mode)
  } else if (r) {
    syncFailureFlight();
  }
  return r;
}

bool FlightController::updateFailures(uint64_t time_us) {
  if (const uint32_t d = failure_detector_.update(time_us); d != detected_failures_) {
    if (setFailedRotors(d)) detected_failures_ = d;  // (refused: a bit past the rotor count)
  }
  return failedRotors() != 0u;
}

void FlightController::flyFailure(const VehicleState& state) {
  const FailureFlightSetpoint sp = failure_flight_.update(thrust_ned_, state.attitude);
  out_.attitude_sp.q = sp.q;
  out_.thrust_sp.thrust_body = sp.thrust_body;
  thrust_body_sp_ = sp.thrust_body;
  yawspeed_sp_ = 0.f;  // the heading is given up (until the next position update sets it again)
}

}  // namespace fullact
