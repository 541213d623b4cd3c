#include "fullact/commander/Commander.hpp"

namespace fullact {

namespace {

constexpr float kOffboardPeriodMax = 0.5f;  // [s]: a stream faster than 2 Hz

bool manualMode(NavState s) {
  return s == NavState::Manual || s == NavState::Stabilized || s == NavState::Altctl ||
         s == NavState::Posctl;
}

}  // namespace

const char* toString(FlightState s) {
  static constexpr const char* kNames[] = {"disarmed", "armed", "takeoff", "flying", "landing"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(FlightState::Landing) + 1,
                "one name per state");
  return enumName(kNames, static_cast<int>(s));
}

const char* toString(NavState s) {
  // Indexed by PX4's nav_state values (the gaps are states FullAct does not have).
  static constexpr const char* kNames[] = {
      "manual",   "altctl",  "posctl",  "auto_mission", "auto_loiter", "auto_rtl", "unknown",
      "unknown",  "unknown", "unknown", "acro",         "unknown",     "unknown",  "unknown",
      "offboard", "stab",    "unknown", "auto_takeoff", "auto_land"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(NavState::AutoLand) + 1,
                "one name per PX4 nav_state value up to AUTO_LAND");
  return enumName(kNames, static_cast<int>(s));
}

const char* toString(FailsafeReason r) {
  static constexpr const char* kNames[] = {"none", "manual_control_lost", "offboard_lost"};
  return enumName(kNames, static_cast<int>(r));
}

uint32_t px4CustomMode(NavState s) {
  uint32_t main = 0;
  uint32_t sub = 0;
  switch (s) {
    case NavState::Manual: main = 1; break;
    case NavState::Altctl: main = 2; break;
    case NavState::Posctl: main = 3; break;
    case NavState::AutoTakeoff: main = 4, sub = 2; break;
    case NavState::AutoLoiter: main = 4, sub = 3; break;
    case NavState::AutoMission: main = 4, sub = 4; break;
    case NavState::AutoRtl: main = 4, sub = 5; break;
    case NavState::AutoLand: main = 4, sub = 6; break;
    case NavState::Acro: main = 5; break;
    case NavState::Offboard: main = 6; break;
    case NavState::Stabilized: main = 7; break;
    default: break;
  }
  return main << 16 | sub << 24;
}

Result navStateFromPx4Mode(uint8_t main_mode, uint8_t sub_mode, NavState* out) {
  NavState s = NavState::AutoLoiter;
  switch (main_mode) {
    case 1: s = NavState::Manual; break;
    case 2: s = NavState::Altctl; break;
    case 3:
      if (sub_mode != 0) {
        return Result::failure("mode refused: POSCTL sub modes (Orbit) are not implemented");
      }
      s = NavState::Posctl;
      break;
    case 4:
      switch (sub_mode) {
        case 0:  // AUTO without a sub mode: PX4 flies the mission
        case 4: s = NavState::AutoMission; break;
        case 2: s = NavState::AutoTakeoff; break;
        case 3: s = NavState::AutoLoiter; break;
        case 5: s = NavState::AutoRtl; break;
        case 6: s = NavState::AutoLand; break;
        default: return Result::failure("mode refused: AUTO sub mode not supported");
      }
      break;
    case 5: s = NavState::Acro; break;
    case 6: s = NavState::Offboard; break;
    case 7: s = NavState::Stabilized; break;
    default: return Result::failure("mode refused: unknown PX4 main mode");
  }
  if (out != nullptr) {
    *out = s;
  }
  return Result::success();
}

Result navStateFromPx4CustomMode(uint32_t custom_mode, NavState* out) {
  return navStateFromPx4Mode(static_cast<uint8_t>((custom_mode >> 16) & 0xffu),
                             static_cast<uint8_t>((custom_mode >> 24) & 0xffu), out);
}

namespace vehicle_command {

VehicleCommand arm(bool force) {
  VehicleCommand c;
  c.command = VehicleCommandId::ComponentArmDisarm;
  c.param1 = 1.f;
  c.param2 = force ? VehicleCommand::kForce : 0.f;
  return c;
}

VehicleCommand disarm(bool force) {
  VehicleCommand c = arm(force);
  c.param1 = 0.f;
  return c;
}

VehicleCommand takeoff(float altitude_above_home) {
  VehicleCommand c;
  c.command = VehicleCommandId::NavTakeoff;
  c.param7 = altitude_above_home;
  return c;
}

VehicleCommand land(float x, float y) {
  VehicleCommand c;
  c.command = VehicleCommandId::NavLand;
  c.param5 = x;
  c.param6 = y;
  return c;
}

VehicleCommand returnToLaunch() {
  VehicleCommand c;
  c.command = VehicleCommandId::NavReturnToLaunch;
  return c;
}

VehicleCommand setMode(NavState mode) {
  const uint32_t custom = px4CustomMode(mode);
  VehicleCommand c;
  c.command = VehicleCommandId::DoSetMode;
  c.param1 = 1.f;  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
  c.param2 = static_cast<float>((custom >> 16) & 0xffu);
  c.param3 = static_cast<float>((custom >> 24) & 0xffu);
  return c;
}

VehicleCommand reposition(const Vec3& position, float yaw) {
  VehicleCommand c;
  c.command = VehicleCommandId::DoReposition;
  c.param4 = yaw;
  c.param5 = position.x();
  c.param6 = position.y();
  c.param7 = position.z();
  return c;
}

}  // namespace vehicle_command

Result CommanderParams::validate() const {
  if (!nonNegativeFinite(rc_loss_timeout) || !nonNegativeFinite(offboard_loss_timeout) ||
      !nonNegativeFinite(failsafe_delay)) {
    return Result::failure("COM_RC_LOSS_T, COM_OF_LOSS_T, COM_FAIL_ACT_T: must be >= 0");
  }
  return land_detector.validate();
}

Result Commander::setParams(const CommanderParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
    return land_detector_.setParams(params.land_detector);
  }
  return r;
}

