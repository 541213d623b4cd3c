// Where the FA_* strategy parameters flow into the Attitude Setpoint Generator.
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"

namespace fullact {

// A strategy added to the enum needs its FA_ATT_MODE value in the parameter table too (and back).
static_assert(paramMeta(ParamId::FA_ATT_MODE).min == 0.f &&
                  paramMeta(ParamId::FA_ATT_MODE).max ==
                      static_cast<float>(kAttitudeStrategyCount - 1),
              "FA_ATT_MODE's range must cover exactly the AttitudeStrategy values");

void readParams(const ParameterStore& store, AttitudeSetpointParams& out) {
  out.strategy = static_cast<AttitudeStrategy>(store.getInt(ParamId::FA_ATT_MODE));
  out.tilt_angle = deg2rad(store.getFloat(ParamId::FA_TILT_ANG));
  out.tilt_direction = deg2rad(store.getFloat(ParamId::FA_TILT_DIR));
  out.roll = deg2rad(store.getFloat(ParamId::FA_ROLL));
  out.pitch = deg2rad(store.getFloat(ParamId::FA_PITCH));
  out.switch_rate = deg2rad(store.getFloat(ParamId::FA_SW_RATE));
  out.guard = store.getBool(ParamId::FA_GUARD);
}

Result configure(AttitudeSetpointGenerator& module, const ParameterStore& store) {
  AttitudeSetpointParams p = module.params();
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
