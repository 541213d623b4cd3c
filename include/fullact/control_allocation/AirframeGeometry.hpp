// Rotor geometry of a multirotor airframe, as described by PX4's CA_ROTORn_* parameters.
//
// Rotor i pushes ct_i * u_i newtons along its unit axis a_i (body FRD) from position p_i, and its
// drag torque is km_i times its thrust about -a_i (PX4 sign convention: km > 0 for a
// counter-clockwise rotor seen from the side its thrust points to). Commands u_i lie in [u_min_i,
// 1], or in [-1, 1] for a bidirectional (reversible) rotor.
#pragma once

#include <array>
#include <cstdint>

#include "fullact/common/math.hpp"

namespace fullact {

constexpr int kMaxRotors = 12;

struct RotorGeometry {
  Vec3 position{0.f, 0.f, 0.f};  // m, body FRD
  Vec3 axis{0.f, 0.f, -1.f};  // thrust direction, body FRD; any non-zero length, normalized on use
  float ct{0.f};              // N, thrust at u = 1
  float km{0.f};              // m, drag torque per newton of thrust; sign = spin direction
  float u_min{0.f};           // idle command of a unidirectional rotor, in [0, 1)
  bool bidirectional{false};  // command range [-1, 1] instead of [u_min, 1]
};

struct AirframeGeometry {
  int count{0};
  RotorGeometry rotors[kMaxRotors]{};  // (a built-in array: indexed by int rotor numbers)
};

// Checks a geometry: count in [1, kMaxRotors], finite values, non-zero axes, ct > 0, u_min in [0,
// 1), no two rotors at the same position with the same axis. The message names the first problem
// found.
Result validateGeometry(const AirframeGeometry& geometry);

// Parameter lookup used by geometryFromParameters: returns false when `name` does not exist.
// Integer parameters (CA_ROTOR_COUNT, CA_R_REV) are read through the same float interface.
using ParameterLookup = bool (*)(void* ctx, const char* name, float* out);

// Reads CA_ROTOR_COUNT, CA_ROTORn_{PX,PY,PZ,AX,AY,AZ,CT,KM,MIN} and CA_R_REV (bit n set: rotor n is
// bidirectional) through `get`, then validates. `out` is left unchanged on failure.
Result geometryFromParameters(ParameterLookup get, void* ctx, AirframeGeometry& out);

}  // namespace fullact
