// Where MPC_TKO_*, MIS_TAKEOFF_ALT and MPC_Z_VEL_P_ACC flow into Takeoff.
#include "fullact/takeoff/Takeoff.hpp"

namespace fullact {

void readParams(const ParameterStore& store, TakeoffParams& out) {
  out.speed = store.getFloat(ParamId::MPC_TKO_SPEED);
  out.ramp_time = store.getFloat(ParamId::MPC_TKO_RAMP_T);
  out.altitude = store.getFloat(ParamId::MIS_TAKEOFF_ALT);
  const float z_vel_p = store.getFloat(ParamId::MPC_Z_VEL_P_ACC);
  out.ramp_start_speed = z_vel_p > 0.f ? kGravity / z_vel_p : 0.f;
}

Result configure(Takeoff& module, const ParameterStore& store) {
  TakeoffParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
