// The scenario's inputs to the flight modes, as a ground station, a pilot and an offboard computer
// give them: the mission made from the waypoints (`mission: true`), the sticks and offboard time
// lines (sent at their rates, stamped with the simulated time) and the timed mode requests. Knows
// the controller's public API only (what the MAVLink link calls).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fullact/flight_controller/FlightController.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

// The mission of a scenario: a takeoff item when it starts on the ground with takeoff_alt_m > 0,
// one waypoint item per waypoint, a landing item when land_at_end. `first_waypoint` is the item
// index of waypoint 0. false with `why` when the scenario has too many waypoints.
[[nodiscard]] bool missionOf(const Scenario& scenario, std::vector<MissionItem>& items,
                             size_t& first_waypoint, std::string& why);

// The navigation state of a `mode_changes[].mode` word; false for an unknown word.
[[nodiscard]] bool navStateOf(const std::string& word, NavState& out);

class ModeInputs {
 public:
  static constexpr uint64_t kSticksPeriodUs = 20000;  // the sticks at 50 Hz

  explicit ModeInputs(const Scenario& scenario);

  // After launch: uploads the mission and selects AUTO_MISSION when the scenario flies one.
  [[nodiscard]] bool start(FlightController& fc, std::string& why);

  // Every controller step, before update(): sends what is due at `t_us`. A refused mode request
  // appends "t = ... s: <reason>" to `notes`.
  void update(uint64_t t_us, FlightController& fc, std::vector<std::string>& notes);

  // The waypoint a mission item is (-1 for the takeoff and landing items).
  int waypointOfItem(int item) const;

 private:
  const Scenario& sc_;
  size_t first_waypoint_{0};
  size_t sticks_next_{0};
  size_t offboard_next_{0};
  size_t mode_next_{0};
  const ScenarioSticks* sticks_{nullptr};
  const ScenarioOffboard* offboard_{nullptr};
  uint64_t sticks_sent_us_{0};
  uint64_t offboard_sent_us_{0};
  bool sticks_ever_{false};
  bool offboard_ever_{false};
};

}  // namespace fullact::sitl
