// The scenario's time line as a flight mode sees it: waypoints flown in order (each reached within
// its acceptance radius, held, or given up after its timeout), timed parameter changes, and the
// landing after the last waypoint. Knows nothing of the controller or the plant: the front end
// feeds it the time, the true position and whether the controller follows setpoints, and carries
// out what each update returns.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "fullact/position_control/PositionControl.hpp"
#include "fullact_sim/Vehicle.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

// What one update asks of the front end, to be done in this order.
struct SequencerStep {
  // parameterChanges()[changes_begin, changes_end) fell due: apply them in order.
  size_t changes_begin{0};
  size_t changes_end{0};
  const ScenarioWaypoint* activated{nullptr};  // became the active waypoint: fly to it now
  int reached{-1};   // index of the waypoint reached at this update, -1 for none
  bool land{false};  // the last waypoint is done and the scenario lands at the end: land now
};

class Sequencer {
 public:
  Sequencer() = default;
  // The waypoints, parameter changes and land_at_end of a scenario.
  explicit Sequencer(const Scenario& scenario);

  void setWaypoints(std::vector<ScenarioWaypoint> waypoints) { waypoints_ = std::move(waypoints); }
  // Kept in time order (stable: equal times keep their order).
  void setParameterChanges(std::vector<ScenarioParamChange> changes);
  void setLandAtEnd(bool land) { land_at_end_ = land; }

  // `t` [s] must not decrease. `flying`: the controller follows setpoints (FlightState::Flying);
  // waypoints are sequenced only then, parameter changes always. `position` is the true NED
  // position (the scenario's notion of "reached").
  SequencerStep update(double t, const sim::Vec3d& position, bool flying);

  const std::vector<ScenarioWaypoint>& waypoints() const { return waypoints_; }
  const std::vector<ScenarioParamChange>& parameterChanges() const { return changes_; }
  size_t index() const { return index_; }  // waypoint being flown to; waypoints().size() when done
  bool done() const { return index_ >= waypoints_.size(); }
  // The waypoint whose setpoint is in force (after the last one, the last), -1 / nullptr without
  // waypoints. Before the first update in flight it is the first one, not yet sent.
  int targetIndex() const;
  const ScenarioWaypoint* target() const;

 private:
  std::vector<ScenarioWaypoint> waypoints_;
  std::vector<ScenarioParamChange> changes_;
  bool land_at_end_{false};
  size_t index_{0};
  size_t next_change_{0};
  double started_{-1.0};  // s, when the current waypoint became active (-1: not yet)
  double reached_{-1.0};  // s, when it was reached (-1: not yet)
  bool landing_{false};
};

// The controller's setpoint for a waypoint: position, yaw and, for the 6-element form, the
// attitude.
TrajectorySetpoint waypointSetpoint(const ScenarioWaypoint& waypoint);

}  // namespace fullact::sitl
