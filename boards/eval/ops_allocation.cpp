#include "ops_allocation.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"

namespace fullact::eval {

namespace {

[[noreturn]] void fail(const std::string& why) { throw std::invalid_argument(why); }

bool lookup(void* ctx, const char* name, float* out) {
  const auto& m = *static_cast<const std::map<std::string, double>*>(ctx);
  const auto it = m.find(name);
  if (it == m.end()) {
    return false;
  }
  *out = static_cast<float>(it->second);
  return true;
}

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
  const std::map<std::string, double> params = readParamsFile(path);
  Airframe a;
  const Result r = a.effectiveness.setGeometry(readAirframeFile(path));
  if (!r) {
    fail(path + ": " + r.message);
  }
  if (const auto m = params.find("CA_METHOD"); m != params.end()) {
    a.method = static_cast<int>(m->second);
  }
  if (const auto p = params.find("CA_PRIO"); p != params.end()) {
    a.priority = static_cast<int>(p->second);
  }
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

std::map<std::string, double> readParamsFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    fail("cannot open airframe file '" + path + "'");
  }
  std::map<std::string, double> out;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (!text.empty() && text.back() == '\r') {
      text.pop_back();
    }
    if (text.find_first_not_of(" \t") == std::string::npos || text[text.find_first_not_of(" \t")] == '#') {
      continue;
    }
    std::istringstream ss(text);
    std::string vid;
    std::string cid;
    std::string name;
    std::string value;
    std::string type;
    std::string extra;
    if (!(ss >> vid >> cid >> name >> value >> type) || (ss >> extra)) {
      fail(where + "expected 'vehicle component NAME value type'");
    }
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(v)) {
      fail(where + "value of " + name + " is not a finite number");
    }
    if (!out.emplace(name, v).second) {
      fail(where + name + " appears twice");
    }
  }
  return out;
}

AirframeGeometry readAirframeFile(const std::string& path) {
  std::map<std::string, double> params = readParamsFile(path);
  AirframeGeometry g;
  const Result r = geometryFromParameters(&lookup, &params, g);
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
