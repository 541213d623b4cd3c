// Where FA_FAIL_MODE flows into the failure flight module.
#include "fullact/failure_flight/FailureFlight.hpp"

namespace fullact {

void readParams(const ParameterStore& store, FailureFlightParams& out) {
  out.enabled = store.getInt(ParamId::FA_FAIL_MODE) != 0;
}

Result configure(FailureFlight& module, const ParameterStore& store) {
  FailureFlightParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
