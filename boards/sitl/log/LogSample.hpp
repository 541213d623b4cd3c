// One log tick of a SITL flight: what the runner hands to FlightLog (CSV + ULog) and Summary.
// Units SI, frames as the project: NED inertial, FRD body, Hamilton quaternions body -> NED (w, x,
// y, z), thrust and torque normalized (docs/design.md, "Conventions"). Angles in radians.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace fullact::sitl {

struct LogSample {
  static constexpr int kMaxMotors = 12;  // PX4 actuator_motors has 12 controls
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  uint64_t time_us{0};  // simulated time since the start of the run
  bool flying{false};   // true from takeoff on: Summary counts angles and errors only then

  // Simulated vehicle (truth).
  std::array<double, 3> position{};     // m, NED
  std::array<double, 3> velocity{};     // m/s, NED
  std::array<double, 4> q{1, 0, 0, 0};  // body -> NED, (w, x, y, z)
  std::array<double, 3> rates{};        // rad/s, body FRD

  // Attitude setpoint of the attitude-setpoint generator.
  std::array<double, 4> q_sp{1, 0, 0, 0};
  double roll_sp{0};  // rad, ZYX Euler angles of q_sp
  double pitch_sp{0};
  double yaw_sp{0};

  std::array<double, 3> thrust_sp_body{};  // normalized, body FRD
  std::array<double, 3> torque_sp{};       // normalized, body FRD

  // Rotor commands u_i; entries at index >= motor_count are logged as NaN (PX4: unused output).
  std::array<double, kMaxMotors> motors{};
  int motor_count{0};

  // FullAct status.
  int nav_state{-1};              // PX4 vehicle_status.nav_state (NavState's value)
  int att_strategy{0};            // FA_ATT_MODE in use
  int thr_strategy{0};            // FA_THR_MODE in use
  double tilt{0};                 // rad, tilt of the vehicle (angle of z_B from down)
  double tilt_dir{0};             // rad, direction of the vehicle's tilt from North toward East
  double tilt_sp{0};              // rad, tilt of the attitude setpoint
  bool lat_bounded{false};        // the thrust strategy had to bound the lateral thrust this tick
  bool saturated{false};          // the allocation could not meet the demand (rotor limits hit)
  double lat_thrust{0};           // normalized, magnitude of the body-lateral thrust setpoint
  std::array<double, 3> f_des{};  // normalized, desired thrust F_des^I (NED, gravity included)
  bool guard_active{false};       // the feasibility guard is turning the prescribed attitude
  double guard_deviation{0};      // rad, by how much
  bool push_limited{false};       // the bounded push holds the horizontal thrust down

  // Position controller setpoint (NaN components: not controlled).
  std::array<double, 3> pos_sp{kNaN, kNaN, kNaN};  // m, NED
  double pos_sp_yaw{kNaN};                         // rad
  int waypoint_index{-1};  // index of the waypoint being flown to, -1 before the first / none

  // Environment (truth).
  std::array<double, 3> wind{};           // m/s, NED
  std::array<double, 3> contact_force{};  // N, NED, force of the walls on the vehicle
};

// ZYX Euler angles (roll, pitch, yaw) of a unit quaternion (w, x, y, z), double precision; the same
// convention and pitch = +-90 deg handling as fullact::eulerFromRotation.
inline std::array<double, 3> eulerZYX(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r20 = 2.0 * (x * z - w * y);
  const double pitch = std::asin(std::fmax(-1.0, std::fmin(1.0, -r20)));
  const double half_pi = 1.57079632679489661923;
  if (std::fabs(pitch - half_pi) < 1e-3 || std::fabs(pitch + half_pi) < 1e-3) {
    const double r02 = 2.0 * (x * z + w * y);
    const double r12 = 2.0 * (y * z - w * x);
    const double s = pitch > 0 ? 1.0 : -1.0;
    return {0.0, pitch, std::atan2(s * r12, s * r02)};
  }
  const double r21 = 2.0 * (y * z + w * x);
  const double r22 = 1.0 - 2.0 * (x * x + y * y);
  const double r10 = 2.0 * (x * y + w * z);
  const double r00 = 1.0 - 2.0 * (y * y + z * z);
  return {std::atan2(r21, r22), pitch, std::atan2(r10, r00)};
}

// Tilt angle of an attitude: angle between its body z axis and NED down, in [0, pi].
inline double tiltAngle(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double n = w * w + x * x + y * y + z * z;
  // Down component of body z in NED, valid for a quaternion that is not exactly unit.
  const double r22 = (w * w - x * x - y * y + z * z) / (n > 0 ? n : 1.0);
  return std::acos(std::fmax(-1.0, std::fmin(1.0, r22)));
}

}  // namespace fullact::sitl
