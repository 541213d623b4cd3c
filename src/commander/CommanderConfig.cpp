// Where COM_RC_LOSS_T, COM_OF_LOSS_T, COM_FAIL_ACT_T and the land detector's parameters flow into
// the commander.
#include "fullact/commander/Commander.hpp"

namespace fullact {

void readParams(const ParameterStore& store, CommanderParams& out) {
  readParams(store, out.land_detector);
  out.rc_loss_timeout = store.getFloat(ParamId::COM_RC_LOSS_T);
  out.offboard_loss_timeout = store.getFloat(ParamId::COM_OF_LOSS_T);
  out.failsafe_delay = store.getFloat(ParamId::COM_FAIL_ACT_T);
}

Result configure(Commander& module, const ParameterStore& store) {
  CommanderParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
