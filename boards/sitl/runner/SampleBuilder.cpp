#include "SampleBuilder.hpp"

#include <cmath>

namespace fullact::sitl {

namespace {

std::array<double, 3> toArr(const sim::Vec3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 3> toArr(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 4> toArr(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
std::array<double, 4> toArr(const sim::Quatd& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

PlantTruth truthOf(const sim::Simulator& sim) {
  PlantTruth t;
  t.state = sim.state();
  t.wind = sim.windVelocity();
  t.contact_force = sim.forces().contact_force;
  return t;
}

LogSample buildLogSample(uint64_t time_us, const PlantTruth& truth, FlightState state,
                         const FlightControllerOutput& out, const ScenarioWaypoint* target,
                         int target_index) {
  LogSample s;
  const sim::State& x = truth.state;
  s.time_us = time_us;
  s.flying = state == FlightState::Takeoff || state == FlightState::Flying ||
             state == FlightState::Landing;
  s.position = toArr(x.position);
  s.velocity = toArr(x.velocity);
  s.q = toArr(x.attitude);
  s.rates = toArr(x.rates);
  s.q_sp = toArr(out.attitude_sp.q);
  const Vec3 e = out.attitude_sp.euler();
  s.roll_sp = e.x();
  s.pitch_sp = e.y();
  s.yaw_sp = e.z();
  s.thrust_sp_body = toArr(out.thrust_sp.thrust_body);
  s.torque_sp = toArr(out.torque_sp);
  for (int i = 0; i < LogSample::kMaxMotors; ++i) {
    s.motors[static_cast<size_t>(i)] =
        i < out.count ? out.u[static_cast<size_t>(i)] : LogSample::kNaN;
  }
  s.motor_count = out.count;
  s.nav_state = static_cast<int>(out.nav_state);
  s.att_strategy = static_cast<int>(out.attitude_sp.strategy);
  s.thr_strategy = static_cast<int>(out.thrust_sp.strategy);
  const sim::Vec3d z_b = x.attitude * sim::Vec3d::UnitZ();
  s.tilt = std::atan2(std::hypot(z_b.x(), z_b.y()), z_b.z());
  s.tilt_dir = std::hypot(z_b.x(), z_b.y()) > 1e-12 ? std::atan2(-z_b.y(), -z_b.x()) : 0.0;
  s.tilt_sp = out.attitude_sp.tilt().angle;
  s.lat_bounded = (out.thrust_sp.flags & kThrLateralBounded) != 0;
  bool sat = false;
  for (size_t i = 0; i < out.saturation_positive.size(); ++i) {
    sat = sat || out.saturation_positive[i] || out.saturation_negative[i];
  }
  s.saturated = sat;
  s.lat_thrust = out.thrust_sp.lateral;
  s.f_des = toArr(out.thrust_ned);
  s.guard_active = (out.attitude_sp.flags & kAttGuardActive) != 0;
  s.guard_deviation = out.attitude_sp.guard_deviation;
  s.push_limited = (out.flags & kFcPushLimited) != 0;
  if (target != nullptr) {
    s.pos_sp = target->position;
    s.pos_sp_yaw = degToRad(target->yaw_deg);
    s.waypoint_index = target_index;
  }
  s.wind = toArr(truth.wind);
  s.contact_force = toArr(truth.contact_force);
  return s;
}

}  // namespace fullact::sitl
