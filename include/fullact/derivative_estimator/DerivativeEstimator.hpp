// Derivative of a sampled 3-vector, low-pass filtered (first order): the velocity derivative for
// the position loop's D term (PX4: MPC_VELD_LP) and the angular acceleration for the rate loop's
// (PX4 sensors: IMU_DGYRO_CUTOFF). A non-finite sample is skipped; the first sample after reset()
// only primes the difference.
#pragma once

#include "fullact/common/math.hpp"

namespace fullact {

class DerivativeEstimator {
 public:
  // [Hz], >= 0; 0 disables the filter (the raw difference quotient).
  Result setCutoff(float cutoff_hz);
  float cutoff() const { return cutoff_hz_; }

  // Adds the sample x taken dt [s] after the previous one; returns the filtered derivative.
  const Vec3& update(float dt, const Vec3& x);
  const Vec3& value() const { return derivative_; }

  void reset();

 private:
  float cutoff_hz_{0.f};
  Vec3 previous_{0.f, 0.f, 0.f};
  Vec3 derivative_{0.f, 0.f, 0.f};
  bool primed_{false};
};

}  // namespace fullact