float Commander::age(uint64_t stamp_us) const {
  return now_us_ > stamp_us ? static_cast<float>(now_us_ - stamp_us) * 1e-6f : 0.f;
}

bool Commander::manualPresent() const {
  return have_manual_ && age(manual_us_) <= params_.rc_loss_timeout;
}

bool Commander::offboardStreaming() const {
  return offboard_count_ >= 2 && age(offboard_us_) < kOffboardPeriodMax &&
         static_cast<float>(offboard_us_ - offboard_prev_us_) * 1e-6f < kOffboardPeriodMax;
}

Result Commander::modeAvailable(NavState mode) const {
  switch (mode) {
    case NavState::Manual:
    case NavState::Stabilized:
    case NavState::Altctl:
    case NavState::Posctl:
      return manualPresent() ? Result::success()
                             : Result::failure("mode refused: no manual control input");
    case NavState::AutoMission:
      return mission_valid_ ? Result::success() : Result::failure("mode refused: no mission");
    case NavState::AutoRtl:
      return home_.valid ? Result::success() : Result::failure("mode refused: no home position");
    case NavState::Offboard:
      return offboardStreaming()
                 ? Result::success()
                 : Result::failure("mode refused: no offboard setpoint stream above 2 Hz");
    case NavState::AutoLoiter:
    case NavState::AutoTakeoff:
    case NavState::AutoLand: return Result::success();
    case NavState::Acro: return Result::failure("mode refused: Acro is not implemented");
    default: break;
  }
  return Result::failure("mode refused: unknown navigation state");
}

Result Commander::setMode(NavState mode) {
  const Result r = modeAvailable(mode);
  if (r) {
    status_.nav_state = mode;
    status_.user_nav_state = mode;
    status_.failsafe = FailsafeReason::None;
  }
  return r;
}

void Commander::setHome() {
  home_.valid = true;
  home_.position = position_;
  home_.yaw = eulerFromQuat(attitude_).z();
  home_pending_ = false;
}

