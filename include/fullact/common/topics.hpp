// The messages that pass between modules, named after the PX4 uORB topics they stand for.
// NaN in a setpoint component means "not controlled", as in PX4.
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"

namespace fullact {

// PX4 trajectory_setpoint. `attitude` is FullAct's 6-D extension for the full-pose strategy (NaN
// quaternion = not given); PositionControl ignores it.
struct TrajectorySetpoint {
  Vec3 position{kNaN, kNaN, kNaN};        // [m] NED
  Vec3 velocity{kNaN, kNaN, kNaN};        // [m/s] NED, feed-forward when position is also given
  Vec3 acceleration{kNaN, kNaN, kNaN};    // [m/s^2] NED, feed-forward
  float yaw{kNaN};                        // [rad]
  float yawspeed{kNaN};                   // [rad/s]
  Quat attitude{kNaN, kNaN, kNaN, kNaN};  // body -> NED, full-pose only

  bool hasAttitude() const { return isFinite(attitude) && attitude.norm() > 0.5f; }
};

// The estimate the controller flies on (PX4 vehicle_local_position, vehicle_attitude and
// vehicle_angular_velocity together), NED / FRD.
struct VehicleState {
  Vec3 position{0.f, 0.f, 0.f};     // [m] NED
  Vec3 velocity{0.f, 0.f, 0.f};     // [m/s] NED
  Quat attitude{Quat::Identity()};  // body -> NED
  Vec3 body_rates{0.f, 0.f, 0.f};   // [rad/s] FRD
};

// PX4 vehicle_status.nav_state: what the vehicle flies now (the user's mode, or the failsafe's).
// The values are PX4's, so logs and ground-station code read them as PX4's.
enum class NavState : uint8_t {
  Manual = 0,        // NAVIGATION_STATE_MANUAL: sticks -> tilt (acceleration), throttle -> thrust
  Altctl = 1,        // NAVIGATION_STATE_ALTCTL: sticks -> acceleration, throttle -> climb rate
  Posctl = 2,        // NAVIGATION_STATE_POSCTL: sticks -> velocity, centred: hold position
  AutoMission = 3,   // NAVIGATION_STATE_AUTO_MISSION
  AutoLoiter = 4,    // NAVIGATION_STATE_AUTO_LOITER (Hold)
  AutoRtl = 5,       // NAVIGATION_STATE_AUTO_RTL (Return)
  Acro = 10,         // NAVIGATION_STATE_ACRO (not implemented: refused)
  Offboard = 14,     // NAVIGATION_STATE_OFFBOARD
  Stabilized = 15,   // NAVIGATION_STATE_STAB: as Manual on a multicopter
  AutoTakeoff = 17,  // NAVIGATION_STATE_AUTO_TAKEOFF
  AutoLand = 18,     // NAVIGATION_STATE_AUTO_LAND
};

// Every NavState, in the order above (for tables and tests).
inline constexpr NavState kNavStates[] = {
    NavState::Manual,     NavState::Altctl,      NavState::Posctl,  NavState::AutoMission,
    NavState::AutoLoiter, NavState::AutoRtl,     NavState::Acro,    NavState::Offboard,
    NavState::Stabilized, NavState::AutoTakeoff, NavState::AutoLand};

// PX4 manual_control_setpoint (since v1.14): every stick in [-1, 1]; pitch forward, roll right,
// yaw clockwise and throttle up are positive; a centred throttle asks for no climb in the modes
// that control the altitude. The time stamp [us] is in the time base of FlightController::update().
struct ManualControlSetpoint {
  uint64_t timestamp_us{0};
  float roll{0.f};
  float pitch{0.f};
  float yaw{0.f};
  float throttle{0.f};
};

// PX4 position_setpoint.type: what the auto task does with the point.
enum class SetpointType : uint8_t {
  Idle = 0,      // nothing to fly (on the ground)
  Position = 1,  // fly to the point (a waypoint)
  Loiter = 2,    // fly to the point and hold it; a NaN position: stop where braking ends
  Takeoff = 3,   // climb to the point's altitude above its x/y
  Land = 4,      // fly to the point's x/y (NaN: stop where braking ends), then descend to land;
                 // position.z is the ground's altitude (NaN: unknown)
};

// A takeoff counts as complete once the vehicle is this close below its target altitude.
constexpr float kTakeoffArrivalTolerance = 0.05f;  // [m]

// PX4 position_setpoint: one target of the navigator (local NED).
struct PositionSetpoint {
  bool valid{false};
  SetpointType type{SetpointType::Idle};
  Vec3 position{kNaN, kNaN, kNaN};  // [m]
  float yaw{kNaN};                  // [rad], NaN: keep the heading
  float acceptance_radius{kNaN};    // [m] horizontal
};

// PX4 position_setpoint_triplet: the navigator's previous, current and next targets. `next` is
// valid only when the current point is flown through (no hold time), for the corner speed. `id`
// changes whenever the current target does, so a task can start afresh on a new target.
struct PositionSetpointTriplet {
  PositionSetpoint previous{};
  PositionSetpoint current{};
  PositionSetpoint next{};
  uint32_t id{0};
};

// PX4 home_position (local NED): set where the vehicle arms.
struct HomePosition {
  bool valid{false};
  Vec3 position{0.f, 0.f, 0.f};  // [m]
  float yaw{0.f};                // [rad]
};

// PX4 vehicle_command with the MAVLink command numbers (MAV_CMD), in the library's units: local
// NED metres and radians where MAVLink has global coordinates or degrees (the MAVLink link
// converts). Unused parameters are NaN.
enum class VehicleCommandId : uint16_t {
  NavReturnToLaunch = 20,   // MAV_CMD_NAV_RETURN_TO_LAUNCH
  NavLand = 21,             // MAV_CMD_NAV_LAND: param5..7 x, y (NaN: here), -
  NavTakeoff = 22,          // MAV_CMD_NAV_TAKEOFF: param7 altitude above home [m] (NaN:
                            // MIS_TAKEOFF_ALT)
  DoSetMode = 176,          // MAV_CMD_DO_SET_MODE: param1 base mode (1: custom), param2 PX4 main
                            // mode, param3 PX4 sub mode
  DoReposition = 192,       // MAV_CMD_DO_REPOSITION: param4 yaw [rad] (NaN: keep), param5..7 x, y,
                            // z [m]
  ComponentArmDisarm = 400  // MAV_CMD_COMPONENT_ARM_DISARM: param1 1 arm / 0 disarm, param2 21196
                            // force
};

struct VehicleCommand {
  static constexpr float kForce = 21196.f;  // param2 of ComponentArmDisarm: force (PX4's value)

  VehicleCommandId command{VehicleCommandId::DoSetMode};
  float param1{kNaN};
  float param2{kNaN};
  float param3{kNaN};
  float param4{kNaN};
  float param5{kNaN};
  float param6{kNaN};
  float param7{kNaN};
};

}  // namespace fullact
