// What the MAVLink server asks of the vehicle, in the library's units (local NED metres, radians):
// arming, takeoff, landing, modes by PX4 custom mode, offboard setpoints, sticks, missions. The one
// file that knows how the flight controller takes them, so the server does not change when the
// controller's mode API does.
//
// The controller on this branch has no flight modes yet (arm / takeoff / land and one trajectory
// setpoint). Until it has, this class flies the PX4 modes the link offers on top of that setpoint:
// Hold, Mission, Offboard, Position (sticks as velocities), Return and Reposition. When the
// controller's commander gets PX4's modes, these become pass-throughs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "SitlVehicle.hpp"

namespace fullact::sitl {

// PX4 custom modes (main mode << 16 | sub mode << 24).
namespace px4_mode {
constexpr uint8_t kMainManual = 1, kMainAltctl = 2, kMainPosctl = 3, kMainAuto = 4, kMainAcro = 5,
                  kMainOffboard = 6, kMainStabilized = 7;
constexpr uint8_t kSubTakeoff = 2, kSubLoiter = 3, kSubMission = 4, kSubRtl = 5, kSubLand = 6;
constexpr uint32_t make(uint8_t main, uint8_t sub = 0) {
  return static_cast<uint32_t>(main) << 16 | static_cast<uint32_t>(sub) << 24;
}
}  // namespace px4_mode

// One mission item in local coordinates (the server converts from MISSION_ITEM_INT).
struct LocalMissionItem {
  uint16_t command{16};          // MAV_CMD_NAV_WAYPOINT 16, NAV_LAND 21, NAV_TAKEOFF 22
  Vec3 position{0.f, 0.f, 0.f};  // [m] NED; a NaN component keeps the current one
  float yaw{kNaN};               // [rad], NaN: keep the heading
  float acceptance_radius{0.f};  // [m], <= 0: the default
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
  uint8_t landedState() const;                           // MAV_LANDED_STATE
  uint32_t customMode() const;                           // PX4 custom mode flown now
  int missionCurrent() const { return mission_index_; }  // -1 outside a mission
  const std::vector<LocalMissionItem>& mission() const { return mission_; }
  Vec3 home() const { return home_; }  // where it armed (local NED)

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

  // Once per control step before SitlVehicle::control(), at time `t` [s]: flies the current mode.
  // Returns the index of a mission item reached in this step, else -1.
  int update(double t);

 private:
  enum class Mode : uint8_t { Hold, Mission, Offboard, Posctl, Rtl };
  Vec3 position() const;
  float yaw() const;
  void hold(const Vec3& position, float yaw);
  void startMissionItem();

  SitlVehicle& vehicle_;
  Mode mode_{Mode::Hold};
  Vec3 home_{0.f, 0.f, 0.f};
  std::vector<LocalMissionItem> mission_;
  int mission_index_{-1};
  bool mission_item_started_{false};
  double last_offboard_t_{-1.0};
  TrajectorySetpoint offboard_sp_{};
  double last_manual_t_{-1.0};
  float sticks_[4]{0.f, 0.f, 0.f, 0.f};  // roll, pitch, yaw, throttle
  bool stick_hold_valid_{false};
  Vec3 stick_hold_{0.f, 0.f, 0.f};
  float stick_yaw_{0.f};
  float pending_takeoff_alt_{kNaN};  // [m] above home, flown once the takeoff has ended
  double last_t_{0.0};
};

}  // namespace fullact::sitl
