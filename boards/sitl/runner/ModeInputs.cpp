#include "ModeInputs.hpp"

#include <cmath>
#include <cstdio>

namespace fullact::sitl {

namespace {

Vec3 toVec3f(const ScenarioVec3& v) {
  return Vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

// Steps through a time line: the entry in force at `t` (the last one with time_s <= t).
template <typename E>
const E* due(const std::vector<E>& line, size_t& next, double t, const E* current) {
  while (next < line.size() && line[next].time_s <= t) {
    current = &line[next++];
  }
  return current;
}

}  // namespace

bool missionOf(const Scenario& sc, std::vector<MissionItem>& items, size_t& first_waypoint,
               std::string& why) {
  items.clear();
  if (!sc.initial_in_air && sc.takeoff_alt_m > 0.0) {
    MissionItem t;
    t.command = NavCommand::Takeoff;
    t.position = Vec3(kNaN, kNaN, static_cast<float>(sc.initial_position[2] - sc.takeoff_alt_m));
    items.push_back(t);
  }
  first_waypoint = items.size();
  for (const ScenarioWaypoint& w : sc.waypoints) {
    MissionItem m;
    m.command = NavCommand::Waypoint;
    m.position = toVec3f(w.position);
    m.yaw = deg2rad(static_cast<float>(w.yaw_deg));
    m.acceptance_radius = static_cast<float>(w.acceptance_m);
    m.hold_time = static_cast<float>(w.hold_s);
    items.push_back(m);
  }
  if (sc.land_at_end && !sc.waypoints.empty()) {
    MissionItem l;
    l.command = NavCommand::Land;
    l.position = toVec3f(sc.waypoints.back().position);
    items.push_back(l);
  }
  if (items.size() > Mission::kMaxItems) {
    why = "mission: " + std::to_string(items.size()) + " items, at most " +
          std::to_string(Mission::kMaxItems);
    return false;
  }
  return true;
}

bool navStateOf(const std::string& word, NavState& out) {
  static const struct {
    const char* word;
    NavState mode;
  } kWords[] = {{"manual", NavState::Manual},       {"stabilized", NavState::Stabilized},
                {"altctl", NavState::Altctl},       {"posctl", NavState::Posctl},
                {"acro", NavState::Acro},           {"offboard", NavState::Offboard},
                {"mission", NavState::AutoMission}, {"hold", NavState::AutoLoiter},
                {"rtl", NavState::AutoRtl},         {"land", NavState::AutoLand},
                {"takeoff", NavState::AutoTakeoff}};
  for (const auto& w : kWords) {
    if (word == w.word) {
      out = w.mode;
      return true;
    }
  }
  return false;
}

ModeInputs::ModeInputs(const Scenario& sc) : sc_(sc) {}

bool ModeInputs::start(FlightController& fc, std::string& why) {
  if (!sc_.mission) {
    return true;
  }
  std::vector<MissionItem> items;
  if (!missionOf(sc_, items, first_waypoint_, why)) {
    return false;
  }
  if (const Result r = fc.setMission(items.data(), items.size()); !r) {
    why = std::string("mission: ") + r.message;
    return false;
  }
  if (const Result r = fc.setMode(NavState::AutoMission); !r) {
    why = std::string("mission mode: ") + r.message;
    return false;
  }
  return true;
}

void ModeInputs::update(uint64_t t_us, FlightController& fc, std::vector<std::string>& notes) {
  const double t = static_cast<double>(t_us) * 1e-6;
  sticks_ = due(sc_.sticks, sticks_next_, t, sticks_);
  if (sticks_ != nullptr && !sticks_->lost &&
      (!sticks_ever_ || t_us - sticks_sent_us_ >= kSticksPeriodUs)) {
    ManualControlSetpoint m;
    m.timestamp_us = t_us;
    m.roll = static_cast<float>(sticks_->roll);
    m.pitch = static_cast<float>(sticks_->pitch);
    m.yaw = static_cast<float>(sticks_->yaw);
    m.throttle = static_cast<float>(sticks_->throttle);
    fc.setManualControl(m);
    sticks_sent_us_ = t_us;
    sticks_ever_ = true;
  }
  offboard_ = due(sc_.offboard, offboard_next_, t, offboard_);
  const auto period = static_cast<uint64_t>(std::llround(1e6 / sc_.offboard_rate_hz));
  if (offboard_ != nullptr && !offboard_->lost &&
      (!offboard_ever_ || t_us - offboard_sent_us_ >= period)) {
    TrajectorySetpoint sp;
    sp.position = toVec3f(offboard_->position);
    sp.velocity = toVec3f(offboard_->velocity);
    sp.acceleration = toVec3f(offboard_->acceleration);
    sp.yaw =
        std::isnan(offboard_->yaw_deg) ? kNaN : deg2rad(static_cast<float>(offboard_->yaw_deg));
    fc.setOffboardSetpoint(sp, t_us);
    offboard_sent_us_ = t_us;
    offboard_ever_ = true;
  }
  while (mode_next_ < sc_.mode_changes.size() && sc_.mode_changes[mode_next_].time_s <= t) {
    const ScenarioModeChange& m = sc_.mode_changes[mode_next_++];
    NavState mode = NavState::AutoLoiter;
    if (!navStateOf(m.mode, mode)) {
      notes.push_back(sc_.path + ":" + std::to_string(m.line) + ": unknown mode '" + m.mode + "'");
      continue;
    }
    if (const Result r = fc.setMode(mode); !r) {
      char at[32];
      std::snprintf(at, sizeof at, "t = %.3f s: ", t);
      notes.push_back(at + m.mode + ": " + r.message);
    }
  }
}

int ModeInputs::waypointOfItem(int item) const {
  const int w = item - static_cast<int>(first_waypoint_);
  return item < 0 || w < 0 || w >= static_cast<int>(sc_.waypoints.size()) ? -1 : w;
}

}  // namespace fullact::sitl