Result Commander::arm(bool force) {
  if (status_.armed) {
    return Result::failure("arm refused: already armed");
  }
  if (!force) {
    const NavState m = status_.nav_state;
    if (m == NavState::AutoRtl || m == NavState::AutoLand) {
      return Result::failure("arm refused: Return and Land do not allow arming");
    }
    if (!modeAvailable(m)) {
      return Result::failure("arm refused: the mode's requirements are not met");
    }
    if ((m == NavState::Posctl || m == NavState::Altctl) && throttle_ > 0.3f) {
      return Result::failure("arm refused: throttle stick above 65 %");
    }
    if ((m == NavState::Manual || m == NavState::Stabilized) && throttle_ > -0.6f) {
      return Result::failure("arm refused: throttle stick above 20 %");
    }
  }
  status_.armed = true;
  status_.landed = true;
  status_.failsafe = FailsafeReason::None;
  land_detector_.reset();
  if (have_state_) {
    setHome();
  } else {
    home_pending_ = true;
  }
  return Result::success();
}

Result Commander::disarm(bool force) {
  if (!force && inAir()) {
    return Result::failure("disarm refused: in the air (force it with param2 21196)");
  }
  status_.armed = false;
  status_.landed = true;
  status_.failsafe = FailsafeReason::None;
  return Result::success();
}

Result Commander::startInAir(const VehicleState& state) {
  if (!status_.armed) {
    return Result::failure("start in air refused: not armed");
  }
  if (!status_.landed) {
    return Result::failure("start in air refused: already in the air");
  }
  const bool unit = isFinite(state.attitude) && std::fabs(state.attitude.norm() - 1.f) < 1e-2f;
  if (!isFinite(state.position) || !isFinite(state.velocity) || !unit ||
      !isFinite(state.body_rates)) {
    return Result::failure("start in air refused: state not finite");
  }
  position_ = state.position;
  attitude_ = state.attitude;
  have_state_ = true;
  setHome();
  status_.landed = false;
  status_.nav_state = NavState::AutoLoiter;
  status_.user_nav_state = NavState::AutoLoiter;
  return Result::success();
}

Result Commander::handleCommand(const VehicleCommand& cmd) {
  switch (cmd.command) {
    case VehicleCommandId::ComponentArmDisarm: {
      const bool force = cmd.param2 == VehicleCommand::kForce;
      if (cmd.param1 == 1.f) return arm(force);
      if (cmd.param1 == 0.f) return disarm(force);
      return Result::failure("command refused: ARM_DISARM param1 must be 0 or 1");
    }
    case VehicleCommandId::NavTakeoff: {
      if (!status_.armed) {
        return Result::failure("takeoff refused: not armed");
      }
      const Result r = setMode(NavState::AutoTakeoff);
      if (r && status_.landed) {
        takeoffStarted();
      }
      return r;
    }
    case VehicleCommandId::NavLand:
      if (!inAir()) return Result::failure("land refused: not in the air");
      return setMode(NavState::AutoLand);
    case VehicleCommandId::NavReturnToLaunch:
      if (!inAir()) return Result::failure("return refused: not in the air");
      return setMode(NavState::AutoRtl);
    case VehicleCommandId::DoReposition:
      if (!inAir()) return Result::failure("reposition refused: not in the air");
      if (!std::isfinite(cmd.param5) || !std::isfinite(cmd.param6)) {
        return Result::failure("reposition refused: x and y must be finite");
      }
      return setMode(NavState::AutoLoiter);
    case VehicleCommandId::DoSetMode: {
      if (!std::isfinite(cmd.param1) || (static_cast<int>(cmd.param1) & 1) == 0) {
        return Result::failure("mode refused: only PX4 custom modes (base mode bit 1)");
      }
      const float main = cmd.param2;
      const float sub = std::isfinite(cmd.param3) ? cmd.param3 : 0.f;
      if (!(main >= 0.f && main <= 255.f) || !(sub >= 0.f && sub <= 255.f)) {
        return Result::failure("mode refused: unknown PX4 main mode");
      }
      NavState mode{};
      const Result r =
          navStateFromPx4Mode(static_cast<uint8_t>(main), static_cast<uint8_t>(sub), &mode);
      return r ? setMode(mode) : r;
    }
    default: break;
  }
  return Result::failure("command refused: not supported");
}

