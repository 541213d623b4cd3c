// Where FA_THR_MODE, FA_PROJ_AXES and the hover thrust flow into the Thrust Setpoint Generator.
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

namespace fullact {

static_assert(paramMeta(ParamId::FA_THR_MODE).min == 0.f &&
                  paramMeta(ParamId::FA_THR_MODE).max ==
                      static_cast<float>(kThrustStrategyCount - 1),
              "FA_THR_MODE's range must cover exactly the ThrustStrategy values");

void readParams(const ParameterStore& store, ThrustSetpointParams& out) {
  out.strategy = static_cast<ThrustStrategy>(store.getInt(ParamId::FA_THR_MODE));
  out.projection = static_cast<ProjectionAxes>(store.getInt(ParamId::FA_PROJ_AXES));
  out.hover_thrust = store.getFloat(ParamId::MPC_THR_HOVER);
}

Result configure(ThrustSetpointGenerator& module, const ParameterStore& store) {
  ThrustSetpointParams p = module.params();
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
