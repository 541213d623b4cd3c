// Flight after a confirmed rotor failure (FA_FAIL_MODE 1, docs/control.md "Rotor failures").
//
// When the remaining rotors cannot push along -z_B with zero torque, they may still push with zero
// torque along another body axis n_f (ZeroTorqueThrust): like PX4's full-tilt about -z_B, this
// module tilts n_f onto the demanded thrust F_des and asks the allocation for thrust along n_f
// only, so its thrust level always has an attainable target. The rotation about n_f (the heading)
// is given up: the attitude setpoint is the smallest rotation that brings the present n_f onto
// F_des, so the attitude loop never winds the heading round toward a yaw it cannot hold.
#pragma once

#include <cstdint>

#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct FailureFlightParams {
  bool enabled{true};  // FA_FAIL_MODE 1

  Result validate() const { return Result::success(); }
};

void readParams(const ParameterStore& store, FailureFlightParams& out);

struct FailureFlightSetpoint {
  Quat q{Quat::Identity()};         // attitude setpoint, body -> NED
  Vec3 thrust_body{0.f, 0.f, 0.f};  // normalized, along n_f
};

class FailureFlight {
 public:
  // [rad] Largest attitude error the setpoint asks for (about 0.65 rad/s at MC_ROLL_P 6.5).
  static constexpr float kMaxTurn = 0.1f;

  Result setParams(const FailureFlightParams& params);  // refused: previous ones kept
  const FailureFlightParams& params() const { return params_; }

  // The rotors that zero torque needs stopped, from the effectiveness with the failed rotors out
  // and every minimum at 0 (Effectiveness::setFailedRotors(mask, 0)): those at 0 in the largest
  // zero-torque thrust. An ESC runs a rotor at idle or above, or not at all, so such a rotor is
  // taken out with the failed ones rather than left at a command it cannot follow. 0 when the mode
  // is off, no rotor failed or the rest is still fully actuated (it flies its strategy). One LP.
  uint32_t rotorsToStop(const Effectiveness& eff_zero_min) const;

  // After each change of the failed-rotor mask (stopped rotors included): finds n_f (one LP).
  // Active when a rotor is out, the mode is on, the rest is underactuated and some zero-torque
  // thrust exists.
  void setEffectiveness(const Effectiveness& eff);
  bool active() const { return active_; }
  const Vec3& axis() const { return axis_; }         // n_f, unit, body FRD
  float axisThrust() const { return axis_thrust_; }  // largest zero-torque thrust along n_f

  // F_des (normalized, NED) and the present attitude to the setpoint. A demand with no component
  // along the present n_f gives zero thrust; a zero demand keeps the attitude.
  FailureFlightSetpoint update(const Vec3& thrust_ned, const Quat& q_current) const;

  // The rate setpoint for the rate loop: while active, its component about n_f is the measured
  // one, so the rate loop never fights the rotation about the thrust axis (which the rotors can
  // hardly act on) with roll and pitch torque. Unchanged when inactive.
  Vec3 rateSetpoint(const Vec3& rate_sp, const Vec3& body_rates) const {
    return active_ ? Vec3(rate_sp + axis_ * axis_.dot(body_rates - rate_sp)) : rate_sp;
  }

 private:
  FailureFlightParams params_{};
  Vec3 axis_{0.f, 0.f, -1.f};
  float axis_thrust_{0.f};
  bool active_{false};
};

Result configure(FailureFlight& module, const ParameterStore& store);

}  // namespace fullact
