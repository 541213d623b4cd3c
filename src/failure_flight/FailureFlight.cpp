#include "fullact/failure_flight/FailureFlight.hpp"

#include "fullact/control_allocation/ZeroTorqueThrust.hpp"

namespace fullact {

Result FailureFlight::setParams(const FailureFlightParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

uint32_t FailureFlight::rotorsToStop(const Effectiveness& eff_zero_min) const {
  if (!params_.enabled || !eff_zero_min.valid() || eff_zero_min.failedRotors() == 0u ||
      eff_zero_min.fullyActuated()) {
    return 0u;
  }
  Effectiveness::RotorVector u;
  if (zeroTorqueThrust(eff_zero_min, &u).isZero()) {
    return 0u;
  }
  uint32_t stop = 0u;
  for (int j = 0; j < eff_zero_min.rotorCount(); ++j) {
    const bool out = ((eff_zero_min.failedRotors() >> j) & 1u) != 0u;
    // (a vertex of the LP: a rotor there is at 0 up to round-off)
    if (!out && eff_zero_min.uMin()(j) >= 0.f && u(j) < 1e-4f) {
      stop |= 1u << j;
    }
  }
  return stop;
}

void FailureFlight::setEffectiveness(const Effectiveness& eff) {
  active_ = false;
  axis_ = Vec3(0.f, 0.f, -1.f);
  axis_thrust_ = 0.f;
  if (!params_.enabled || !eff.valid() || eff.failedRotors() == 0u || eff.fullyActuated()) {
    return;
  }
  const Vec3 f = zeroTorqueThrust(eff);
  const float n = f.norm();
  if (n > 1e-4f) {
    axis_ = f / n;
    axis_thrust_ = n;
    active_ = true;
  }
}

FailureFlightSetpoint FailureFlight::update(const Vec3& thrust_ned, const Quat& q_current) const {
  FailureFlightSetpoint out;
  out.q = q_current;
  const Vec3 axis_ned = q_current * axis_;
  const float along = thrust_ned.dot(axis_ned);
  const float n = thrust_ned.norm();
  if (!(n > 1e-6f) || !thrust_ned.allFinite()) {
    return out;
  }
  // The thrust axis is turned the shortest way onto F_des; the rotation about it stays as it is.
  // The step is bounded so that the torque of a large turn stays small: every roll and pitch
  // torque comes with a yaw torque the rotors cannot choose (docs/control.md).
  Eigen::AngleAxisf turn(Quat::FromTwoVectors(axis_ned, thrust_ned / n));
  turn.angle() = std::fmin(turn.angle(), kMaxTurn);
  out.q = (Quat(turn) * q_current).normalized();
  out.thrust_body = axis_ * (along > 0.f ? along : 0.f);
  return out;
}

}  // namespace fullact
