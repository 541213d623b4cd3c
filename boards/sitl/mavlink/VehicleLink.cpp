#include "VehicleLink.hpp"

#include <cmath>

namespace fullact::sitl {

namespace {

LinkResult of(const Result& r) {
  return r ? LinkResult::accepted() : LinkResult::refused(r.message);
}

}  // namespace

Vec3 VehicleLink::position() const { return vehicle_.simulator().state().position.cast<float>(); }

uint64_t VehicleLink::timeUs(double t) const {
  return static_cast<uint64_t>(std::llround(t * 1e6));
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

uint32_t VehicleLink::customMode() const { return vehicle_.controller().output().custom_mode; }

int VehicleLink::missionCurrent() const { return vehicle_.controller().output().mission_current; }

Vec3 VehicleLink::home() const {
  const HomePosition& h = vehicle_.controller().home();
  return h.valid ? h.position : position();
}

LinkResult VehicleLink::arm() { return of(vehicle_.controller().command(vehicle_command::arm())); }

LinkResult VehicleLink::disarm(bool force) {
  return of(vehicle_.controller().command(vehicle_command::disarm(force)));
}

LinkResult VehicleLink::takeoff(float altitude_above_home) {
  return of(vehicle_.controller().command(vehicle_command::takeoff(altitude_above_home)));
}

LinkResult VehicleLink::land() {
  return of(vehicle_.controller().command(vehicle_command::land()));
}

LinkResult VehicleLink::returnToLaunch() {
  return of(vehicle_.controller().command(vehicle_command::returnToLaunch()));
}

LinkResult VehicleLink::reposition(const Vec3& target, float yaw) {
  // MAVLink's "keep this coordinate" is NaN; the commander wants a point.
  Vec3 p = position();
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(target[i])) {
      p[i] = target[i];
    }
  }
  return of(vehicle_.controller().command(vehicle_command::reposition(p, yaw)));
}

LinkResult VehicleLink::setMode(uint32_t custom_mode) {
  NavState nav{};
  if (const Result r = navStateFromPx4CustomMode(custom_mode, &nav); !r) {
    return LinkResult::refused(r.message);
  }
  return of(vehicle_.controller().setMode(nav));
}

void VehicleLink::offboardSetpoint(const TrajectorySetpoint& sp, double t) {
  last_offboard_t_ = t;
  offboard_sp_ = sp;
  vehicle_.controller().setOffboardSetpoint(sp, timeUs(t));
}

Vec3 VehicleLink::offboardHoldPosition() const {
  if (last_offboard_t_ >= 0.0 && isFinite(offboard_sp_.position)) {
    return offboard_sp_.position;
  }
  return position();
}

void VehicleLink::manualControl(float roll, float pitch, float yaw, float throttle, double t) {
  ManualControlSetpoint m;
  m.timestamp_us = timeUs(t);
  m.roll = roll;
  m.pitch = pitch;
  m.yaw = yaw;
  m.throttle = throttle;
  vehicle_.controller().setManualControl(m);
}

LinkResult VehicleLink::setMission(const std::vector<LocalMissionItem>& items) {
  if (items.size() > Mission::kMaxItems) {
    return LinkResult::refused("mission refused: more than " + std::to_string(Mission::kMaxItems) +
                               " items");
  }
  std::vector<MissionItem> mission;
  for (size_t i = 0; i < items.size(); ++i) {
    const LocalMissionItem& li = items[i];
    MissionItem m;
    switch (li.command) {
      case 16: m.command = NavCommand::Waypoint; break;
      case 21: m.command = NavCommand::Land; break;
      case 22: m.command = NavCommand::Takeoff; break;
      default:
        return LinkResult::refused("mission refused: item " + std::to_string(i) + " command " +
                                   std::to_string(li.command) + " is not supported");
    }
    m.position = li.position;
    m.yaw = li.yaw;
    m.acceptance_radius = li.acceptance_radius > 0.f ? li.acceptance_radius : kNaN;
    m.hold_time = li.hold_time;
    mission.push_back(m);
  }
  const Result r = vehicle_.controller().setMission(mission.data(), mission.size());
  if (r) {
    last_reached_ = -1;
  }
  return r ? LinkResult::accepted()
           : LinkResult::refused(std::string("mission refused: ") + r.message);
}

void VehicleLink::clearMission() {
  vehicle_.controller().clearMission();
  last_reached_ = -1;
}

int VehicleLink::update(double t) {
  (void)t;
  const int reached = vehicle_.controller().output().mission_reached;
  if (reached != last_reached_) {
    last_reached_ = reached;
    return reached;
  }
  return -1;
}

}  // namespace fullact::sitl
