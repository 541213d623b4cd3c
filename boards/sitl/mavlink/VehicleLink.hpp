// What the MAVLink server asks of the vehicle, in the library's units (local NED metres, radians):
// arming, takeoff, landing, modes by PX4 custom mode, offboard setpoints, sticks, missions. The one
// file that knows the flight controller's mode interface (FlightController::command(),
// setOffboardSetpoint(), setManualControl(), setMission(); docs/modes.md), so the server does not
// change when that interface does. The controller's commander decides; this class only converts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "SitlVehicle.hpp"

namespace fullact::sitl {

// One mission item in local coordinates (the server converts from MISSION_ITEM_INT).
struct LocalMissionItem {
  uint16_t command{16};          // MAV_CMD_NAV_WAYPOINT 16, NAV_LAND 21, NAV_TAKEOFF 22
  Vec3 position{0.f, 0.f, 0.f};  // [m] NED; a NaN component keeps the current one
  float yaw{kNaN};               // [rad], NaN: keep the heading
  float acceptance_radius{0.f};  // [m], <= 0: the default (NAV_ACC_RAD)
  float hold_time{0.f};          // [s] at a waypoint once reached
};

// A result in the host idiom, with the MAVLink answer it maps to.
struct LinkResult {
  bool ok{false};
  std::string why;  // reason of a refusal
  static LinkResult accepted() { return {true, ""}; }
  static LinkResult refused(std::string reason) { return {false, std::move(reason)}; }
};

class VehicleLink {
 public:
  explicit VehicleLink(SitlVehicle& vehicle) : vehicle_(vehicle) {}

  // ---- state, for telemetry -----------------------------------------------------------------
  bool armed() const;
  uint8_t landedState() const;  // MAV_LANDED_STATE
  uint32_t customMode() const;  // PX4 custom mode flown now
  int missionCurrent() const;   // -1 without a mission
  Vec3 home() const;            // where it armed (local NED); before that, where it is

  // ---- requests -------------------------------------------------------------------------------
  LinkResult arm();
  LinkResult disarm(bool force);
  LinkResult takeoff(float altitude_above_home);  // NaN: MIS_TAKEOFF_ALT
  LinkResult land();
  LinkResult returnToLaunch();
  LinkResult reposition(const Vec3& position, float yaw);  // NaN components: keep
  LinkResult setMode(uint32_t custom_mode);
  // An offboard setpoint (PX4 trajectory_setpoint; attitude for full-pose), at time `t` [s].
  void offboardSetpoint(const TrajectorySetpoint& setpoint, double t);
  // Where an attitude-only offboard setpoint holds the vehicle: the last offboard position, else
  // where the vehicle is.
  Vec3 offboardHoldPosition() const;
  // Sticks in [-1, 1] (PX4 manual_control_setpoint: throttle centred 0) at time `t`.
  void manualControl(float roll, float pitch, float yaw, float throttle, double t);
  LinkResult setMission(const std::vector<LocalMissionItem>& items);
  void clearMission();

  // Once per control step before SitlVehicle::control(), at time `t` [s]. Returns the index of a
  // mission item reached since the last call, else -1.
  int update(double t);

 private:
  Vec3 position() const;
  uint64_t timeUs(double t) const;

  SitlVehicle& vehicle_;
  int last_reached_{-1};
  double last_offboard_t_{-1.0};
  TrajectorySetpoint offboard_sp_{};
};

}  // namespace fullact::sitl
