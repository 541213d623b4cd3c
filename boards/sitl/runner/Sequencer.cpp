#include "Sequencer.hpp"

#include <algorithm>

namespace fullact::sitl {

Sequencer::Sequencer(const Scenario& sc) : waypoints_(sc.waypoints), land_at_end_(sc.land_at_end) {
  setParameterChanges(sc.parameter_changes);
}

void Sequencer::setParameterChanges(std::vector<ScenarioParamChange> changes) {
  changes_ = std::move(changes);
  std::stable_sort(changes_.begin(), changes_.end(),
                   [](const ScenarioParamChange& a, const ScenarioParamChange& b) {
                     return a.time_s < b.time_s;
                   });
  next_change_ = 0;
}

SequencerStep Sequencer::update(double t, const sim::Vec3d& position, bool flying) {
  SequencerStep step;
  step.changes_begin = next_change_;
  while (next_change_ < changes_.size() && changes_[next_change_].time_s <= t) {
    ++next_change_;
  }
  step.changes_end = next_change_;

  if (flying && index_ < waypoints_.size()) {
    const ScenarioWaypoint& w = waypoints_[index_];
    if (started_ < 0.0) {
      started_ = t;
      step.activated = &w;
    }
    const double dist = (position - sim::Vec3d(w.position[0], w.position[1], w.position[2])).norm();
    if (reached_ < 0.0 && dist < w.acceptance_m) {
      reached_ = t;
      step.reached = static_cast<int>(index_);
    }
    const bool held = reached_ >= 0.0 && t - reached_ >= w.hold_s;
    const bool timed_out = w.timeout_s > 0.0 && t - started_ >= w.timeout_s;
    if (held || timed_out) {
      ++index_;
      started_ = -1.0;
      reached_ = -1.0;
    }
  } else if (land_at_end_ && !landing_ && flying && done()) {
    landing_ = true;
    step.land = true;
  }
  return step;
}

int Sequencer::targetIndex() const {
  if (waypoints_.empty()) {
    return -1;
  }
  return static_cast<int>(std::min(index_, waypoints_.size() - 1));
}

const ScenarioWaypoint* Sequencer::target() const {
  const int i = targetIndex();
  return i < 0 ? nullptr : &waypoints_[static_cast<size_t>(i)];
}

TrajectorySetpoint waypointSetpoint(const ScenarioWaypoint& wp) {
  TrajectorySetpoint sp;
  sp.position = Vec3(static_cast<float>(wp.position[0]), static_cast<float>(wp.position[1]),
                     static_cast<float>(wp.position[2]));
  sp.yaw = deg2rad(static_cast<float>(wp.yaw_deg));
  if (wp.has_attitude) {
    sp.attitude = quatFromEuler(deg2rad(static_cast<float>(wp.roll_deg)),
                                deg2rad(static_cast<float>(wp.pitch_deg)), sp.yaw);
  }
  return sp;
}

}  // namespace fullact::sitl
