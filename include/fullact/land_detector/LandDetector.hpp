// Land detector (the part of PX4's MulticopterLandDetector this cascade needs): on the ground the
// descent stops while the controller keeps asking for it, so the vertical velocity integrator winds
// the thrust well below hover. Landed = nearly still with the thrust below 60 % of hover, held for
// the trigger time.
#pragma once

#include "fullact/common/math.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct LandDetectorParams {
  float trigger_time{2.f};   // [s] the condition must hold this long (COM_DISARM_LAND), >= 0
  float hover_thrust{0.5f};  // MPC_THR_HOVER, (0, 1]

  Result validate() const;
};

void readParams(const ParameterStore& store, LandDetectorParams& out);

class LandDetector {
 public:
  Result setParams(const LandDetectorParams& params);  // refused: previous ones kept
  const LandDetectorParams& params() const { return params_; }

  // One step of dt [s] with the measured velocity (NED) and the collective thrust setpoint's
  // vertical component (NED, normalized: negative is upward). Returns landed().
  bool update(float dt, const Vec3& velocity, float thrust_z);
  bool landed() const { return landed_; }
  void reset() {
    time_ = 0.f;
    landed_ = false;
  }

 private:
  LandDetectorParams params_{};
  float time_{0.f};  // [s] the condition has held
  bool landed_{false};
};

Result configure(LandDetector& module, const ParameterStore& store);

}  // namespace fullact
