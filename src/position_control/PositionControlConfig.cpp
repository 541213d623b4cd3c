// Where the MPC_* parameters flow into PositionControl (PX4: MulticopterPositionControl's
// parameters_update).
#include "fullact/position_control/PositionControl.hpp"

namespace fullact {

void readParams(const ParameterStore& store, PositionControlParams& out) {
  auto f = [&store](ParamId id) { return store.getFloat(id); };
  const float xy_p = f(ParamId::MPC_XY_P);
  out.pos_p = Vec3(xy_p, xy_p, f(ParamId::MPC_Z_P));
  const float vxy_p = f(ParamId::MPC_XY_VEL_P_ACC);
  const float vxy_i = f(ParamId::MPC_XY_VEL_I_ACC);
  const float vxy_d = f(ParamId::MPC_XY_VEL_D_ACC);
  out.vel_p = Vec3(vxy_p, vxy_p, f(ParamId::MPC_Z_VEL_P_ACC));
  out.vel_i = Vec3(vxy_i, vxy_i, f(ParamId::MPC_Z_VEL_I_ACC));
  out.vel_d = Vec3(vxy_d, vxy_d, f(ParamId::MPC_Z_VEL_D_ACC));
  out.vel_max_xy = f(ParamId::MPC_XY_VEL_MAX);
  out.vel_max_up = f(ParamId::MPC_Z_VEL_MAX_UP);
  out.vel_max_down = f(ParamId::MPC_Z_VEL_MAX_DN);
  out.thr_min = f(ParamId::MPC_THR_MIN);
  out.thr_max = f(ParamId::MPC_THR_MAX);
  out.hover_thrust = f(ParamId::MPC_THR_HOVER);
  out.thr_xy_margin = f(ParamId::MPC_THR_XY_MARG);
  out.tilt_max = deg2rad(f(ParamId::MPC_TILTMAX_AIR));
}

Result configure(PositionControl& module, const ParameterStore& store) {
  PositionControlParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
