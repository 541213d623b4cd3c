// Every parameter the flight controller pushes into its modules, read from the store at once, so a
// push is validated as a whole before any of it applies: the controller never flies a mix of old
// and new values, and a ground station can ask whether a change would be accepted before making it
// (FlightController::checkParameters).
#pragma once

#include "fullact/attitude_control/AttitudeControl.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/commander/Commander.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "fullact/failure_detector/FailureDetector.hpp"
#include "fullact/failure_flight/FailureFlight.hpp"
#include "fullact/flight_tasks/FlightModeManager.hpp"
#include "fullact/navigator/Navigator.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/position_control/PositionControl.hpp"
#include "fullact/rate_control/RateControl.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

namespace fullact {

// The controller's own values: loop rates, the lateral limit's source, filters.
struct FlightControllerParams {
  float pos_loop_hz{50.f};      // FA_POS_LOOP_HZ
  float att_loop_hz{250.f};     // FA_ATT_LOOP_HZ
  float rate_loop_hz{1000.f};   // FA_RATE_LOOP_HZ
  float lat_max{-1.f};          // FA_LAT_MAX: >= 0 a constant limit, < 0 the geometry's table
  float veld_cutoff_hz{5.f};    // MPC_VELD_LP: velocity derivative filter
  float dgyro_cutoff_hz{30.f};  // IMU_DGYRO_CUTOFF: angular acceleration filter

  Result validate() const;
};

struct FlightControllerConfig {
  FlightControllerParams controller;
  PositionControlParams position;
  AttitudeSetpointParams attitude_setpoint;
  ThrustSetpointParams thrust_setpoint;
  AttitudeControlParams attitude;
  RateControlParams rate;
  ControlAllocatorParams allocation;
  CommanderParams commander;
  FailureDetectorParams failure_detector;
  FailureFlightParams failure_flight;
  NavigatorParams navigator;
  FlightTasksParams tasks;

  // The first refusal of any part, its message naming the parameter.
  Result validate() const;
};

void readParams(const ParameterStore& store, FlightControllerParams& out);
void readParams(const ParameterStore& store, FlightControllerConfig& out);

}  // namespace fullact
