// Where MPC_LAND_SPEED and the takeoff and land detector parameters flow into the commander.
#include "fullact/commander/Commander.hpp"

namespace fullact {

void readParams(const ParameterStore& store, CommanderParams& out) {
  out.land_speed = store.getFloat(ParamId::MPC_LAND_SPEED);
  readParams(store, out.takeoff);
  readParams(store, out.land_detector);
}

Result configure(Commander& module, const ParameterStore& store) {
  CommanderParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
