// The FullAct control cascade, wired as PX4 wires its modules, with PX4's multi-rate structure:
//
//   position loop (FA_POS_LOOP_HZ, ~50 Hz)   Commander (mode, failsafes) -> Navigator (targets of
//                                            the auto modes) -> FlightModeManager (the mode's
//                                            flight task: a TrajectorySetpoint) -> PositionControl
//                                            -> F_des^I
//   attitude loop (FA_ATT_LOOP_HZ, 250 Hz)   AttitudeSetpointGenerator -> q_sp,
//                                            ThrustSetpointGenerator (F_des^I re-projected with the
//                                            freshest attitude) -> F_sp^B, AttitudeControl ->
//                                            rate_sp
//   rate loop     (FA_RATE_LOOP_HZ, 1 kHz)   RateControl -> torque_sp, ControlAllocator -> u
//
// The board calls update() at the rate-loop rate with a time stamp; each loop runs when its
// LoopTimer says so. Parameters flow in at one place: when the store's generation changed, update()
// reads every module's parameters (FlightControllerConfig), validates them as a whole and applies
// them; a refused set keeps every previous value and raises kFcParamRejected. So FA_ATT_MODE,
// FA_THR_MODE and every gain can change in flight (the generators make strategy switches bumpless).
//
// A ground station or a simulation drives it like a PX4 vehicle (docs/modes.md, "The
// controller's interface"): command() takes vehicle commands (arm, disarm, takeoff, land, return,
// set mode, reposition) and answers with a Result and its reason; setManualControl() the sticks and
// setOffboardSetpoint() an offboard computer's setpoints, each with its time stamp (the time base
// of update()); setMission() the mission. The output says the navigation state and its PX4 custom
// mode. The commander and the flight tasks decide; this class only wires and schedules.
//
// Firmware code: fixed-size storage, no heap in update(). init() reads the airframe geometry and
// computes the lateral thrust limit table (a few thousand small LPs): call it before flight. Every
// later table rebuild (a CA_* change on the ground, a rotor failure) is done one LP per update()
// (kFcLimitRebuilding, with no lateral thrust allowed meanwhile), so no update() stalls the loop.
#pragma once

#include <array>
#include <cstdint>

#include "fullact/attitude_control/AttitudeControl.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/commander/Commander.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/control_allocation/ActuatorEffectivenessRotors.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "fullact/derivative_estimator/DerivativeEstimator.hpp"
#include "fullact/flight_controller/FlightControllerConfig.hpp"
#include "fullact/flight_controller/LoopTimer.hpp"
#include "fullact/flight_tasks/FlightModeManager.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/navigator/Navigator.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/position_control/PositionControl.hpp"
#include "fullact/rate_control/RateControl.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

namespace fullact {

// Status bits of FlightControllerOutput::flags.
enum FlightControllerFlags : uint32_t {
  kFcNotInitialized = 1u << 0,      // init() not called or failed: rotors at zero
  kFcUnderactuated = 1u << 1,       // allocation rank < 6: attitude strategy forced to full-tilt
  kFcParamRejected = 1u << 2,       // the last parameter push was refused (see param_message)
  kFcSetpointInvalid = 1u << 3,     // setpoint refused by PositionControl: failsafe hold in use
  kFcStateInvalid = 1u << 4,        // non-finite attitude or rates: previous commands held
  kFcGeometryPending = 1u << 5,     // CA_* changed while armed: applied at the next disarm
  kFcAllocationDegraded = 1u << 6,  // the allocation did not reach its optimum (allocation_status)
  kFcLimitRebuilding = 1u << 7,     // lateral table being rebuilt (a cell per update): limit 0
  kFcRanPosition = 1u << 8,         // the position loop ran in this update
  kFcRanAttitude = 1u << 9,         // the attitude loop ran in this update
  kFcRanRate = 1u << 10,            // the rate loop ran in this update
  kFcRotorFailed = 1u << 12,        // a rotor is out of the allocation (failedRotors())
  kFcPushLimited = 1u << 11,  // held still against a push: horizontal thrust bounded (PushLimit)
};

struct FlightControllerOutput {
  std::array<float, kMaxRotors> u{};  // rotor commands; entries >= count are 0
  int count{0};
  FlightState state{FlightState::Disarmed};
  NavState nav_state{NavState::AutoLoiter};       // flown now (PX4 vehicle_status.nav_state)
  uint32_t custom_mode{0x03040000u};              // its PX4 custom mode (Hold)
  FailsafeReason failsafe{FailsafeReason::None};  // the link loss being flown, if any
  int mission_current{-1};                        // item being flown, -1 without a mission
  int mission_reached{-1};                        // last item reached, -1 before the first
  uint32_t flags{kFcNotInitialized};
  const char* param_message{""};  // why the last refused parameter push was refused

