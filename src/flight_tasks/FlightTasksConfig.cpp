// Where the flight tasks' parameters (MPC_* of the manual and auto modes, MPC_LAND_*, and the
// takeoff's) flow into the flight mode manager.
#include "fullact/flight_tasks/FlightModeManager.hpp"

namespace fullact {

void readParams(const ParameterStore& store, FlightTasksParams& out) {
  ManualTaskParams& m = out.manual;
  // PX4: MPC_VEL_MANUAL must be below MPC_XY_VEL_MAX, which bounds every mode.
  m.vel_manual =
      std::fmin(store.getFloat(ParamId::MPC_VEL_MANUAL), store.getFloat(ParamId::MPC_XY_VEL_MAX));
  m.acc_hor_max = store.getFloat(ParamId::MPC_ACC_HOR_MAX);
  m.jerk_max = store.getFloat(ParamId::MPC_JERK_MAX);
  m.hold_dz = store.getFloat(ParamId::MPC_HOLD_DZ);
  m.xy_expo = store.getFloat(ParamId::MPC_XY_MAN_EXPO);
  m.z_expo = store.getFloat(ParamId::MPC_Z_MAN_EXPO);
  m.yaw_expo = store.getFloat(ParamId::MPC_YAW_EXPO);
  m.vel_up = store.getFloat(ParamId::MPC_Z_VEL_MAX_UP);
  m.vel_down = store.getFloat(ParamId::MPC_Z_VEL_MAX_DN);
  m.acc_up = store.getFloat(ParamId::MPC_ACC_UP_MAX);
  m.acc_down = store.getFloat(ParamId::MPC_ACC_DOWN_MAX);
  m.yaw_rate_max = deg2rad(store.getFloat(ParamId::MPC_MAN_Y_MAX));
  m.tilt_max = deg2rad(store.getFloat(ParamId::MPC_MAN_TILT_MAX));
  m.thr_min = store.getFloat(ParamId::MPC_MANTHR_MIN);
  m.hover_thrust = store.getFloat(ParamId::MPC_THR_HOVER);
  m.thr_max = store.getFloat(ParamId::MPC_THR_MAX);

  AutoTaskParams& a = out.autos;
  readParams(store, a.trajectory);
  a.yaw_rate_max = deg2rad(store.getFloat(ParamId::MPC_YAWRAUTO_MAX));
  a.land_speed = store.getFloat(ParamId::MPC_LAND_SPEED);
  a.land_alt1 = store.getFloat(ParamId::MPC_LAND_ALT1);
  a.land_alt2 = store.getFloat(ParamId::MPC_LAND_ALT2);
  readParams(store, a.takeoff);
}

Result configure(FlightModeManager& module, const ParameterStore& store) {
  FlightTasksParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
