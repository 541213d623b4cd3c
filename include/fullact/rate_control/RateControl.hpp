// Body rate control with PX4's semantics (PX4 src/lib/rate_control): PID with the D term on the
// measured angular acceleration, feed-forward on the rate setpoint, an integrator that is limited,
// attenuated for large errors and frozen in the direction in which the allocation saturates.
//
// Output: the torque setpoint in normalized torque (1 = full collective thrust acting on a lever of
// one arm length; the allocation's normalized effectiveness uses the same unit).
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

// PID, feed-forward and integrator limit per body axis (roll, pitch, yaw), all finite and >= 0.
// PX4's K form (MC_*RATE_K multiplies P, I and D) is folded in by readParams.
struct RateControlParams {
  Vec3 gain_p{0.15f, 0.15f, 0.2f};
  Vec3 gain_i{0.2f, 0.2f, 0.1f};
  Vec3 gain_d{0.003f, 0.003f, 0.f};
  Vec3 gain_ff{0.f, 0.f, 0.f};
  Vec3 int_lim{0.3f, 0.3f, 0.3f};  // MC_RR_INT_LIM, MC_PR_INT_LIM, MC_YR_INT_LIM

  Result validate() const;
};

void readParams(const ParameterStore& store, RateControlParams& out);

// Per-axis saturation reported by the allocation: bit i set = axis i (roll, pitch, yaw) could not
// be produced in the positive / negative direction.
struct TorqueSaturation {
  uint8_t positive{0};
  uint8_t negative{0};
};

class RateControl {
 public:
  // Refused values keep the old ones. The integrator is clamped into a new limit at once.
  Result setParams(const RateControlParams& params);
  const RateControlParams& params() const { return params_; }
  // setParams with the other values kept.
  Result setPidGains(const Vec3& p, const Vec3& i, const Vec3& d);
  Result setIntegratorLimit(const Vec3& limit);
  Result setFeedForwardGain(const Vec3& ff);

  // From the allocation of the previous step; used by the next update().
  void setSaturationStatus(const TorqueSaturation& saturation) { saturation_ = saturation; }

  // rate, rate_sp [rad/s], angular_accel [rad/s^2] (body FRD), dt [s]. landed freezes the
  // integrator (PX4 does so to avoid winding up on the ground). A non-finite input gives zero
  // torque and leaves the integrator alone.
  Vec3 update(const Vec3& rate, const Vec3& rate_sp, const Vec3& angular_accel, float dt,
              bool landed);

  void resetIntegral() { rate_int_.setZero(); }
  const Vec3& integral() const { return rate_int_; }

 private:
  void updateIntegral(Vec3 rate_error, float dt);

  RateControlParams params_{};
  Vec3 rate_int_{0.f, 0.f, 0.f};
  TorqueSaturation saturation_{};
};

Result configure(RateControl& module, const ParameterStore& store);

}  // namespace fullact
