// The flight state machine (PX4: the part of commander that arms and disarms, with the takeoff and
// land behaviour of its auto modes): which state the vehicle is in, which transitions are allowed,
// and the trajectory setpoint each state flies.
//
//   Disarmed -> arm() -> Armed (idle on the ground) -> takeoff() -> Takeoff (the Takeoff module
//   climbs to MIS_TAKEOFF_ALT) -> Flying (follows setSetpoint(), or holds) -> land() -> Landing
//   (descend at MPC_LAND_SPEED; disarmed when the LandDetector reports landed)
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/land_detector/LandDetector.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact/takeoff/Takeoff.hpp"

namespace fullact {

enum class FlightState : uint8_t { Disarmed = 0, Armed = 1, Takeoff = 2, Flying = 3, Landing = 4 };
const char* toString(FlightState s);

struct CommanderParams {
  float land_speed{0.7f};  // MPC_LAND_SPEED [m/s], > 0
  TakeoffParams takeoff{};
  LandDetectorParams land_detector{};

  Result validate() const;
};

void readParams(const ParameterStore& store, CommanderParams& out);

class Commander {
 public:
  Result setParams(const CommanderParams& params);  // refused: previous ones kept
  const CommanderParams& params() const { return params_; }

  Result arm();      // Disarmed -> Armed
  void disarm();     // any -> Disarmed
  Result takeoff();  // Armed -> Takeoff
  Result land();     // Takeoff / Flying -> Landing
  // Armed -> Flying, holding `state`'s position and yaw (for flights that start in the air).
  Result startInAir(const VehicleState& state);

  // The setpoint flown in Flying (PX4 trajectory_setpoint); before the first, Flying holds.
  void setSetpoint(const TrajectorySetpoint& setpoint);

  // The setpoint for one position-loop step of dt [s]; `yaw` is the measured heading. May move
  // Takeoff -> Flying.
  TrajectorySetpoint update(float dt, const VehicleState& state, float yaw);

  // After the position loop, while Landing: feeds the land detector with the measured velocity and
  // the thrust setpoint's vertical component; disarms and returns true once landed.
  bool checkLanded(float dt, const Vec3& velocity, float thrust_z);

  FlightState state() const { return state_; }
  bool armed() const { return state_ != FlightState::Disarmed; }
  bool inAir() const {
    return state_ == FlightState::Takeoff || state_ == FlightState::Flying ||
           state_ == FlightState::Landing;
  }
  // True when the setpoint being flown is the user's and carries a full-pose attitude.
  bool flyingUserPose() const {
    return state_ == FlightState::Flying && have_user_setpoint_ && user_setpoint_.hasAttitude();
  }

 private:
  CommanderParams params_{};
  Takeoff takeoff_{};
  LandDetector land_detector_{};
  FlightState state_{FlightState::Disarmed};
  TrajectorySetpoint user_setpoint_{};
  bool have_user_setpoint_{false};
  Vec3 hold_position_{0.f, 0.f, 0.f};  // hold point while flying without a setpoint, or landing
  float hold_yaw_{0.f};
};

Result configure(Commander& module, const ParameterStore& store);

}  // namespace fullact
