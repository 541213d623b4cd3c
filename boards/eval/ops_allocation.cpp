#include "ops_allocation.hpp"

#include <cmath>
#include <map>

#include "eval_keys.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "host_io.hpp"
#include "param_file.hpp"

namespace fullact::eval {

namespace {

struct Airframe {
  Effectiveness effectiveness;
  int method{static_cast<int>(AllocationMethod::Prioritized)};
  int priority{0};
};

constexpr double kPiD = 3.14159265358979323846;
// Ranges of docs/eval.md: far beyond any airframe's capacity, so a saturated answer is still an
// answer, and small enough for the float allocation to stay finite.
constexpr double kMaxForce = 1e4;   // N, each component
constexpr double kMaxMoment = 1e4;  // N m, each component

// Airframes are read once per path: a batch of lines usually reuses one file.
const Airframe* airframe(const nlohmann::json& line, std::string& why) {
  static std::map<std::string, Airframe> cache;
  if (!line.contains("airframe") || !line["airframe"].is_string()) {
    why = "\"airframe\" must be a file name (string)";
    return nullptr;
  }
  const std::string path = line["airframe"].get<std::string>();
  if (path.empty()) {
    why = "\"airframe\" must not be empty";
    return nullptr;
  }
  const auto it = cache.find(path);
  if (it != cache.end()) {
    return &it->second;
  }
  ParameterStore params;
  AirframeGeometry geometry;
  if (!readAirframeParams(path, params, why) || !readAirframeFile(path, geometry, why)) {
    return nullptr;
  }
  Airframe a;
  if (const Result r = a.effectiveness.setGeometry(geometry); !r) {
    why = path + ": " + r.message;
    return nullptr;
  }
  a.method = params.getInt(ParamId::CA_METHOD);
  a.priority = params.getInt(ParamId::CA_PRIO);
  return &cache.emplace(path, a).first->second;
}

bool vec3(const nlohmann::json& line, const char* key, double limit, Vec3& out, std::string& why) {
  std::vector<double> v(3);
  if (!numbers(line, key, -limit, limit, v, why)) {
    return false;
  }
  out = Vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
  return true;
}

bool methodOf(const nlohmann::json& line, int file_default, AllocationMethod& out,
              std::string& why) {
  if (!line.contains("method")) {
    out = static_cast<AllocationMethod>(file_default);
    return true;
  }
  if (!line["method"].is_string()) {
    why = "\"method\" must be a string";
    return false;
  }
  const std::string m = line["method"].get<std::string>();
  if (m == "prioritized" || m == "prioritised") {
    out = AllocationMethod::Prioritized;
  } else if (m == "pinv_clip") {
    out = AllocationMethod::PseudoInverseClip;
  } else if (m == "sequential_desaturation") {
    out = AllocationMethod::SequentialDesaturation;
  } else {
    why = "unknown \"method\" '" + board::echo(m) +
          "' (prioritized, pinv_clip, sequential_desaturation)";
    return false;
  }
  return true;
}

nlohmann::json array3(const Vec3& v) {
  return nlohmann::json::array(
      {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())});
}

}  // namespace

bool readAirframeParams(const std::string& path, ParameterStore& out, std::string& why) {
  ParameterStore store;
  const board::ParamFileResult r = board::loadParamFile(store, path);
  if (!r.ok) {
    why = r.error;
    return false;
  }
  out = store;
  return true;
}

bool readAirframeFile(const std::string& path, AirframeGeometry& out, std::string& why) {
  ParameterStore store;
  if (!readAirframeParams(path, store, why)) {
    return false;
  }
  AirframeGeometry g;
  if (const Result r = geometryFromParameters(&ParameterStore::lookup, &store, g); !r) {
    why = path + ": " + r.message;
    return false;
  }
  out = g;
  return true;
}

bool isAllocationOp(const std::string& op) { return op == "allocate" || op == "lateral_limit"; }

bool evalAllocationOp(const nlohmann::json& line, nlohmann::json& out, std::string& why) {
  if (!line.is_object() || !line.contains("op") || !line["op"].is_string()) {
    why = "\"op\" must be a string";
    return false;
  }
  const std::string op = line["op"].get<std::string>();
  if (!isAllocationOp(op)) {
    why = "unknown \"op\" '" + board::echo(op) + "' (allocate, lateral_limit)";
    return false;
  }
  const std::vector<const char*> keys =
      op == "allocate"
          ? std::vector<const char*>{"op", "airframe", "force_N", "moment_Nm", "method"}
          : std::vector<const char*>{"op", "airframe", "normal_force_N", "direction"};
  if (!onlyKnownKeys(line, keys, why)) {
    return false;
  }
  const Airframe* af = airframe(line, why);
  if (af == nullptr) {
    return false;
  }
  const Effectiveness& eff = af->effectiveness;
  const float fmax = eff.maxThrust();
  const float tscale = eff.torqueScale();
  if (op == "allocate") {
    Vec3 force;
    Vec3 moment;
    AllocationMethod method;
    if (!vec3(line, "force_N", kMaxForce, force, why) ||
        !vec3(line, "moment_Nm", kMaxMoment, moment, why) ||
        !methodOf(line, af->method, method, why)) {
      return false;
    }
    ControlAllocator alloc;
    if (const Result r = alloc.setEffectiveness(eff); !r) {
      why = std::string("effectiveness: ") + r.message;
      return false;
    }
    if (!alloc.setParams({method, static_cast<AllocationPriority>(af->priority)})) {
      why = "CA_PRIO of the airframe out of range";
      return false;
    }
    const AllocationOutput o = alloc.allocate(moment / tscale, force / fmax);
    nlohmann::json u = nlohmann::json::array();
    for (int i = 0; i < o.count; ++i) {
      u.push_back(static_cast<double>(o.u[static_cast<size_t>(i)]));
    }
    out = {{"u", u},
           {"force_N", array3(o.thrust_achieved * fmax)},
           {"moment_Nm", array3(o.torque_achieved * tscale)},
           {"saturated", o.saturated}};
    return true;
  }
  // lateral_limit: the normal force within what the airframe can push along its thrust axis (past
  // it there is no answer, not a lateral capacity of 0).
  double normal = 0.0;
  double dir = 0.0;
  if (!number(line, "normal_force_N", false, 0.0, 0.0, static_cast<double>(fmax), normal, why) ||
      !number(line, "direction", false, 0.0, -4.0 * kPiD, 4.0 * kPiD, dir, why)) {
    return false;
  }
  const float v =
      attainableLateralThrust(eff, static_cast<float>(dir), static_cast<float>(normal) / fmax);
  out = {{"lateral_max_N", static_cast<double>(v * fmax)}};
  return true;
}

}  // namespace fullact::eval
