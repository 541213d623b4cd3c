// The flight controller's mode side: the entry points for a ground station, a pilot and a
// simulation (vehicle commands, sticks, offboard setpoints, the mission, the raw setpoint), each
// passed to the module that decides (Commander, Navigator, FlightModeManager), and the status the
// output reports. FlightController.cpp has the schedule.
#include "fullact/flight_controller/FlightController.hpp"

namespace fullact {

Result FlightController::command(const VehicleCommand& cmd) {
  const bool arming = cmd.command == VehicleCommandId::ComponentArmDisarm && cmd.param1 == 1.f;
  if (arming && !initialized_) {
    return Result::failure("arm refused: flight controller not initialized");
  }
  const bool was_armed = commander_.armed();
  const Result r = commander_.handleCommand(cmd);
  if (!r) {
    return r;
  }
  navigator_.handleCommand(cmd);
  modes_.clearRawSetpoint();
  if (!was_armed && commander_.armed()) {
    resetControllers();
  } else if (was_armed && !commander_.armed()) {
    disarm();
  }
  return r;
}

Result FlightController::arm() { return command(vehicle_command::arm()); }

Result FlightController::takeoff() { return command(vehicle_command::takeoff()); }
Result FlightController::land() { return command(vehicle_command::land()); }
Result FlightController::startInAir(const VehicleState& state) {
  return commander_.startInAir(state);
}

void FlightController::setManualControl(const ManualControlSetpoint& sticks) {
  commander_.manualControlReceived(sticks);
  modes_.setManualControl(sticks);
}

void FlightController::setOffboardSetpoint(const TrajectorySetpoint& setpoint, uint64_t time_us) {
  commander_.offboardSetpointReceived(time_us);
  modes_.setOffboardSetpoint(setpoint);
}

Result FlightController::setMission(const MissionItem* items, size_t count) {
  const Result r = navigator_.setMission(items, count);
  commander_.setMissionValid(navigator_.mission().valid());
  return r;
}

void FlightController::clearMission() {
  navigator_.clearMission();
  commander_.setMissionValid(false);
}

void FlightController::setSetpoint(const TrajectorySetpoint& setpoint) {
  modes_.setRawSetpoint(setpoint);
  const NavState m = commander_.navState();
  if (commander_.inAir() && m != NavState::AutoTakeoff && m != NavState::AutoLoiter) {
    (void)commander_.setMode(NavState::AutoLoiter);  // Hold needs nothing
  }
}

FlightState FlightController::state() const {
  return commander_.flightState(navigator_.triplet().current.type);
}

NavigatorInput FlightController::navigatorInput(const VehicleState& state, float yaw) const {
  NavigatorInput in;
  in.time_us = now_us_;
  in.nav_state = commander_.navState();
  in.position = state.position;
  in.yaw = yaw;
  in.landed = commander_.landed();
  in.home = commander_.home();
  return in;
}

void FlightController::publishStatus() {
  const VehicleStatus& v = commander_.status();
  out_.state = state();
  out_.nav_state = v.nav_state;
  out_.custom_mode = px4CustomMode(v.nav_state);
  out_.failsafe = v.failsafe;
  out_.mission_current = navigator_.missionCurrent();
  out_.mission_reached = navigator_.missionReached();
}

void FlightController::updateCommander(uint64_t time_us, const VehicleState& state) {
  now_us_ = time_us;
  const bool was_armed = commander_.armed();
  commander_.update(time_us, state);  // failsafes act on the ground too
  if (was_armed && !commander_.armed()) {
    disarm();
  }
}

bool FlightController::idleOnGround(const VehicleState& state) {
  const float yaw = yawFromQuat(state.attitude);
  const PositionSetpointTriplet& targets = navigator_.update(navigatorInput(state, yaw));
  if (modes_.takeoffRequested(commander_.navState(), targets,
                              FlightTaskState{state.position, state.velocity, yaw})) {
    commander_.takeoffStarted();
    return false;
  }
  idleOutput(false);
  publishStatus();
  return true;
}

}  // namespace fullact
