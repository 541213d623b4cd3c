#include "VehicleLink.hpp"

#include <cmath>

namespace fullact::sitl {

namespace {

constexpr double kOffboardTimeout = 0.5;    // s: PX4 needs a setpoint stream to enter offboard
constexpr double kManualTimeout = 0.5;      // s: COM_RC_LOSS_T's default
constexpr float kDefaultAcceptance = 0.3f;  // m, a waypoint counts as reached within this
constexpr float kStickDeadzone = 0.05f;

const char* notFlying(FlightState s) {
  return s == FlightState::Disarmed ? "disarmed" : "not in the air";
}

}  // namespace

Vec3 VehicleLink::position() const { return vehicle_.simulator().state().position.cast<float>(); }

float VehicleLink::yaw() const {
  return eulerFromQuat(vehicle_.simulator().state().attitude.cast<float>()).z();
}

bool VehicleLink::armed() const { return vehicle_.controller().state() != FlightState::Disarmed; }

uint8_t VehicleLink::landedState() const {
  switch (vehicle_.controller().state()) {
    case FlightState::Takeoff: return 3;  // MAV_LANDED_STATE_TAKEOFF
    case FlightState::Flying: return 2;   // IN_AIR
    case FlightState::Landing: return 4;  // LANDING
    case FlightState::Disarmed:
    case FlightState::Armed:
    default: return 1;  // ON_GROUND
  }
}

uint32_t VehicleLink::customMode() const {
  using namespace px4_mode;
  switch (vehicle_.controller().state()) {
    case FlightState::Takeoff: return make(kMainAuto, kSubTakeoff);
    case FlightState::Landing: return make(kMainAuto, kSubLand);
    case FlightState::Disarmed:
    case FlightState::Armed:
    case FlightState::Flying:
    default: break;
  }
  switch (mode_) {
    case Mode::Mission: return make(kMainAuto, kSubMission);
    case Mode::Offboard: return make(kMainOffboard);
    case Mode::Posctl: return make(kMainPosctl);
    case Mode::Rtl: return make(kMainAuto, kSubRtl);
    case Mode::Hold:
    default: return make(kMainAuto, kSubLoiter);
  }
}

void VehicleLink::hold(const Vec3& p, float yaw_sp) {
  TrajectorySetpoint sp;
  sp.position = p;
  sp.yaw = yaw_sp;
  vehicle_.controller().setSetpoint(sp);
}

LinkResult VehicleLink::arm() {
  if (const Result r = vehicle_.controller().arm(); !r) {
    return LinkResult::refused(r.message);
  }
  home_ = position();
  return LinkResult::accepted();
}

LinkResult VehicleLink::disarm(bool force) {
  const FlightState s = vehicle_.controller().state();
  if (!force && s != FlightState::Armed && s != FlightState::Disarmed) {
    return LinkResult::refused("disarm refused: in the air (force with param2 21196)");
  }
  vehicle_.controller().disarm();
  mode_ = Mode::Hold;
  mission_index_ = -1;
  return LinkResult::accepted();
}

LinkResult VehicleLink::takeoff(float altitude_above_home) {
  if (const Result r = vehicle_.controller().takeoff(); !r) {
    return LinkResult::refused(std::string("takeoff refused: ") + r.message);
  }
  mode_ = Mode::Hold;
  pending_takeoff_alt_ = altitude_above_home;
  return LinkResult::accepted();
}

LinkResult VehicleLink::land() {
  if (const Result r = vehicle_.controller().land(); !r) {
    return LinkResult::refused(std::string("land refused: ") + r.message);
  }
  mission_index_ = -1;
  return LinkResult::accepted();
}

LinkResult VehicleLink::returnToLaunch() {
  if (vehicle_.controller().state() != FlightState::Flying) {
    return LinkResult::refused(std::string("return refused: ") +
                               notFlying(vehicle_.controller().state()));
  }
  mode_ = Mode::Rtl;
  const Vec3 p = position();
  hold(Vec3(home_.x(), home_.y(), std::min(p.z(), home_.z() - 1.f)), kNaN);
  return LinkResult::accepted();
}

LinkResult VehicleLink::reposition(const Vec3& target, float yaw_sp) {
  if (vehicle_.controller().state() != FlightState::Flying) {
    return LinkResult::refused(std::string("reposition refused: ") +
                               notFlying(vehicle_.controller().state()));
  }
  Vec3 p = position();
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(target[i])) {
      p[i] = target[i];
    }
  }
  mode_ = Mode::Hold;
  mission_index_ = -1;
  hold(p, std::isfinite(yaw_sp) ? yaw_sp : yaw());
  return LinkResult::accepted();
}

