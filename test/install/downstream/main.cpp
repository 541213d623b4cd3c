// Flies one step of the public API from an installed FullAct: minimum-tilt on the worked numbers.
#include <cmath>
#include <cstdio>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

int main() {
  using namespace fullact;
  LateralThrustLimit limit;
  limit.setConstant(0.5f);
  AttitudeSetpointParams p;
  p.strategy = AttitudeStrategy::MinimumTilt;
  AttitudeSetpointGenerator gen;
  if (!gen.setParams(p).ok) return 1;
  gen.setLateralLimit(&limit);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(1.f, 1.f, -kGravity);
  const float tilt = rad2deg(gen.update(in).tilt().angle);
  std::printf("minimum-tilt %.3f deg\n", static_cast<double>(tilt));
  return std::fabs(tilt - 5.313f) < 2e-3f ? 0 : 1;
}
