// The commander (PX4 commander, the parts a fully-actuated multirotor without GPS needs): the
// arming state, the navigation state (PX4's main modes and AUTO sub-modes, NavState), mode
// requests accepted or refused with a reason, vehicle commands, home, link-loss failsafes and
// auto-disarm after landing.
//
// Modes and what they need (PX4 mode_requirements):
//   MANUAL, STABILIZED, ALTCTL, POSCTL  manual control input, not older than COM_RC_LOSS_T
//   AUTO_MISSION                        a mission
//   AUTO_RTL                            a home position (set at arming); prevents arming
//   AUTO_LAND                           -; prevents arming
//   AUTO_LOITER, AUTO_TAKEOFF           -
//   OFFBOARD                            a setpoint stream faster than 2 Hz (the last two setpoints
//                                       less than 0.5 s apart, the last less than 0.5 s old)
//   ACRO                                refused: not implemented (no rate setpoint path)
// A mode whose requirements are met can be selected armed or disarmed, on the ground or in the
// air (a request is the same from every mode). The flight phase follows from the mode: armed on the
// ground the rotors idle until the flight task asks to take off (FlightModeManager).
//
// Failsafes (PX4's, with the action the issue asks for): in a manual mode, no manual control for
// COM_RC_LOSS_T; in OFFBOARD, no setpoint for COM_OF_LOSS_T. Then the vehicle holds (AUTO_LOITER)
// for COM_FAIL_ACT_T and lands (AUTO_LAND); on the ground it disarms. A mode request the
// requirements allow ends the failsafe (the operator takes over); the selected mode stays the
// user's (status().user_nav_state) while the failsafe flies another.
//
// Vehicle commands (VehicleCommand, MAV_CMD numbers): ARM_DISARM (disarming in the air needs the
// force value), NAV_TAKEOFF (armed), NAV_LAND, NAV_RETURN_TO_LAUNCH and DO_REPOSITION (in the air),
// DO_SET_MODE with a PX4 custom mode.
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/land_detector/LandDetector.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

// The flight phase, derived from the arming state, the navigation state and the navigator's target.
enum class FlightState : uint8_t { Disarmed = 0, Armed = 1, Takeoff = 2, Flying = 3, Landing = 4 };
const char* toString(FlightState s);

// PX4's nav_state names in lower case ("posctl", "auto_mission", ...).
const char* toString(NavState s);

enum class FailsafeReason : uint8_t { None = 0, ManualControlLost = 1, OffboardLost = 2 };
const char* toString(FailsafeReason r);

// PX4's MAVLink custom mode of a navigation state: main mode << 16 | sub mode << 24 (main 1
// MANUAL, 2 ALTCTL, 3 POSCTL, 4 AUTO, 5 ACRO, 6 OFFBOARD, 7 STABILIZED; AUTO sub 2 TAKEOFF,
// 3 LOITER, 4 MISSION, 5 RTL, 6 LAND), and back (AUTO without a sub mode is MISSION, as PX4).
uint32_t px4CustomMode(NavState s);
Result navStateFromPx4Mode(uint8_t main_mode, uint8_t sub_mode, NavState* out);
Result navStateFromPx4CustomMode(uint32_t custom_mode, NavState* out);

// Builders of the vehicle commands the commander takes (library units, see VehicleCommand).
namespace vehicle_command {
VehicleCommand arm(bool force = false);
VehicleCommand disarm(bool force = false);
VehicleCommand takeoff(float altitude_above_home = kNaN);
VehicleCommand land(float x = kNaN, float y = kNaN);
VehicleCommand returnToLaunch();
VehicleCommand setMode(NavState mode);
VehicleCommand reposition(const Vec3& position, float yaw = kNaN);
}  // namespace vehicle_command

struct CommanderParams {
  LandDetectorParams land_detector{};
  float rc_loss_timeout{0.5f};       // COM_RC_LOSS_T [s], >= 0
  float offboard_loss_timeout{1.f};  // COM_OF_LOSS_T [s], >= 0
  float failsafe_delay{5.f};         // COM_FAIL_ACT_T [s], >= 0: hold this long, then land

  Result validate() const;
};

void readParams(const ParameterStore& store, CommanderParams& out);

// PX4 vehicle_status, the part the other modules read.
struct VehicleStatus {
  NavState nav_state{NavState::AutoLoiter};       // flown now
  NavState user_nav_state{NavState::AutoLoiter};  // selected (differs during a failsafe)
  bool armed{false};
  bool landed{true};
  FailsafeReason failsafe{FailsafeReason::None};
};

class Commander {
 public:
  Result setParams(const CommanderParams& params);  // refused: previous ones kept
  const CommanderParams& params() const { return params_; }

  Result handleCommand(const VehicleCommand& command);
  Result setMode(NavState mode);
  // Whether `mode` could be selected now (its requirements), with the reason when not.
  Result modeAvailable(NavState mode) const;
  Result arm(bool force = false);
  Result disarm(bool force);  // refused in the air unless forced
  // Armed on the ground -> in the air at once, holding `state`'s position (simulations that start
  // flying). Home is set there.
  Result startInAir(const VehicleState& state);

  // The links' time stamps (time base of update()).
  void manualControlReceived(const ManualControlSetpoint& sticks);
  void offboardSetpointReceived(uint64_t time_us);
  void setMissionValid(bool valid);

  // Every controller update: the time, home after arming, the failsafes.
  void update(uint64_t time_us, const VehicleState& state);
  // The flight task asked to leave the ground (armed, landed).
  void takeoffStarted();
  // AUTO_TAKEOFF reached its altitude: Hold.
  void takeoffComplete();
  // After a position-loop step in the air: feeds the land detector in the phases that can land
  // (Landing, and the manual and offboard modes, which land by their setpoints) with the measured
  // velocity and the thrust setpoint's vertical component; disarms and returns true once landed.
  bool checkLanded(float dt, const Vec3& velocity, float thrust_z, FlightState phase);

  const VehicleStatus& status() const { return status_; }
  NavState navState() const { return status_.nav_state; }
  bool armed() const { return status_.armed; }
  bool landed() const { return status_.landed; }
  bool inAir() const { return status_.armed && !status_.landed; }
  const HomePosition& home() const { return home_; }
  FlightState flightState(SetpointType navigator_target) const;

 private:
  bool manualPresent() const;
  bool offboardStreaming() const;
  float age(uint64_t stamp_us) const;
  void setHome();
  void triggerFailsafe(FailsafeReason reason);

  CommanderParams params_{};
  LandDetector land_detector_{};
  VehicleStatus status_{};
  HomePosition home_{};
  bool home_pending_{false};
  bool mission_valid_{false};

  uint64_t now_us_{0};
  bool have_state_{false};
  Vec3 position_{0.f, 0.f, 0.f};
  Quat attitude_{Quat::Identity()};

  bool have_manual_{false};
  uint64_t manual_us_{0};
  float throttle_{0.f};
  int offboard_count_{0};
  uint64_t offboard_us_{0};
  uint64_t offboard_prev_us_{0};
  uint64_t failsafe_land_us_{0};
};

Result configure(Commander& module, const ParameterStore& store);

}  // namespace fullact
