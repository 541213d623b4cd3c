#include "ops_allocation.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "param_file.hpp"

namespace fullact::eval {

namespace {

[[noreturn]] void fail(const std::string& why) { throw std::invalid_argument(why); }

struct Airframe {
  Effectiveness effectiveness;
  int method{static_cast<int>(AllocationMethod::Prioritized)};
  int priority{0};
};

// Airframes are read once per path: a batch of lines usually reuses one file.
const Airframe& airframe(const nlohmann::json& line) {
  static std::map<std::string, Airframe> cache;
  if (!line.contains("airframe") || !line["airframe"].is_string()) {
    fail("\"airframe\" must be a file name (string)");
  }
  const std::string path = line["airframe"].get<std::string>();
  const auto it = cache.find(path);
  if (it != cache.end()) {
    return it->second;
  }
  const ParameterStore params = readAirframeParams(path);
  Airframe a;
  const Result r = a.effectiveness.setGeometry(readAirframeFile(path));
  if (!r) {
    fail(path + ": " + r.message);
  }
  a.method = params.getInt(ParamId::CA_METHOD);
  a.priority = params.getInt(ParamId::CA_PRIO);
  return cache.emplace(path, a).first->second;
}

Vec3 vec3(const nlohmann::json& line, const char* key) {
  if (!line.contains(key)) {
    fail(std::string("missing \"") + key + "\"");
  }
  const auto& v = line[key];
  if (!v.is_array() || v.size() != 3) {
    fail(std::string("\"") + key + "\" must be an array of 3 numbers");
  }
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<size_t>(i)].is_number()) {
      fail(std::string("\"") + key + "\" must be an array of 3 numbers");
    }
    out(i) = v[static_cast<size_t>(i)].get<float>();
    if (!std::isfinite(out(i))) {
      fail(std::string("\"") + key + "\" must be finite");
    }
  }
  return out;
}

double number(const nlohmann::json& line, const char* key) {
  if (!line.contains(key) || !line[key].is_number()) {
    fail(std::string("\"") + key + "\" must be a number");
  }
  const double v = line[key].get<double>();
  if (!std::isfinite(v)) {
    fail(std::string("\"") + key + "\" must be finite");
  }
  return v;
}

AllocationMethod methodOf(const nlohmann::json& line, int file_default) {
  if (!line.contains("method")) {
    return static_cast<AllocationMethod>(file_default);
  }
  if (!line["method"].is_string()) {
    fail("\"method\" must be a string");
  }
  const std::string m = line["method"].get<std::string>();
  if (m == "prioritized" || m == "prioritised") {
    return AllocationMethod::Prioritized;
  }
  if (m == "pinv_clip") {
    return AllocationMethod::PseudoInverseClip;
  }
  if (m == "sequential_desaturation") {
    return AllocationMethod::SequentialDesaturation;
  }
  fail("unknown \"method\" '" + m + "' (prioritized, pinv_clip, sequential_desaturation)");
}

nlohmann::json array3(const Vec3& v) {
  return nlohmann::json::array(
      {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())});
}

}  // namespace

ParameterStore readAirframeParams(const std::string& path) {
  ParameterStore store;
  const board::ParamFileResult r = board::loadParamFile(store, path);
  if (!r.ok) {
    fail(r.error);
  }
  return store;
}

AirframeGeometry readAirframeFile(const std::string& path) {
  ParameterStore store = readAirframeParams(path);
  AirframeGeometry g;
  const Result r = geometryFromParameters(&ParameterStore::lookup, &store, g);
  if (!r) {
    fail(path + ": " + r.message);
  }
  return g;
}

bool isAllocationOp(const std::string& op) { return op == "allocate" || op == "lateral_limit"; }

nlohmann::json evalAllocationOp(const nlohmann::json& line) {
  if (!line.is_object() || !line.contains("op") || !line["op"].is_string()) {
    fail("\"op\" must be a string");
  }
  const std::string op = line["op"].get<std::string>();
  const Airframe& af = airframe(line);
  const Effectiveness& eff = af.effectiveness;
  const float fmax = eff.maxThrust();
  const float tscale = eff.torqueScale();
  if (op == "allocate") {
    const Vec3 force = vec3(line, "force_N");
    const Vec3 moment = vec3(line, "moment_Nm");
    ControlAllocator alloc;
    alloc.setEffectiveness(eff);
    alloc.setMethod(methodOf(line, af.method));
    if (!alloc.setPriority(static_cast<int32_t>(af.priority))) {
      fail("CA_PRIO of the airframe out of range");
    }
    const AllocationOutput o = alloc.allocate(moment / tscale, force / fmax);
    nlohmann::json u = nlohmann::json::array();
    for (int i = 0; i < o.count; ++i) {
      u.push_back(static_cast<double>(o.u[static_cast<size_t>(i)]));
    }
    return {{"u", u},
            {"force_N", array3(o.thrust_achieved * fmax)},
            {"moment_Nm", array3(o.torque_achieved * tscale)},
            {"saturated", o.saturated}};
  }
  if (op == "lateral_limit") {
    const double normal = number(line, "normal_force_N");
    const double dir = number(line, "direction");
    const float v = attainableLateralThrust(eff, static_cast<float>(dir),
                                            static_cast<float>(normal) / fmax);
    return {{"lateral_max_N", static_cast<double>(v * fmax)}};
  }
  fail("unknown \"op\" '" + op + "' (allocate, lateral_limit)");
}

}  // namespace fullact::eval
