// The FullAct control cascade in one object, with PX4's multi-rate structure:
//
//   position loop (FA_POS_LOOP_HZ, ~50 Hz)   PositionControl -> F_des^I
//   attitude loop (FA_ATT_LOOP_HZ, 250 Hz)   AttitudeSetpointGenerator -> q_sp,
//                                            ThrustSetpointGenerator (F_des^I re-projected with the
//                                            freshest attitude) -> F_sp^B, AttitudeControl -> rate_sp
//   rate loop     (FA_RATE_LOOP_HZ, 1 kHz)   RateControl -> torque_sp, ControlAllocator -> u
//
// The board calls update() at the rate-loop rate with a time stamp; each loop runs when its period
// has elapsed (phase-locked, so the average rate is exact). Parameters flow in at one place: when the
// store's generation changed, update() pushes every value into the modules' setters; a refused value
// keeps the previous one and raises kFcParamRejected. So FA_ATT_MODE, FA_THR_MODE and every gain can
// change in flight (the generators make strategy switches bumpless).
//
// Flight states: Disarmed (rotors at zero) -> arm() -> Armed (idle on the ground) -> takeoff() ->
// Takeoff (climb to MIS_TAKEOFF_ALT above the arming point, velocity ramped over MPC_TKO_RAMP_T) ->
// Flying (follows setSetpoint()) -> land() -> Landing (descend at MPC_LAND_SPEED; disarms after
// COM_DISARM_LAND s on the ground).
//
// Firmware code: fixed-size storage, no heap in update(). init() reads the airframe geometry and
// computes the lateral thrust limit table (a few thousand small LPs): call it before flight.
#pragma once

#include <array>
#include <cstdint>

#include "fullact/attitude_control/AttitudeControl.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/position_control/PositionControl.hpp"
#include "fullact/rate_control/RateControl.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

namespace fullact {

// Estimated vehicle state, NED / FRD, float.
struct VehicleState {
  Vec3 position{0.f, 0.f, 0.f};      // [m] NED
  Vec3 velocity{0.f, 0.f, 0.f};      // [m/s] NED
  Quat attitude{Quat::Identity()};   // body -> NED
  Vec3 body_rates{0.f, 0.f, 0.f};    // [rad/s] FRD
};

enum class FlightState : uint8_t { Disarmed = 0, Armed = 1, Takeoff = 2, Flying = 3, Landing = 4 };
const char* toString(FlightState s);

// Status bits of FlightControllerOutput::flags.
enum FlightControllerFlags : uint32_t {
  kFcNotInitialized = 1u << 0,    // init() not called or failed: rotors at zero
  kFcUnderactuated = 1u << 1,     // allocation rank < 6: attitude strategy forced to full-tilt
  kFcParamRejected = 1u << 2,     // the last parameter push refused a value (see param_message)
  kFcSetpointInvalid = 1u << 3,   // setpoint refused by PositionControl: failsafe hold in use
  kFcStateInvalid = 1u << 4,      // non-finite attitude or rates: previous commands held
  kFcGeometryPending = 1u << 5,   // CA_* changed while armed: applied at the next disarm
  kFcRanPosition = 1u << 8,       // the position loop ran in this update
  kFcRanAttitude = 1u << 9,       // the attitude loop ran in this update
  kFcRanRate = 1u << 10,          // the rate loop ran in this update
};

struct FlightControllerOutput {
  std::array<float, kMaxRotors> u{};  // rotor commands; entries >= count are 0
  int count{0};
  FlightState state{FlightState::Disarmed};
  uint32_t flags{kFcNotInitialized};
  const char* param_message{""};  // why the last refused parameter was refused

  Vec3 thrust_ned{0.f, 0.f, 0.f};       // F_des^I from PositionControl
  Vec3 velocity_sp{0.f, 0.f, 0.f};      // after PositionControl's limits (NaN: not controlled)
  Vec3 acceleration_sp{0.f, 0.f, 0.f};  // [m/s^2]
  float yaw_sp{0.f};
  AttitudeSetpoint attitude_sp{};       // q_sp, its Euler angles, tilt, strategy, flags
  ThrustSetpoint thrust_sp{};           // F_sp^B, lateral margin, strategy, flags
  Vec3 rate_sp{0.f, 0.f, 0.f};          // [rad/s]
  Vec3 torque_sp{0.f, 0.f, 0.f};        // normalized
  Vec3 torque_achieved{0.f, 0.f, 0.f};  // normalized, from the allocation
  Vec3 thrust_achieved{0.f, 0.f, 0.f};  // normalized, body FRD
  std::array<bool, 6> saturation_positive{};  // allocation, PX4 row order
  std::array<bool, 6> saturation_negative{};
};

class FlightController {
 public:
  // The store must outlive the controller; the controller only reads it.
  explicit FlightController(const ParameterStore& params);