  Vec3 thrust_ned{0.f, 0.f, 0.f};       // F_des^I from PositionControl
  Vec3 velocity_sp{0.f, 0.f, 0.f};      // after PositionControl's limits (NaN: not controlled)
  Vec3 acceleration_sp{0.f, 0.f, 0.f};  // [m/s^2]
  float yaw_sp{0.f};
  AttitudeSetpoint attitude_sp{};             // q_sp, its Euler angles, tilt, strategy, flags
  ThrustSetpoint thrust_sp{};                 // F_sp^B, lateral margin, strategy, flags
  Vec3 rate_sp{0.f, 0.f, 0.f};                // [rad/s]
  Vec3 torque_sp{0.f, 0.f, 0.f};              // normalized
  Vec3 torque_achieved{0.f, 0.f, 0.f};        // normalized, from the allocation
  Vec3 thrust_achieved{0.f, 0.f, 0.f};        // normalized, body FRD
  std::array<bool, 6> saturation_positive{};  // allocation, PX4 row order
  std::array<bool, 6> saturation_negative{};
  AllocationStatus allocation_status{AllocationStatus::Ok};
};

class FlightController {
 public:
  // The store must outlive the controller; the controller only reads it.
  explicit FlightController(const ParameterStore& params);

  // Reads the geometry (CA_*), builds effectiveness, allocation and lateral limit, pushes every
  // parameter. Refused (no rotors configured, or a parameter set the modules refuse) leaves the
  // controller uninitialized.
  Result init();
  bool initialized() const { return initialized_; }

  // Whether every module would accept the parameters of `store` (the same checks as a push in
  // update()), without changing anything: lets a board refuse a change before making it.
  static Result checkParameters(const ParameterStore& store);

  // A vehicle command (VehicleCommand, vehicle_command:: builders in commander/Commander.hpp):
  // accepted, or refused with the reason (e.g. "mode refused: no mission"). Arming needs init().
  Result command(const VehicleCommand& cmd);
  Result setMode(NavState mode) { return command(vehicle_command::setMode(mode)); }

  Result arm();      // Disarmed -> Armed (idle on the ground); needs init()
  void disarm();     // any -> Disarmed (forced): rotors at zero, integrators and generators reset
  Result takeoff();  // NAV_TAKEOFF to MIS_TAKEOFF_ALT: armed -> AUTO_TAKEOFF, then Hold
  Result land();     // NAV_LAND: in the air -> AUTO_LAND, disarms when landed
  // Armed -> in the air at once (Hold at `state`'s position and yaw, home there): for simulations
  // that start in the air with the rotors already at hover. Refused if the state is not finite.
  Result startInAir(const VehicleState& state);

  // The pilot's sticks and the offboard computer's setpoints (PX4 trajectory_setpoint, NaN = not
  // controlled, plus an attitude for the full-pose strategy), stamped in update()'s time base. The
  // NaN components are the type mask: a MAVLink SET_POSITION_TARGET_LOCAL_NED's ignored fields
  // become NaN (SET_ATTITUDE_TARGET's quaternion goes into `attitude`). OFFBOARD can be entered
  // once two setpoints less than 0.5 s apart have arrived, the last less than 0.5 s ago (PX4's
  // 2 Hz); COM_OF_LOSS_T after the last one the failsafe holds, then lands.
  void setManualControl(const ManualControlSetpoint& sticks);
  void setOffboardSetpoint(const TrajectorySetpoint& setpoint, uint64_t time_us);

  // The mission (Mission::set's checks: all or nothing), read back item by item, cleared.
  Result setMission(const MissionItem* items, size_t count);
  void clearMission();
  const Mission& mission() const { return navigator_.mission(); }

  // A raw setpoint flown as it is, a step (tests, the paper's step-input comparisons): the vehicle
  // holds (AUTO_LOITER) with this as its target. During a takeoff it is flown once the takeoff is
  // done; any command clears it.
  void setSetpoint(const TrajectorySetpoint& setpoint);

  // Rotor failures (bit i: CA_ROTORi failed), e.g. from the board's failure detector: the
  // allocation stops using them from the next update(); the lateral table is rebuilt for the
  // remaining rotors (kFcLimitRebuilding until done). 0 restores every rotor. Refused (a bit past
  // CA_ROTOR_COUNT, or not initialized): nothing changes. A geometry loaded later (CA_* on the
  // ground) clears it.
  Result setFailedRotors(uint32_t mask);
  // The rotors out of the allocation: the failed ones and those the failure flight stops.
  uint32_t failedRotors() const { return airframe_.failedRotors(); }
  // The board's motor feedback (bit i: rotor i reported failed, e.g. from ESC telemetry): applied
  // through setFailedRotors once it has held for FA_FD_DELAY (FailureDetector). A board with its
  // own detector calls setFailedRotors directly instead.
  void reportRotorFailures(uint32_t mask) { failure_detector_.setReported(mask); }