void Commander::manualControlReceived(const ManualControlSetpoint& sticks) {
  have_manual_ = true;
  manual_us_ = sticks.timestamp_us;
  throttle_ = std::isfinite(sticks.throttle) ? sticks.throttle : 0.f;
}

void Commander::offboardSetpointReceived(uint64_t time_us) {
  offboard_prev_us_ = offboard_count_ > 0 ? offboard_us_ : time_us;
  offboard_us_ = time_us;
  offboard_count_ = offboard_count_ < 2 ? offboard_count_ + 1 : 2;
}

void Commander::setMissionValid(bool valid) {
  mission_valid_ = valid;
  if (!valid && status_.user_nav_state == NavState::AutoMission) {
    (void)setMode(NavState::AutoLoiter);  // Hold needs nothing
  }
}

void Commander::triggerFailsafe(FailsafeReason reason) {
  if (status_.landed) {
    (void)disarm(true);  // on the ground a lost link just ends the flight
    return;
  }
  status_.failsafe = reason;
  status_.nav_state = NavState::AutoLoiter;
  failsafe_land_us_ = now_us_ + static_cast<uint64_t>(params_.failsafe_delay * 1e6f);
}

void Commander::update(uint64_t time_us, const VehicleState& state) {
  now_us_ = time_us;
  position_ = state.position;
  attitude_ = state.attitude;
  have_state_ = true;
  if (home_pending_ && status_.armed && isFinite(position_) && isFinite(attitude_)) {
    setHome();
  }
  if (!status_.armed) {
    return;
  }
  if (status_.failsafe == FailsafeReason::None) {
    if (manualMode(status_.user_nav_state) && !manualPresent()) {
      triggerFailsafe(FailsafeReason::ManualControlLost);
    } else if (status_.user_nav_state == NavState::Offboard &&
               age(offboard_us_) > params_.offboard_loss_timeout) {
      triggerFailsafe(FailsafeReason::OffboardLost);
    }
  } else if (status_.nav_state == NavState::AutoLoiter && now_us_ >= failsafe_land_us_) {
    status_.nav_state = NavState::AutoLand;
  }
}

void Commander::takeoffStarted() {
  if (status_.armed) {
    status_.landed = false;
    land_detector_.reset();
  }
}

void Commander::takeoffComplete() {
  if (status_.nav_state == NavState::AutoTakeoff) {
    status_.nav_state = NavState::AutoLoiter;
    status_.user_nav_state = NavState::AutoLoiter;
  }
}

bool Commander::checkLanded(float dt, const Vec3& velocity, float thrust_z, FlightState phase) {
  const NavState m = status_.nav_state;
  const bool can_land =
      inAir() && (phase == FlightState::Landing || manualMode(m) || m == NavState::Offboard);
  if (!can_land) {
    land_detector_.reset();
    return false;
  }
  if (!land_detector_.update(dt, velocity, thrust_z)) {
    return false;
  }
  (void)disarm(true);
  return true;
}

FlightState Commander::flightState(SetpointType navigator_target) const {
  if (!status_.armed) return FlightState::Disarmed;
  if (status_.landed) return FlightState::Armed;
  const NavState m = status_.nav_state;
  const bool auto_route = m == NavState::AutoMission || m == NavState::AutoRtl;
  if (m == NavState::AutoTakeoff || (auto_route && navigator_target == SetpointType::Takeoff)) {
    return FlightState::Takeoff;
  }
  if (m == NavState::AutoLand || (auto_route && navigator_target == SetpointType::Land)) {
    return FlightState::Landing;
  }
  return FlightState::Flying;
}

}  // namespace fullact
