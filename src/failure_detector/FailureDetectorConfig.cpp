// Where FA_FD_DELAY flows into the failure detector.
#include "fullact/failure_detector/FailureDetector.hpp"

namespace fullact {

void readParams(const ParameterStore& store, FailureDetectorParams& out) {
  out.delay = store.getFloat(ParamId::FA_FD_DELAY);
}

Result configure(FailureDetector& module, const ParameterStore& store) {
  FailureDetectorParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
