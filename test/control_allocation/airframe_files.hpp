// Test helper: reads a boards/airframes/*.params file (QGroundControl text format) into a name->value
// map and builds the geometry through geometryFromParameters, as the firmware does from its store.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/control_allocation/Effectiveness.hpp"

namespace fullact::test {

using ParamMap = std::map<std::string, float>;

inline ParamMap readParams(const std::string& file) {
  const std::string path = std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/" + file;
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  ParamMap m;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream ss(line);
    int vid = 0;
    int cid = 0;
    std::string name;
    float value = 0.f;
    int type = 0;
    if (!(ss >> vid >> cid >> name >> value >> type)) {
      throw std::runtime_error("malformed line in " + path + ": " + line);
    }
    m[name] = value;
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
