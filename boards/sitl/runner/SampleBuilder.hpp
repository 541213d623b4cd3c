// One log tick of a SITL flight: the LogSample (boards/sitl/log) from the plant's truth and the
// controller's output, as every front end logs it.
#pragma once

#include <cstdint>

#include "fullact/flight_controller/FlightController.hpp"
#include "fullact_sim/Simulator.hpp"
#include "log/LogSample.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

static_assert(LogSample::kMaxMotors >= fullact::kMaxRotors,
              "every rotor command must have a motor column in the log");

// What the log takes from the plant: the true state and the environment at the vehicle.
struct PlantTruth {
  sim::State state;
  sim::Vec3d wind{0.0, 0.0, 0.0};           // m/s, NED air velocity
  sim::Vec3d contact_force{0.0, 0.0, 0.0};  // N, NED, walls on the vehicle (last step)
};

PlantTruth truthOf(const sim::Simulator& sim);

// The sample at `time_us`: truth, the controller's setpoints and status from `out`, `state`'s
// in-flight flag, and the waypoint `target` (index `target_index`) as the position setpoint
// (nullptr: none, logged as NaN and index -1).
LogSample buildLogSample(uint64_t time_us, const PlantTruth& truth, FlightState state,
                         const FlightControllerOutput& out, const ScenarioWaypoint* target,
                         int target_index);

}  // namespace fullact::sitl