  // One call per rate-loop period. time_us must increase.
  const FlightControllerOutput& update(uint64_t time_us, const VehicleState& state);

  const FlightControllerOutput& output() const { return out_; }
  FlightState state() const;
  NavState navState() const { return commander_.navState(); }
  const VehicleStatus& status() const { return commander_.status(); }
  const HomePosition& home() const { return commander_.home(); }
  const Navigator& navigator() const { return navigator_; }
  const FlightModeManager& flightModes() const { return modes_; }
  const Effectiveness& effectiveness() const { return airframe_.effectiveness(); }
  const LateralThrustLimit& lateralLimit() const { return airframe_.lateralLimit(); }
  bool lateralLimitComplete() const { return airframe_.tableComplete(); }
  const PositionControl& positionControl() const { return position_control_; }
  // The parameters in force, as the modules hold them (kept once, in the modules).
  FlightControllerConfig config() const;

  // The largest tilt (rad) the airframe holds at hover thrust when the lateral thrust it needs
  // points along `body_direction` (rad, body x-y plane), from the lateral limit in force. A report
  // for tools and ground stations (a few hundred table look-ups), not for the control loop.
  float hoverTiltLimit(float body_direction) const {
    return airframe_.lateralLimit().holdableTilt(body_direction,
                                                 position_control_.params().hover_thrust);
  }

 private:
  Result applyParameters();
  Result applyGeometry(bool in_one_go);
  // The detector's confirmed mask applied when it changed; true while a rotor is out.
  bool updateFailures(uint64_t time_us);
  void flyFailure(const VehicleState& state);  // FA_FAIL_MODE 1 over the generators' setpoints
  // After the allocator's parameters: re-applies the failure (and the failure flight's priority).
  Result setFailureFlightParams(const FailureFlightParams& params);
  void syncFailureFlight();  // the failure flight and the allocation priority after a mask change
  void runPosition(float dt, const VehicleState& state);
  NavigatorInput navigatorInput(const VehicleState& state, float yaw) const;
  void publishStatus();
  // The commander's step (failsafes act on the ground too); a disarm it decides is carried out.
  void updateCommander(uint64_t time_us, const VehicleState& state);
  // Armed on the ground: idles the rotors (true) until the mode's task asks to take off (false).
  bool idleOnGround(const VehicleState& state);
  void runAttitude(float dt, const VehicleState& state);
  void runRate(float dt, const VehicleState& state);
  void idleOutput(bool rotors_off);
  void resetControllers();

  const ParameterStore& params_;
  FlightControllerParams controller_params_{};  // (the other parameters live in the modules)
  AllocationPriority ca_priority_{
      ControlAllocatorParams{}.priority};  // CA_PRIO (the allocator's is the failure flight's then)
  uint32_t seen_generation_{0};
  bool params_seen_{false};
  bool initialized_{false};
  bool geometry_pending_{false};

  PositionControl position_control_{};
  AttitudeSetpointGenerator attitude_generator_{};
  ThrustSetpointGenerator thrust_generator_{};
  AttitudeControl attitude_control_{};
  RateControl rate_control_{};
  ActuatorEffectivenessRotors airframe_{};
  ControlAllocation allocator_{};  // over airframe_'s effectiveness
  Commander commander_{};
  FailureDetector failure_detector_{};
  FailureFlight failure_flight_{};
  uint32_t detected_failures_{0};  // the detector's last output, applied
  uint32_t failed_request_{0};     // the last mask given to setFailedRotors (stopped rotors aside)
  Navigator navigator_{};
  FlightModeManager modes_{};
  DerivativeEstimator acceleration_{};          // of the velocity, for the position D term
  DerivativeEstimator angular_acceleration_{};  // of the body rates, for the rate D term

  LoopTimer pos_loop_{};
  LoopTimer att_loop_{};
  LoopTimer rate_loop_{};
  uint32_t rate_tolerance_us_{500};

  bool failsafe_active_{false};
  uint64_t now_us_{0};

  // Values between the loops.
  Vec3 thrust_ned_{0.f, 0.f, 0.f};
  float yaw_sp_{0.f};
  float yawspeed_sp_{0.f};
  Quat pose_sp_{Quat::Identity()};
  Vec3 thrust_body_sp_{0.f, 0.f, 0.f};
  Vec3 rate_sp_{0.f, 0.f, 0.f};

  FlightControllerOutput out_{};
};

}  // namespace fullact
