// Where COM_DISARM_LAND and MPC_THR_HOVER flow into the land detector.
#include "fullact/land_detector/LandDetector.hpp"

namespace fullact {

void readParams(const ParameterStore& store, LandDetectorParams& out) {
  out.trigger_time = store.getFloat(ParamId::COM_DISARM_LAND);
  out.hover_thrust = store.getFloat(ParamId::MPC_THR_HOVER);
}

Result configure(LandDetector& module, const ParameterStore& store) {
  LandDetectorParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