  // Reads the geometry (CA_*), builds effectiveness, allocation and lateral limit, pushes every
  // parameter. Refused (e.g. no rotors configured) leaves the controller uninitialized.
  Result init();
  bool initialized() const { return initialized_; }

  Result arm();     // Disarmed -> Armed; needs init()
  void disarm();    // any -> Disarmed: rotors at zero, integrators and generators reset
  Result takeoff();  // Armed -> Takeoff
  Result land();     // Takeoff / Flying -> Landing
  // Armed -> Flying at once, holding `state`'s position and yaw: for simulations that start in the
  // air with the rotors already at hover. Refused if the state is not finite.
  Result startInAir(const VehicleState& state);

  // The setpoint flown in the Flying state (PX4 trajectory_setpoint; NaN = not controlled). Before
  // the first one, Flying holds the takeoff position.
  void setSetpoint(const TrajectorySetpoint& setpoint);

  // One call per rate-loop period. time_us must increase.
  const FlightControllerOutput& update(uint64_t time_us, const VehicleState& state);

  const FlightControllerOutput& output() const { return out_; }
  FlightState state() const { return flight_state_; }
  const Effectiveness& effectiveness() const { return effectiveness_; }
  const LateralThrustLimit& lateralLimit() const { return *active_limit_; }
  const PositionControl& positionControl() const { return position_control_; }

 private:
  struct Loop {
    uint32_t period_us{0};
    uint64_t next_us{0};
    uint64_t last_us{0};
    bool started{false};
    // True when due at `now`; returns the elapsed time [s] since the last run in *dt.
    bool due(uint64_t now, uint32_t tolerance_us, float* dt);
  };

  void applyParameters();
  Result applyGeometry();
  void runPosition(float dt, const VehicleState& state);
  void runAttitude(float dt, const VehicleState& state);
  void runRate(float dt, const VehicleState& state);
  void idleOutput(bool rotors_off);
  void resetControllers();
  TrajectorySetpoint activeSetpoint(const VehicleState& state, float yaw_now, float dt);
  void noteRefusal(const Result& r);
  void detectLanding(float dt, const VehicleState& state);

  const ParameterStore& params_;
  uint32_t seen_generation_{0};
  bool params_seen_{false};
  bool initialized_{false};
  bool geometry_pending_{false};
  uint32_t geometry_generation_{0};

  PositionControl position_control_{};
  AttitudeSetpointGenerator attitude_generator_{};
  ThrustSetpointGenerator thrust_generator_{};
  AttitudeControl attitude_control_{};
  RateControl rate_control_{};
  Effectiveness effectiveness_{};
  ControlAllocator allocator_{};
  LateralThrustLimit geometry_limit_{};
  LateralThrustLimit constant_limit_{};
  const LateralThrustLimit* active_limit_{&constant_limit_};

  Loop pos_loop_{};
  Loop att_loop_{};
  Loop rate_loop_{};

  FlightState flight_state_{FlightState::Disarmed};
  TrajectorySetpoint user_setpoint_{};
  bool have_user_setpoint_{false};
  Vec3 hold_position_{0.f, 0.f, 0.f};  // takeoff target / hold point
  float hold_yaw_{0.f};
  float takeoff_time_{0.f};  // [s] since takeoff()
  float landed_time_{0.f};   // [s] the landing detector has seen the vehicle on the ground
  bool failsafe_active_{false};

  // Derivative estimates (PX4 filters them the same way: MPC_VELD_LP, IMU_DGYRO_CUTOFF).
  Vec3 prev_velocity_{0.f, 0.f, 0.f};
  Vec3 accel_filtered_{0.f, 0.f, 0.f};
  Vec3 prev_rates_{0.f, 0.f, 0.f};
  Vec3 ang_accel_filtered_{0.f, 0.f, 0.f};
  bool have_prev_{false};
  float veld_cutoff_hz_{5.f};
  float dgyro_cutoff_hz_{30.f};

  // Values between the loops.
  Vec3 thrust_ned_{0.f, 0.f, 0.f};
  float yaw_sp_{0.f};
  float yawspeed_sp_{0.f};
  Quat pose_sp_{Quat::Identity()};
  Vec3 thrust_body_sp_{0.f, 0.f, 0.f};
  Vec3 rate_sp_{0.f, 0.f, 0.f};
  bool attitude_ready_{false};

  // Parameter values the loops read directly.
  float takeoff_speed_{1.5f};
  float takeoff_vel_start_{0.f};  // [m/s] downward, start of the takeoff ramp
  float takeoff_ramp_s_{3.f};
  float takeoff_alt_{2.5f};
  float land_speed_{0.7f};
  float disarm_land_s_{2.f};
  uint32_t rate_tolerance_us_{500};

  FlightControllerOutput out_{};
};

}  // namespace fullact
