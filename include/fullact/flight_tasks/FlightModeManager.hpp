// Flight mode manager (PX4 flight_mode_manager): the flight tasks, the one that matches the
// navigation state runs, activated from the vehicle's state when it takes over. The three manual
// tasks share one storage (their activation resets all their state; the parameters and sticks are
// carried over), the auto and offboard tasks have their own (they keep state while inactive).
//
//   MANUAL, STABILIZED  FlightTaskManualStabilized
//   ALTCTL              FlightTaskManualAltitude
//   POSCTL              FlightTaskManualPosition
//   AUTO_*              FlightTaskAuto on the navigator's triplet
//   OFFBOARD            the last offboard setpoint as it is (FlightTaskOffboard)
//
// A raw setpoint (FlightController::setSetpoint, for tests and the step-input comparisons) is
// flown as it is in Hold (AUTO_LOITER) instead of the auto task, until it is cleared.
#pragma once

#include <cstdint>
#include <variant>

#include "fullact/flight_tasks/FlightTaskAuto.hpp"
#include "fullact/flight_tasks/FlightTaskManual.hpp"

namespace fullact {

enum class FlightTaskIndex : uint8_t {
  None = 0,
  ManualStabilized = 1,
  ManualAltitude = 2,
  ManualPosition = 3,
  Auto = 4,
  Offboard = 5,
  Raw = 6,  // the raw setpoint in Hold
};
const char* toString(FlightTaskIndex task);

// The task of a navigation state (None for ACRO, which has none).
FlightTaskIndex taskFor(NavState nav_state);

// PX4 FlightTaskOffboard's role: the external setpoint as it is (PX4's NaN rule); with neither yaw
// nor yaw rate given it holds the heading it took over with.
class FlightTaskOffboard {
 public:
  void setSetpoint(const TrajectorySetpoint& setpoint) { setpoint_ = setpoint; }
  const TrajectorySetpoint& setpoint() const { return setpoint_; }
  void activate(const FlightTaskState& state) { yaw_hold_ = state.yaw; }
  TrajectorySetpoint update(const FlightTaskState& state) const;

 private:
  TrajectorySetpoint setpoint_{};
  float yaw_hold_{0.f};
};

class FlightModeManager {
 public:
  Result setParams(const FlightTasksParams& params);  // refused: previous ones kept
  // As the tasks hold them (kept there only).
  FlightTasksParams params() const { return {manualBase().params(), auto_.params()}; }

  void setManualControl(const ManualControlSetpoint& sticks);
  void setOffboardSetpoint(const TrajectorySetpoint& setpoint) { offboard_.setSetpoint(setpoint); }
  void setRawSetpoint(const TrajectorySetpoint& setpoint);
  void clearRawSetpoint() { raw_valid_ = false; }
  bool hasRawSetpoint() const { return raw_valid_; }

  // One position-loop step of dt [s] in `nav_state`.
  TrajectorySetpoint update(float dt, NavState nav_state, const PositionSetpointTriplet& triplet,
                            const FlightTaskState& state);

  // Whether the task of `nav_state` asks to leave the ground (PX4's want_takeoff): the throttle
  // stick above 65 % in the manual modes, an offboard setpoint more than 0.2 m above or climbing
  // faster than 0.3 m/s, a takeoff target in the auto modes.
  bool takeoffRequested(NavState nav_state, const PositionSetpointTriplet& triplet,
                        const FlightTaskState& state) const;

  // The next update() activates its task afresh (after a disarm or a landing).
  void deactivate() { active_ = FlightTaskIndex::None; }
  FlightTaskIndex activeTask() const { return active_; }
  const FlightTaskAuto& autoTask() const { return auto_; }

 private:
  // The manual task held now (its parameters and sticks are those of every manual task).
  FlightTaskManualBase& manualBase();
  const FlightTaskManualBase& manualBase() const;
  // Runs manual task Task, made the held one (with the parameters and sticks) when it starts.
  template <typename Task>
  TrajectorySetpoint runManual(bool start, float dt, const FlightTaskState& state);

  std::variant<FlightTaskManualStabilized, FlightTaskManualAltitude, FlightTaskManualPosition>
      manual_{};
  FlightTaskAuto auto_{};
  FlightTaskOffboard offboard_{};
  TrajectorySetpoint raw_{};
  bool raw_valid_{false};
  FlightTaskIndex active_{FlightTaskIndex::None};
};

Result configure(FlightModeManager& module, const ParameterStore& store);

}  // namespace fullact