LinkResult VehicleLink::setMode(uint32_t custom_mode) {
  using namespace px4_mode;
  const auto main = static_cast<uint8_t>((custom_mode >> 16) & 0xFF);
  const auto sub = static_cast<uint8_t>((custom_mode >> 24) & 0xFF);
  const FlightState s = vehicle_.controller().state();
  const bool flying = s == FlightState::Flying;
  if (main == kMainAuto && (sub == kSubMission || sub == 0)) {
    if (mission_.empty()) {
      return LinkResult::refused("mode refused: no mission");
    }
    if (!flying && s != FlightState::Armed && s != FlightState::Takeoff) {
      return LinkResult::refused("mode refused: mission needs an armed vehicle");
    }
    mode_ = Mode::Mission;
    mission_index_ = 0;
    mission_item_started_ = false;
    return LinkResult::accepted();
  }
  if (main == kMainAuto && sub == kSubLoiter) {
    mode_ = Mode::Hold;
    mission_index_ = -1;
    if (flying) {
      hold(position(), yaw());
    }
    return LinkResult::accepted();
  }
  if (main == kMainAuto && sub == kSubRtl) {
    return returnToLaunch();
  }
  if (main == kMainAuto && sub == kSubLand) {
    return land();
  }
  if (main == kMainAuto && sub == kSubTakeoff) {
    return takeoff(kNaN);
  }
  if (main == kMainOffboard) {
    if (last_offboard_t_ < 0.0 || last_t_ - last_offboard_t_ > kOffboardTimeout) {
      return LinkResult::refused("mode refused: offboard needs a setpoint stream");
    }
    mode_ = Mode::Offboard;
    mission_index_ = -1;
    if (flying) {
      vehicle_.controller().setSetpoint(offboard_sp_);
    }
    return LinkResult::accepted();
  }
  if (main == kMainPosctl || main == kMainAltctl) {
    if (last_manual_t_ < 0.0 || last_t_ - last_manual_t_ > kManualTimeout) {
      return LinkResult::refused("mode refused: no manual control");
    }
    mode_ = Mode::Posctl;
    mission_index_ = -1;
    stick_hold_valid_ = false;
    return LinkResult::accepted();
  }
  if (main == kMainManual || main == kMainStabilized || main == kMainAcro) {
    return LinkResult::refused("mode refused: not supported by the FullAct SITL");
  }
  return LinkResult::refused("mode refused: unknown PX4 custom mode");
}

void VehicleLink::offboardSetpoint(const TrajectorySetpoint& sp, double t) {
  last_offboard_t_ = t;
  if (mode_ == Mode::Offboard && vehicle_.controller().state() == FlightState::Flying) {
    vehicle_.controller().setSetpoint(sp);
  }
  offboard_sp_ = sp;
}

Vec3 VehicleLink::offboardHoldPosition() const {
  if (last_offboard_t_ >= 0.0 && isFinite(offboard_sp_.position)) {
    return offboard_sp_.position;
  }
  return position();
}

void VehicleLink::manualControl(float roll, float pitch, float yaw_stick, float throttle,
                                double t) {
  last_manual_t_ = t;
  sticks_[0] = roll;
  sticks_[1] = pitch;
  sticks_[2] = yaw_stick;
  sticks_[3] = throttle;
}

LinkResult VehicleLink::setMission(const std::vector<LocalMissionItem>& items) {
  for (size_t i = 0; i < items.size(); ++i) {
    const uint16_t c = items[i].command;
    if (c != 16 && c != 21 && c != 22) {
      return LinkResult::refused("mission refused: item " + std::to_string(i) + " command " +
                                 std::to_string(c) + " is not supported");
    }
  }
  if (mode_ == Mode::Mission) {
    mode_ = Mode::Hold;
    hold(position(), yaw());
  }
  mission_ = items;
  mission_index_ = -1;
  return LinkResult::accepted();
}

void VehicleLink::clearMission() {
  mission_.clear();
  if (mode_ == Mode::Mission) {
    mode_ = Mode::Hold;
    hold(position(), yaw());
  }
  mission_index_ = -1;
}

void VehicleLink::startMissionItem() {
  const LocalMissionItem& item = mission_[static_cast<size_t>(mission_index_)];
  FlightController& fc = vehicle_.controller();
  mission_item_started_ = true;
  if (item.command == 22 && fc.state() == FlightState::Armed) {
    (void)fc.takeoff();
    pending_takeoff_alt_ = std::isfinite(item.position.z()) ? home_.z() - item.position.z() : kNaN;
  } else if (item.command == 21) {
    (void)fc.land();
  }
}

