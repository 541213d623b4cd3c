#include "fullact/land_detector/LandDetector.hpp"

namespace fullact {

namespace {
constexpr float kMaxClimbRate = 0.1f;        // [m/s] |vertical speed| below this ...
constexpr float kMaxHorizontalSpeed = 0.3f;  // [m/s] ... and horizontal speed below this ...
constexpr float kLowThrustFraction = 0.6f;   // ... with the thrust below this fraction of hover
}  // namespace

Result LandDetectorParams::validate() const {
  if (!(trigger_time >= 0.f) || !std::isfinite(trigger_time)) {
    return Result::failure("COM_DISARM_LAND: landing trigger time must be >= 0");
  }
  if (!(hover_thrust > 0.f) || !(hover_thrust <= 1.f)) {
    return Result::failure("MPC_THR_HOVER: hover thrust must be within (0, 1]");
  }
  return Result::success();
}

Result LandDetector::setParams(const LandDetectorParams& params) {
  const Result r = params.validate();
  if (r) {
    params_ = params;
  }
  return r;
}

bool LandDetector::update(float dt, const Vec3& velocity, float thrust_z) {
  const bool still =
      std::fabs(velocity.z()) < kMaxClimbRate && velocity.head<2>().norm() < kMaxHorizontalSpeed;
  const bool low_thrust = -thrust_z < kLowThrustFraction * params_.hover_thrust;
  time_ = (still && low_thrust && dt > 0.f) ? time_ + dt : 0.f;  // (NaN fails the tests: not still)
  landed_ = time_ > 0.f && time_ >= params_.trigger_time;
  return landed_;
}

}  // namespace fullact
