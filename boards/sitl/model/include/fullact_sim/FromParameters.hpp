// Builds the simulated vehicle from the same parameters the controller uses, so the plant's rotor
// geometry and thrust match the controller's effectiveness model by construction.
#pragma once

#include <string>

#include "fullact_sim/Vehicle.hpp"

namespace fullact::sim {

// Parameter lookup by name (fullact::ParameterStore::lookup has this signature). Returns false when
// the name is unknown. Integer parameters are read through the float.
using ParamGetter = bool (*)(void* ctx, const char* name, float* out);

// Reads CA_ROTOR_COUNT, CA_ROTORn_{PX,PY,PZ,AX,AY,AZ,CT,KM,MIN} (n from 0), CA_R_REV (bit n:
// rotor n bidirectional) and SIH_{MASS,IXX,IYY,IZZ,IXY,IXZ,IYZ,T_TAU_UP,T_TAU_DN,W_MAX,KDV,KDW,
// ROD_X,ROD_Y,ROD_Z}. Rotor n gets kf = CT / SIH_W_MAX^2 (so its steady thrust is CT u),
// w_min = SIH_W_MAX sqrt(MIN) (0 for a bidirectional rotor), the axis normalised.
// Fills `out` on success; otherwise false with the problem (missing parameter, or the checkVehicle
// message) in `why`, and `out` unchanged.
[[nodiscard]] bool vehicleFromParameters(ParamGetter get, void* ctx, VehicleDesc& out,
                                         std::string& why);

}  // namespace fullact::sim
