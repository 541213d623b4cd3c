// Where NAV_ACC_RAD, NAV_MC_ALT_RAD, MIS_YAW_ERR, MIS_TAKEOFF_ALT and RTL_RETURN_ALT flow into the
// navigator.
#include "fullact/navigator/Navigator.hpp"

namespace fullact {

void readParams(const ParameterStore& store, NavigatorParams& out) {
  out.acceptance_radius = store.getFloat(ParamId::NAV_ACC_RAD);
  out.altitude_radius = store.getFloat(ParamId::NAV_MC_ALT_RAD);
  out.yaw_error = deg2rad(store.getFloat(ParamId::MIS_YAW_ERR));
  out.takeoff_altitude = store.getFloat(ParamId::MIS_TAKEOFF_ALT);
  out.return_altitude = store.getFloat(ParamId::RTL_RETURN_ALT);
}

Result configure(Navigator& module, const ParameterStore& store) {
  NavigatorParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
