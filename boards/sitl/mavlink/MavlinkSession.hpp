// fullact_sitl --mavlink: an open-ended flight of the SITL vehicle, driven from a ground station or
// an offboard API over MAVLink (MavlinkServer), in real time or `speed` times faster. The vehicle
// starts where the scenario says, on the ground and disarmed unless the scenario starts in the air;
// the scenario's environment (wind, walls, failures, noise) applies, its waypoints and timed events
// do not. Logged like a scenario run (flight.csv, flight.ulg, summary.json). Host code.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "SitlVehicle.hpp"
#include "log/Summary.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

struct SessionOptions : SetupOptions {
  std::string out_dir;       // empty: no files
  double speed{1.0};         // simulated seconds per wall second (> 0)
  double duration_s{0.0};    // > 0: end after this much simulated time; 0: until stopped
  uint16_t gcs_port{14550};  // ground-station link: sends there; 0: no such link
  uint16_t api_port{14540};  // offboard API link; 0: none
  const std::atomic<bool>* stop{
      nullptr};  // set (installStopSignals(), StopSignal.hpp) to end cleanly
  // Called once the links are open, with the local ports they send from.
  std::function<void(uint16_t gcs_local, uint16_t api_local)> on_ready;
};

struct SessionResult {
  bool ok{false};
  std::string error;
  Summary summary;
  std::vector<std::string> files;
};

SessionResult runMavlinkSession(const Scenario& scenario, const SessionOptions& options);

}  // namespace fullact::sitl
