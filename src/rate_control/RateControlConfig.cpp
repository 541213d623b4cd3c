// Where the MC_*RATE_* parameters flow into RateControl (PX4: mc_rate_control's
// parameters_updated).
#include "fullact/rate_control/RateControl.hpp"

namespace fullact {

void readParams(const ParameterStore& store, RateControlParams& out) {
  auto f = [&store](ParamId id) { return store.getFloat(id); };
  // PX4's K form: K multiplies P, I and D.
  const Vec3 k(f(ParamId::MC_ROLLRATE_K), f(ParamId::MC_PITCHRATE_K), f(ParamId::MC_YAWRATE_K));
  out.gain_p = k.cwiseProduct(
      Vec3(f(ParamId::MC_ROLLRATE_P), f(ParamId::MC_PITCHRATE_P), f(ParamId::MC_YAWRATE_P)));
  out.gain_i = k.cwiseProduct(
      Vec3(f(ParamId::MC_ROLLRATE_I), f(ParamId::MC_PITCHRATE_I), f(ParamId::MC_YAWRATE_I)));
  out.gain_d = k.cwiseProduct(
      Vec3(f(ParamId::MC_ROLLRATE_D), f(ParamId::MC_PITCHRATE_D), f(ParamId::MC_YAWRATE_D)));
  out.gain_ff =
      Vec3(f(ParamId::MC_ROLLRATE_FF), f(ParamId::MC_PITCHRATE_FF), f(ParamId::MC_YAWRATE_FF));
  out.int_lim =
      Vec3(f(ParamId::MC_RR_INT_LIM), f(ParamId::MC_PR_INT_LIM), f(ParamId::MC_YR_INT_LIM));
}

Result configure(RateControl& module, const ParameterStore& store) {
  RateControlParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
