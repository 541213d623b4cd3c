#include "fullact/flight_tasks/FlightModeManager.hpp"

namespace fullact {

const char* toString(FlightTaskIndex task) {
  static constexpr const char* kNames[] = {
      "none", "manual_stabilized", "manual_altitude", "manual_position", "auto", "offboard", "raw"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(FlightTaskIndex::Raw) + 1,
                "one name per task");
  return enumName(kNames, static_cast<int>(task));
}

FlightTaskIndex taskFor(NavState nav_state) {
  switch (nav_state) {
    case NavState::Manual:
    case NavState::Stabilized: return FlightTaskIndex::ManualStabilized;
    case NavState::Altctl: return FlightTaskIndex::ManualAltitude;
    case NavState::Posctl: return FlightTaskIndex::ManualPosition;
    case NavState::AutoMission:
    case NavState::AutoLoiter:
    case NavState::AutoRtl:
    case NavState::AutoTakeoff:
    case NavState::AutoLand: return FlightTaskIndex::Auto;
    case NavState::Offboard: return FlightTaskIndex::Offboard;
    case NavState::Acro:
    default: return FlightTaskIndex::None;
  }
}

TrajectorySetpoint FlightTaskOffboard::update(const FlightTaskState&) const {
  TrajectorySetpoint sp = setpoint_;
  if (!std::isfinite(sp.yaw) && !std::isfinite(sp.yawspeed)) {
    sp.yaw = yaw_hold_;
  }
  return sp;
}

Result FlightModeManager::setParams(const FlightTasksParams& params) {
  Result r = params.validate();
  if (!r) {
    return r;
  }
  r = manualBase().setParams(params.manual);
  return r ? auto_.setParams(params.autos) : r;
}

FlightTaskManualBase& FlightModeManager::manualBase() {
  if (auto* t = std::get_if<FlightTaskManualPosition>(&manual_)) return *t;
  if (auto* t = std::get_if<FlightTaskManualAltitude>(&manual_)) return *t;
  return *std::get_if<FlightTaskManualStabilized>(&manual_);
}

const FlightTaskManualBase& FlightModeManager::manualBase() const {
  if (const auto* t = std::get_if<FlightTaskManualPosition>(&manual_)) return *t;
  if (const auto* t = std::get_if<FlightTaskManualAltitude>(&manual_)) return *t;
  return *std::get_if<FlightTaskManualStabilized>(&manual_);  // (never valueless: no exceptions)
}

template <typename Task>
TrajectorySetpoint FlightModeManager::runManual(bool start, float dt,
                                                const FlightTaskState& state) {
  if (start && !std::holds_alternative<Task>(manual_)) {
    const ManualTaskParams params = manualBase().params();
    const ManualControlSetpoint sticks = manualBase().sticks();
    Task& task = manual_.template emplace<Task>();
    (void)task.setParams(params);  // (accepted before)
    task.setSticks(sticks);
  }
  Task& task = *std::get_if<Task>(&manual_);
  if (start) task.activate(state);
  return task.update(dt, state);
}

void FlightModeManager::setManualControl(const ManualControlSetpoint& sticks) {
  manualBase().setSticks(sticks);
}

void FlightModeManager::setRawSetpoint(const TrajectorySetpoint& setpoint) {
  raw_ = setpoint;
  raw_valid_ = true;
}

TrajectorySetpoint FlightModeManager::update(float dt, NavState nav_state,
                                             const PositionSetpointTriplet& triplet,
                                             const FlightTaskState& state) {
  FlightTaskIndex task = taskFor(nav_state);
  if (task == FlightTaskIndex::Auto && nav_state == NavState::AutoLoiter && raw_valid_) {
    task = FlightTaskIndex::Raw;
  }
  const bool start = task != active_;
  active_ = task;
  switch (task) {
    case FlightTaskIndex::ManualStabilized:
      return runManual<FlightTaskManualStabilized>(start, dt, state);
    case FlightTaskIndex::ManualAltitude:
      return runManual<FlightTaskManualAltitude>(start, dt, state);
    case FlightTaskIndex::ManualPosition:
      return runManual<FlightTaskManualPosition>(start, dt, state);
    case FlightTaskIndex::Auto:
      if (start) auto_.activate(state);
      auto_.setTriplet(triplet);
      return auto_.update(dt, state);
    case FlightTaskIndex::Offboard:
      if (start) offboard_.activate(state);
      return offboard_.update(state);
    case FlightTaskIndex::Raw: return raw_;
    case FlightTaskIndex::None:
    default: {
      TrajectorySetpoint stop;  // no task: stop (the commander refuses the modes without one)
      stop.velocity.setZero();
      stop.yaw = state.yaw;
      return stop;
    }
  }
}

bool FlightModeManager::takeoffRequested(NavState nav_state, const PositionSetpointTriplet& triplet,
                                         const FlightTaskState& state) const {
  switch (taskFor(nav_state)) {
    case FlightTaskIndex::ManualStabilized:
    case FlightTaskIndex::ManualAltitude:
    case FlightTaskIndex::ManualPosition: return manualBase().sticks().throttle > 0.3f;
    case FlightTaskIndex::Offboard: {
      const TrajectorySetpoint& sp = offboard_.setpoint();
      return (std::isfinite(sp.position.z()) && sp.position.z() < state.position.z() - 0.2f) ||
             (std::isfinite(sp.velocity.z()) && sp.velocity.z() < -0.3f) ||
             (std::isfinite(sp.acceleration.z()) && sp.acceleration.z() < -0.5f);
    }
    case FlightTaskIndex::Auto:
      return triplet.current.valid && triplet.current.type == SetpointType::Takeoff;
    case FlightTaskIndex::Raw:
    case FlightTaskIndex::None:
    default: return false;
  }
}

}  // namespace fullact