int VehicleLink::update(double t) {
  last_t_ = t;
  FlightController& fc = vehicle_.controller();
  const FlightState s = fc.state();
  if (s == FlightState::Disarmed) {
    mode_ = Mode::Hold;
    mission_index_ = -1;
    return -1;
  }
  if (s == FlightState::Flying && std::isfinite(pending_takeoff_alt_)) {
    const Vec3 p = position();
    hold(Vec3(p.x(), p.y(), home_.z() - pending_takeoff_alt_), yaw());
    pending_takeoff_alt_ = kNaN;
  }
  int reached = -1;
  switch (mode_) {
    case Mode::Mission: {
      if (mission_index_ < 0 || static_cast<size_t>(mission_index_) >= mission_.size()) {
        break;
      }
      if (!mission_item_started_) {
        startMissionItem();
      }
      const LocalMissionItem& item = mission_[static_cast<size_t>(mission_index_)];
      if (item.command == 21 || s != FlightState::Flying) {
        break;  // landing, or the takeoff still climbing
      }
      const Vec3 p = position();
      Vec3 target = p;
      for (int i = 0; i < 3; ++i) {
        if (std::isfinite(item.position[i])) {
          target[i] = item.position[i];
        }
      }
      hold(target, std::isfinite(item.yaw) ? item.yaw : kNaN);
      const float radius =
          item.acceptance_radius > 0.f ? item.acceptance_radius : kDefaultAcceptance;
      const float speed = vehicle_.simulator().state().velocity.cast<float>().norm();
      if ((target - p).norm() < radius && speed < 0.5f) {
        reached = mission_index_;
        ++mission_index_;
        mission_item_started_ = false;
        if (static_cast<size_t>(mission_index_) >= mission_.size()) {
          mode_ = Mode::Hold;  // PX4 holds after the last item
          mission_index_ = -1;
        }
      }
      break;
    }
    case Mode::Posctl: {
      if (s != FlightState::Flying) {
        break;
      }
      if (t - last_manual_t_ > kManualTimeout) {
        mode_ = Mode::Hold;  // manual control lost: hold (PX4's failsafe would land later)
        hold(position(), yaw());
        break;
      }
      const ParameterStore& ps = vehicle_.parameters();
      const float v_xy = std::min(ps.getFloat(ParamId::MPC_XY_VEL_MAX), 5.f);
      const float v_up = ps.getFloat(ParamId::MPC_Z_VEL_MAX_UP);
      const float v_dn = ps.getFloat(ParamId::MPC_Z_VEL_MAX_DN);
      const bool centred =
          std::fabs(sticks_[0]) < kStickDeadzone && std::fabs(sticks_[1]) < kStickDeadzone &&
          std::fabs(sticks_[2]) < kStickDeadzone && std::fabs(sticks_[3]) < kStickDeadzone;
      if (centred) {
        if (!stick_hold_valid_) {
          stick_hold_ = position();
          stick_yaw_ = yaw();
          stick_hold_valid_ = true;
        }
        hold(stick_hold_, stick_yaw_);
        break;
      }
      stick_hold_valid_ = false;
      // Sticks in the heading frame: pitch forward, roll right; throttle up climbs.
      const float psi = yaw();
      const float fwd = sticks_[1] * v_xy;
      const float right = sticks_[0] * v_xy;
      TrajectorySetpoint sp;
      sp.velocity = Vec3(fwd * std::cos(psi) - right * std::sin(psi),
                         fwd * std::sin(psi) + right * std::cos(psi),
                         sticks_[3] > 0.f ? -sticks_[3] * v_up : -sticks_[3] * v_dn);
      sp.yawspeed = sticks_[2] * deg2rad(60.f);
      fc.setSetpoint(sp);
      break;
    }
    case Mode::Rtl: {
      if (s != FlightState::Flying) {
        break;
      }
      const Vec3 p = position();
      const float dxy = Vec2(p.x() - home_.x(), p.y() - home_.y()).norm();
      if (dxy < 0.3f) {
        (void)fc.land();
        mode_ = Mode::Hold;
      }
      break;
    }
    case Mode::Offboard:
      if (t - last_offboard_t_ > kOffboardTimeout && s == FlightState::Flying) {
        mode_ = Mode::Hold;  // offboard lost: hold, as PX4's COM_OBL_RC_ACT default
        hold(position(), yaw());
      }
      break;
    case Mode::Hold:
    default: break;
  }
  return reached;
}

}  // namespace fullact::sitl
