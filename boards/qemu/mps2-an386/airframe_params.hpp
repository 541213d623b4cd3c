// The airframe compiled into the image (generated from its .params file at build time).
#pragma once

#include <cstddef>

#include "fullact/parameters/Parameters.hpp"

namespace board {

struct AirframeParam {
  const char* name;
  float value;
};
extern const AirframeParam kAirframeParams[];
extern const size_t kAirframeParamCount;

// Sets every value of the table (all accepted, or the first refusal). Names this firmware's
// parameter table does not have (the SITL's SIH_* plant values) are skipped.
inline fullact::Result loadAirframe(fullact::ParameterStore& store) {
  for (size_t i = 0; i < kAirframeParamCount; ++i) {
    fullact::ParamId id;
    if (!fullact::findParam(kAirframeParams[i].name, &id)) {
      continue;
    }
    const fullact::Result r = store.set(id, kAirframeParams[i].value);
    if (!r) {
      return r;
    }
  }
  return fullact::Result::success();
}

}  // namespace board
