// Where MPC_XY_CRUISE, MPC_Z_V_AUTO_UP/DN, MPC_ACC_HOR, MPC_ACC_UP_MAX/DOWN_MAX and MPC_JERK_AUTO
// flow into the trajectory generator.
#include "fullact/motion_planning/PositionSmoothing.hpp"

namespace fullact {

void readParams(const ParameterStore& store, PositionSmoothingParams& out) {
  out.cruise_xy = store.getFloat(ParamId::MPC_XY_CRUISE);
  out.v_up = store.getFloat(ParamId::MPC_Z_V_AUTO_UP);
  out.v_down = store.getFloat(ParamId::MPC_Z_V_AUTO_DN);
  out.acc_xy = store.getFloat(ParamId::MPC_ACC_HOR);
  out.acc_up = store.getFloat(ParamId::MPC_ACC_UP_MAX);
  out.acc_down = store.getFloat(ParamId::MPC_ACC_DOWN_MAX);
  out.jerk = store.getFloat(ParamId::MPC_JERK_AUTO);
}

Result configure(PositionSmoothing& module, const ParameterStore& store) {
  PositionSmoothingParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
