// Where MPC_TKO_*, MIS_TAKEOFF_ALT, MPC_Z_VEL_P_ACC, MPC_ACC_UP_MAX and MPC_JERK_AUTO flow into
// Takeoff.
#include "fullact/takeoff/Takeoff.hpp"

namespace fullact {

void readParams(const ParameterStore& store, TakeoffParams& out) {
  out.speed = store.getFloat(ParamId::MPC_TKO_SPEED);
  out.ramp_time = store.getFloat(ParamId::MPC_TKO_RAMP_T);
  out.altitude = store.getFloat(ParamId::MIS_TAKEOFF_ALT);
  const float z_vel_p = store.getFloat(ParamId::MPC_Z_VEL_P_ACC);
  out.ramp_start_speed = z_vel_p > 0.f ? kGravity / z_vel_p : 0.f;
  out.braking_acc = store.getFloat(ParamId::MPC_ACC_UP_MAX);
  out.braking_jerk = store.getFloat(ParamId::MPC_JERK_AUTO);
}

Result configure(Takeoff& module, const ParameterStore& store) {
  TakeoffParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
