#include "fullact/navigator/Navigator.hpp"

namespace fullact {

Result NavigatorParams::validate() const {
  if (!positiveFinite(acceptance_radius) || !positiveFinite(altitude_radius)) {
    return Result::failure("NAV_ACC_RAD, NAV_MC_ALT_RAD: acceptance radii must be > 0");
  }
  if (!nonNegativeFinite(yaw_error)) {
    return Result::failure("MIS_YAW_ERR: yaw acceptance must be >= 0");
  }
  if (!nonNegativeFinite(takeoff_altitude) || !nonNegativeFinite(return_altitude)) {
    return Result::failure("MIS_TAKEOFF_ALT, RTL_RETURN_ALT: altitudes must be >= 0");
  }
  return Result::success();
}

Result Navigator::setParams(const NavigatorParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

Result Navigator::setMission(const MissionItem* items, size_t count) {
  return mission_.set(items, count);
}

void Navigator::clearMission() { mission_.clear(); }

void Navigator::handleCommand(const VehicleCommand& cmd) {
  switch (cmd.command) {
    case VehicleCommandId::DoReposition:
      reposition_pending_ = true;
      reposition_ = Vec3(cmd.param5, cmd.param6, cmd.param7);
      reposition_yaw_ = cmd.param4;
      // Re-activates Hold when the vehicle is already holding.
      active_valid_ = false;
      break;
    case VehicleCommandId::NavTakeoff: takeoff_altitude_cmd_ = cmd.param7; break;
    case VehicleCommandId::NavLand: land_cmd_ = Vec2(cmd.param5, cmd.param6); break;
    default: break;
  }
}

void Navigator::setCurrent(SetpointType type, const Vec3& position, float yaw, float radius) {
  triplet_.previous = triplet_.current;
  triplet_.current = PositionSetpoint{true, type, position, yaw, radius};
  triplet_.next = PositionSetpoint{};
  ++triplet_.id;
}

float Navigator::groundAltitude(const NavigatorInput& in) const {
  return in.home.valid ? in.home.position.z() : kNaN;
}

float Navigator::takeoffTarget(const NavigatorInput& in, float altitude) const {
  const float above = std::isfinite(altitude) ? altitude : params_.takeoff_altitude;
  const float base = in.home.valid ? in.home.position.z() : in.position.z();
  return base - above;
}

bool Navigator::reachedTakeoff(const NavigatorInput& in) const {
  return in.position.z() <= triplet_.current.position.z() + kTakeoffArrivalTolerance;
}

float Navigator::radiusOf(const MissionItem& item) const {
  return item.acceptance_radius > 0.f ? item.acceptance_radius : params_.acceptance_radius;
}

void Navigator::activate(const NavigatorInput& in, NavState previous) {
  const bool after_takeoff = previous == NavState::AutoTakeoff && takeoff_complete_;
  takeoff_complete_ = false;
  switch (in.nav_state) {
    case NavState::AutoLoiter:
      if (after_takeoff && !reposition_pending_) {
        break;  // keep holding the takeoff's target
      }
      if (reposition_pending_) {
        Vec3 p = reposition_;
        if (!std::isfinite(p.z())) p.z() = in.position.z();
        setCurrent(SetpointType::Loiter, p, reposition_yaw_, params_.acceptance_radius);
        reposition_pending_ = false;
      } else {
        setCurrent(SetpointType::Loiter, nanVec3(), kNaN, params_.acceptance_radius);
      }
      break;
    case NavState::AutoTakeoff: {
      const float z = takeoffTarget(in, takeoff_altitude_cmd_);
      takeoff_altitude_cmd_ = kNaN;
      if (!in.landed && in.position.z() <= z + kTakeoffArrivalTolerance) {
        takeoff_complete_ = true;  // already that high: hold here
        setCurrent(SetpointType::Loiter, nanVec3(), kNaN, params_.acceptance_radius);
      } else {
        setCurrent(SetpointType::Takeoff, Vec3(in.position.x(), in.position.y(), z), in.yaw,
                   params_.acceptance_radius);
      }
      break;
    }
    case NavState::AutoLand:
      setCurrent(SetpointType::Land, Vec3(land_cmd_.x(), land_cmd_.y(), groundAltitude(in)), kNaN,
                 params_.acceptance_radius);
      land_cmd_ = Vec2(kNaN, kNaN);
      break;
    case NavState::AutoRtl:
      if (!in.home.valid) {
        setCurrent(SetpointType::Land, nanVec3(), kNaN, params_.acceptance_radius);
        rtl_phase_ = RtlPhase::Land;
        break;
      }
      // The higher of the current altitude and the return altitude (NED: the smaller z).
      rtl_altitude_ = fminOf(in.position.z(), in.home.position.z() - params_.return_altitude);
      if (in.position.z() > rtl_altitude_ + params_.altitude_radius) {
        rtl_phase_ = RtlPhase::Climb;
        setCurrent(SetpointType::Position, Vec3(in.position.x(), in.position.y(), rtl_altitude_),
                   kNaN, params_.acceptance_radius);
      } else {
        rtl_phase_ = RtlPhase::Return;
        setCurrent(SetpointType::Position,
                   Vec3(in.home.position.x(), in.home.position.y(), rtl_altitude_), kNaN,
                   params_.acceptance_radius);
      }
      break;
    case NavState::AutoMission:
      if (mission_.generation() != mission_generation_ || (finished_ && in.landed)) {
        mission_generation_ = mission_.generation();
        index_ = 0;
        finished_ = false;
        reached_index_ = -1;
      }
      inserted_takeoff_ = false;
      startItem(in);
      break;
    default:
      triplet_.previous = triplet_.current;
      triplet_.current = PositionSetpoint{};
      triplet_.next = PositionSetpoint{};
      ++triplet_.id;
      break;
  }
}

void Navigator::startItem(const NavigatorInput& in) {
  item_reached_ = false;
  if (!mission_.valid()) {
    setCurrent(SetpointType::Loiter, nanVec3(), kNaN, params_.acceptance_radius);
    return;
  }
  if (finished_) {
    finishMission();
    return;
  }
  const MissionItem& item = mission_[index_];
  if (in.landed && item.command != NavCommand::Takeoff) {
    // Started on the ground: a vertical takeoff first.
    inserted_takeoff_ = true;
    setCurrent(SetpointType::Takeoff,
               Vec3(in.position.x(), in.position.y(), takeoffTarget(in, kNaN)), in.yaw,
               params_.acceptance_radius);
    return;
  }
  switch (item.command) {
    case NavCommand::Takeoff:
      setCurrent(SetpointType::Takeoff, Vec3(in.position.x(), in.position.y(), item.position.z()),
                 std::isfinite(item.yaw) ? item.yaw : in.yaw, radiusOf(item));
      break;
    case NavCommand::Land:
      setCurrent(SetpointType::Land, Vec3(item.position.x(), item.position.y(), groundAltitude(in)),
                 item.yaw, radiusOf(item));
      break;
    case NavCommand::Waypoint:
    default: {
      setCurrent(SetpointType::Position, item.position, item.yaw, radiusOf(item));
      const size_t n = index_ + 1;
      if (item.hold_time <= 0.f && n < mission_.count() &&
          mission_[n].command == NavCommand::Waypoint) {
        triplet_.next = PositionSetpoint{true, SetpointType::Position, mission_[n].position,
                                         mission_[n].yaw, radiusOf(mission_[n])};
      }
      break;
    }
  }
}

void Navigator::finishMission() {
  finished_ = true;
  index_ = mission_.count() - 1;
  const MissionItem& last = mission_[index_];
  if (last.command == NavCommand::Waypoint) {
    setCurrent(SetpointType::Loiter, last.position, last.yaw, radiusOf(last));
  } else {
    setCurrent(SetpointType::Loiter, nanVec3(), kNaN, params_.acceptance_radius);
  }
}

void Navigator::stepMission(const NavigatorInput& in) {
  if (mission_.generation() != mission_generation_) {
    active_valid_ = false;  // a new mission: start it afresh at the next step
    return;
  }
  if (!mission_.valid()) {
    return;
  }
  if (in.landed && (finished_ || mission_[index_].command == NavCommand::Land)) {
    // Landed at the end: ready to fly it again from the first item when armed again.
    index_ = 0;
    finished_ = false;
    reached_index_ = -1;
    startItem(in);
    return;
  }
  if (finished_) {
    return;
  }
  if (inserted_takeoff_) {
    if (!in.landed && reachedTakeoff(in)) {
      inserted_takeoff_ = false;
      startItem(in);
    }
    return;
  }
  const MissionItem& item = mission_[index_];
  bool advance = false;
  if (item.command == NavCommand::Takeoff) {
    advance = !in.landed && reachedTakeoff(in);
    if (advance) reached_index_ = static_cast<int>(index_);
  } else if (item.command == NavCommand::Waypoint) {
    if (!item_reached_) {
      const Vec3 d = item.position - in.position;
      const bool yaw_ok =
          !std::isfinite(item.yaw) || std::fabs(wrapPi(in.yaw - item.yaw)) <= params_.yaw_error;
      if (d.head<2>().norm() <= radiusOf(item) && std::fabs(d.z()) <= params_.altitude_radius &&
          yaw_ok) {
        item_reached_ = true;
        reached_us_ = in.time_us;
        reached_index_ = static_cast<int>(index_);
      }
    }
    advance = item_reached_ && static_cast<double>(in.time_us - reached_us_) * 1e-6 >=
                                   static_cast<double>(item.hold_time);
  }
  if (advance) {
    if (index_ + 1 >= mission_.count()) {
      finishMission();
    } else {
      ++index_;
      startItem(in);
    }
  }
}

void Navigator::stepRtl(const NavigatorInput& in) {
  if (!in.home.valid) {
    return;
  }
  if (rtl_phase_ == RtlPhase::Climb && in.position.z() <= rtl_altitude_ + params_.altitude_radius) {
    rtl_phase_ = RtlPhase::Return;
    setCurrent(SetpointType::Position,
               Vec3(in.home.position.x(), in.home.position.y(), rtl_altitude_), kNaN,
               params_.acceptance_radius);
  } else if (rtl_phase_ == RtlPhase::Return) {
    const Vec3 d = in.home.position - in.position;
    if (d.head<2>().norm() <= params_.acceptance_radius &&
        std::fabs(in.position.z() - rtl_altitude_) <= params_.altitude_radius) {
      rtl_phase_ = RtlPhase::Land;
      setCurrent(SetpointType::Land, in.home.position, kNaN, params_.acceptance_radius);
    }
  }
}

const PositionSetpointTriplet& Navigator::update(const NavigatorInput& in) {
  if (!active_valid_ || in.nav_state != active_) {
    const NavState previous = active_valid_ ? active_ : in.nav_state;
    active_ = in.nav_state;
    active_valid_ = true;
    activate(in, previous);
    return triplet_;
  }
  switch (in.nav_state) {
    case NavState::AutoTakeoff:
      if (!takeoff_complete_ && !in.landed && reachedTakeoff(in)) {
        takeoff_complete_ = true;
        setCurrent(SetpointType::Loiter, triplet_.current.position, triplet_.current.yaw,
                   params_.acceptance_radius);
      }
      break;
    case NavState::AutoMission: stepMission(in); break;
    case NavState::AutoRtl: stepRtl(in); break;
    default: break;
  }
  return triplet_;
}

}  // namespace fullact
