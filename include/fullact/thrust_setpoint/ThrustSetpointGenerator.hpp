// Thrust Setpoint Generator (paper section 4).
//
// Rotates the desired thrust F_des^I into the body frame and, for laterally bounded (LBF) vehicles,
// bounds its lateral part (body x-y plane) to the limit F_lmax:
//   Rotate      F_sp^B = R_BI F_des^I, not bounded (flag only).
//   Method 1    keep the desired vertical thrust: the vertical part's lateral component is used
//   first,
//               the horizontal part is scaled down to fit what remains.
//   Method 2    keep the acceleration direction: hover thrust is the baseline, the rest
//               (F_des - F_hov) is scaled down to fit what the baseline leaves.
// The result's lateral part never exceeds the limit (to float rounding); when the demand is
// feasible R F_sp^B = F_des^I exactly. See docs/strategies.md for the derivation and the cases the
// paper leaves open.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

// Values of FA_THR_MODE.
enum class ThrustStrategy : uint8_t {
  RotateOnly = 0,
  KeepVertical = 1,   // paper Method 1
  KeepDirection = 2,  // paper Method 2
};
constexpr int kThrustStrategyCount = 3;
const char* toString(ThrustStrategy s);

// Values of FA_PROJ_AXES.
enum class ProjectionAxes : uint8_t { Setpoint = 0, Current = 1 };

struct ThrustSetpointParams {
  ThrustStrategy strategy{ThrustStrategy::KeepVertical};  // FA_THR_MODE
  ProjectionAxes projection{ProjectionAxes::Current};     // FA_PROJ_AXES
  float hover_thrust{0.5f};                               // MPC_THR_HOVER, normalized, (0, 1]

  Result validate() const;
};

// Reads this struct's values from the store (FA_* values (and MPC_THR_HOVER)), without validation.
void readParams(const ParameterStore& store, ThrustSetpointParams& out);

enum ThrustSetpointFlags : uint16_t {
  kThrInputInvalid = 1u << 0,        // non-finite input: output held
  kThrLateralBounded = 1u << 1,      // the lateral part was scaled down to the limit
  kThrLateralExceeded = 1u << 2,     // rotate-only output is beyond the limit (not bounded)
  kThrBaselineInfeasible = 1u << 3,  // the kept part alone (vertical / hover) exceeds the limit:
                                     // its lateral part was clipped, the method's promise is lost
};

struct ThrustSetpoint {
  Vec3 thrust_body{0.f, 0.f, -0.5f};  // F_sp^B, body FRD, normalized
  float lateral{0.f};                 // |lateral part of F_sp^B|
  float lateral_limit{0.f};           // F_lmax used for this output
  float margin{0.f};                  // lateral_limit - lateral (negative only for rotate-only)
  ThrustStrategy strategy{ThrustStrategy::KeepVertical};
  uint16_t flags{0};
};

class ThrustSetpointGenerator {
 public:
  Result setParams(const ThrustSetpointParams& params);  // refused values keep the old ones
  const ThrustSetpointParams& params() const { return params_; }

  // Shared with the Attitude Setpoint Generator; must outlive the generator. nullptr: no lateral
  // capacity.
  void setLateralLimit(const LateralThrustLimit* limit) { limit_ = limit; }

  // q_setpoint / q_current: the attitude setpoint and the measured attitude; FA_PROJ_AXES picks the
  // one F_des^I is projected on.
  ThrustSetpoint update(const Vec3& thrust_ned, const Quat& q_setpoint, const Quat& q_current);

  // The steady-state computation on a given projection attitude, without the input checks.
  static ThrustSetpoint compute(const ThrustSetpointParams& p, const Vec3& thrust_ned,
                                const Quat& q_projection, const LateralThrustLimit* limit);

  void reset();

 private:
  ThrustSetpointParams params_{};
  const LateralThrustLimit* limit_{nullptr};
  ThrustSetpoint last_{};
  bool have_last_{false};
};

// readParams, then setParams (refused: the previous parameters stay in force).
Result configure(ThrustSetpointGenerator& module, const ParameterStore& store);

}  // namespace fullact
