#include "fullact/flight_controller/FlightControllerConfig.hpp"

#include "fullact/flight_controller/FlightController.hpp"

namespace fullact {

Result FlightControllerParams::validate() const {
  // The position and attitude loops run inside rate-loop calls, so they cannot be faster.
  if (!(rate_loop_hz > 0.f) || !(pos_loop_hz > 0.f) || !(att_loop_hz > 0.f) ||
      !std::isfinite(rate_loop_hz) || !std::isfinite(pos_loop_hz) || !std::isfinite(att_loop_hz)) {
    return Result::failure("FA_*_LOOP_HZ: loop rates must be finite and > 0");
  }
  if (!std::isfinite(lat_max)) {
    return Result::failure("FA_LAT_MAX: lateral limit must be finite");
  }
  if (!(veld_cutoff_hz >= 0.f) || !(dgyro_cutoff_hz >= 0.f) || !std::isfinite(veld_cutoff_hz) ||
      !std::isfinite(dgyro_cutoff_hz)) {
    return Result::failure("MPC_VELD_LP, IMU_DGYRO_CUTOFF: filter cutoffs must be >= 0");
  }
  return Result::success();
}

Result FlightControllerConfig::validate() const {
  const Result parts[] = {
      controller.validate(),      position.validate(),         attitude_setpoint.validate(),
      thrust_setpoint.validate(), attitude.validate(),         rate.validate(),
      allocation.validate(),      commander.validate(),        navigator.validate(),
      tasks.validate(),           failure_detector.validate(), failure_flight.validate()};
  for (const Result& r : parts) {
    if (!r) {
      return r;
    }
  }
  return Result::success();
}

void readParams(const ParameterStore& store, FlightControllerParams& out) {
  out.pos_loop_hz = store.getFloat(ParamId::FA_POS_LOOP_HZ);
  out.att_loop_hz = store.getFloat(ParamId::FA_ATT_LOOP_HZ);
  out.rate_loop_hz = store.getFloat(ParamId::FA_RATE_LOOP_HZ);
  out.lat_max = store.getFloat(ParamId::FA_LAT_MAX);
  out.veld_cutoff_hz = store.getFloat(ParamId::MPC_VELD_LP);
  out.dgyro_cutoff_hz = store.getFloat(ParamId::IMU_DGYRO_CUTOFF);
}

void readParams(const ParameterStore& store, FlightControllerConfig& out) {
  readParams(store, out.controller);
  readParams(store, out.position);
  readParams(store, out.attitude_setpoint);
  readParams(store, out.thrust_setpoint);
  readParams(store, out.attitude);
  readParams(store, out.rate);
  readParams(store, out.allocation);
  readParams(store, out.commander);
  readParams(store, out.failure_detector);
  readParams(store, out.failure_flight);
  readParams(store, out.navigator);
  readParams(store, out.tasks);
}

FlightControllerConfig FlightController::config() const {
  FlightControllerConfig c;
  c.controller = controller_params_;
  c.position = position_control_.params();
  c.attitude_setpoint = attitude_generator_.params();
  c.thrust_setpoint = thrust_generator_.params();
  c.attitude = attitude_control_.params();
  c.rate = rate_control_.params();
  c.allocation = {allocator_.method(), ca_priority_};
  c.commander = commander_.params();
  c.failure_detector = failure_detector_.params();
  c.failure_flight = failure_flight_.params();
  c.navigator = navigator_.params();
  c.tasks = modes_.params();
  return c;
}

}  // namespace fullact
