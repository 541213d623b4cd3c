// Where the MC_* attitude parameters flow into AttitudeControl (PX4: mc_att_control's
// parameters_updated).
#include "fullact/attitude_control/AttitudeControl.hpp"

namespace fullact {

void readParams(const ParameterStore& store, AttitudeControlParams& out) {
  auto f = [&store](ParamId id) { return store.getFloat(id); };
  out.gain = Vec3(f(ParamId::MC_ROLL_P), f(ParamId::MC_PITCH_P), f(ParamId::MC_YAW_P));
  out.yaw_weight = f(ParamId::MC_YAW_WEIGHT);
  out.rate_max = Vec3(deg2rad(f(ParamId::MC_ROLLRATE_MAX)), deg2rad(f(ParamId::MC_PITCHRATE_MAX)),
                      deg2rad(f(ParamId::MC_YAWRATE_MAX)));
}

Result configure(AttitudeControl& module, const ParameterStore& store) {
  AttitudeControlParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
