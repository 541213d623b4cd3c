// Test helper: reads a boards/airframes/*.params file (QGroundControl text format) into a
// name->value map and builds the geometry through geometryFromParameters, as the firmware does from
// its store.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "param_file.hpp"

namespace fullact::test {

using ParamMap = std::map<std::string, float>;

// Loaded with the boards' .params reader (the one fullact_sitl uses), then copied into a map so
// tests can remove or change single entries.
inline ParamMap readParams(const std::string& file) {
  const std::string path = std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/" + file;
  ParameterStore store;
  const board::ParamFileResult r = board::loadParamFile(store, path);
  if (!r.ok) {
    throw std::runtime_error(r.error);
  }
  ParamMap m;
  for (size_t i = 0; i < kParamCount; ++i) {
    m[kParamMeta[i].name] = store.getFloat(static_cast<ParamId>(i));
  }
  return m;
}

inline bool lookupParam(void* ctx, const char* name, float* out) {
  const auto& m = *static_cast<const ParamMap*>(ctx);
  const auto it = m.find(name);
  if (it == m.end()) {
    return false;
  }
  *out = it->second;
  return true;
}

inline AirframeGeometry loadGeometry(const std::string& file) {
  ParamMap m = readParams(file);
  AirframeGeometry g;
  const Result r = geometryFromParameters(&lookupParam, &m, g);
  if (!r) {
    throw std::runtime_error(std::string("bad airframe ") + file + ": " + r.message);
  }
  return g;
}

inline Effectiveness loadEffectiveness(const std::string& file) {
  Effectiveness e;
  const Result r = e.setGeometry(loadGeometry(file));
  if (!r) {
    throw std::runtime_error(std::string("bad effectiveness ") + file + ": " + r.message);
  }
  return e;
}

}  // namespace fullact::test
