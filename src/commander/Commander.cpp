#include "fullact/commander/Commander.hpp"

namespace fullact {

const char* toString(FlightState s) {
  static constexpr const char* kNames[] = {"disarmed", "armed", "takeoff", "flying", "landing"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(FlightState::Landing) + 1,
                "one name per state");
  return enumName(kNames, static_cast<int>(s));
}

Result CommanderParams::validate() const {
  if (!(land_speed > 0.f) || !std::isfinite(land_speed)) {
    return Result::failure("MPC_LAND_SPEED: landing speed must be > 0");
  }
  const Result t = takeoff.validate();
  return t ? land_detector.validate() : t;
}

Result Commander::setParams(const CommanderParams& params) {
  Result r = params.validate();
  if (r) {
    params_ = params;
    r = takeoff_.setParams(params.takeoff);
  }
  return r ? land_detector_.setParams(params.land_detector) : r;
}

Result Commander::arm() {
  if (state_ != FlightState::Disarmed) {
    return Result::failure("arm refused: already armed");
  }
  state_ = FlightState::Armed;
  return Result::success();
}

void Commander::disarm() { state_ = FlightState::Disarmed; }

Result Commander::takeoff() {
  if (state_ != FlightState::Armed) {
    return Result::failure("takeoff refused: not armed on the ground");
  }
  state_ = FlightState::Takeoff;
  have_user_setpoint_ = false;
  takeoff_.reset();  // started from the state at the next position step
  return Result::success();
}

Result Commander::land() {
  if (state_ != FlightState::Takeoff && state_ != FlightState::Flying) {
    return Result::failure("land refused: not in the air");
  }
  state_ = FlightState::Landing;
  land_detector_.reset();
  hold_position_ = Vec3(kNaN, kNaN, kNaN);  // set from the state at the next position step
  return Result::success();
}

Result Commander::startInAir(const VehicleState& state) {
  if (state_ != FlightState::Armed) {
    return Result::failure("start in air refused: not armed");
  }
  const bool unit = isFinite(state.attitude) && std::fabs(state.attitude.norm() - 1.f) < 1e-2f;
  if (!isFinite(state.position) || !isFinite(state.velocity) || !unit ||
      !isFinite(state.body_rates)) {
    return Result::failure("start in air refused: state not finite");
  }
  state_ = FlightState::Flying;
  have_user_setpoint_ = false;
  hold_position_ = state.position;
  hold_yaw_ = eulerFromQuat(state.attitude).z();
  return Result::success();
}

void Commander::setSetpoint(const TrajectorySetpoint& setpoint) {
  user_setpoint_ = setpoint;
  have_user_setpoint_ = true;
}

TrajectorySetpoint Commander::update(float dt, const VehicleState& state, float yaw) {
  TrajectorySetpoint sp;
  if (state_ == FlightState::Takeoff) {
    if (!takeoff_.active() && !takeoff_.start(state.position, yaw)) {
      return sp;  // no position to climb from: the position loop's failsafe holds
    }
    sp = takeoff_.update(dt, state.position);
    if (takeoff_.done()) {
      state_ = FlightState::Flying;
      hold_position_ = takeoff_.target();
      hold_yaw_ = takeoff_.yaw();
    }
  } else if (state_ == FlightState::Landing) {
    if (!isFinite(hold_position_)) {
      hold_position_ = state.position;
      hold_yaw_ = yaw;
    }
    sp.position = Vec3(hold_position_.x(), hold_position_.y(), kNaN);
    sp.velocity = Vec3(kNaN, kNaN, params_.land_speed);
    sp.yaw = hold_yaw_;
  } else if (have_user_setpoint_) {
    sp = user_setpoint_;
  } else {
    sp.position = hold_position_;
    sp.yaw = hold_yaw_;
  }
  return sp;
}

bool Commander::checkLanded(float dt, const Vec3& velocity, float thrust_z) {
  if (state_ != FlightState::Landing || !land_detector_.update(dt, velocity, thrust_z)) {
    return false;
  }
  disarm();
  return true;
}

}  // namespace fullact
