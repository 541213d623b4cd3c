#include "eval_setpoint.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "ops_allocation.hpp"

namespace fullact::eval {

namespace {

using nlohmann::json;

std::string quoted(const char* key) { return std::string("\"") + key + "\""; }

bool number(const json& req, const char* key, float fallback, float lo, float hi, float& out,
            std::string& why) {
  if (!req.contains(key)) {
    out = fallback;
    return true;
  }
  const json& v = req[key];
  if (!v.is_number()) {
    why = quoted(key) + " must be a number";
    return false;
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi) {
    why = quoted(key) + " must be finite and within [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]";
    return false;
  }
  out = static_cast<float>(d);
  return true;
}

template <int N>
bool vector(const json& req, const char* key, Eigen::Matrix<float, N, 1>& out, std::string& why) {
  const json& v = req[key];
  if (!v.is_array() || v.size() != N) {
    why = quoted(key) + " must be an array of " + std::to_string(N) + " numbers";
    return false;
  }
  for (int i = 0; i < N; ++i) {
    const json& e = v[static_cast<size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      why = quoted(key) + " must hold finite numbers";
      return false;
    }
    out[i] = e.get<float>();
  }
  return true;
}

// The value among `values` whose name is the request's string; the names are the library's
// toString() ones, so the tool and the logs spell a strategy alike.
template <typename Enum>
bool choice(const json& req, const char* key, Enum fallback, const std::vector<Enum>& values,
            const char* (*name)(Enum), Enum& out, std::string& why) {
  if (!req.contains(key)) {
    out = fallback;
    return true;
  }
  const json& v = req[key];
  std::string valid;
  for (const Enum e : values) {
    if (v.is_string() && v.get<std::string>() == name(e)) {
      out = e;
      return true;
    }
    valid += (valid.empty() ? "" : ", ") + std::string(name(e));
  }
  why = quoted(key) + " must be one of: " + valid;
  return false;
}

template <typename Enum>
std::vector<Enum> allValues(int count) {
  std::vector<Enum> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(static_cast<Enum>(i));
  }
  return out;
}

// Full-pose needs a 6-D pose setpoint, which a request line has no key for.
std::vector<AttitudeStrategy> lineStrategies() {
  std::vector<AttitudeStrategy> out = allValues<AttitudeStrategy>(kAttitudeStrategyCount);
  out.erase(std::remove(out.begin(), out.end(), AttitudeStrategy::FullPose), out.end());
  return out;
}

// FA_PROJ_AXES has no name in the library; these are docs/eval.md's.
const char* projectionName(ProjectionAxes p) {
  return p == ProjectionAxes::Setpoint ? "setpoint" : "current";
}

json array(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

bool evalSetpoint(const json& req, json& out, std::string& why) {
  static const std::set<std::string> known = {"mode",    "thrust",     "yaw",      "q",
                                              "lat_max", "tilt_angle", "tilt_dir", "roll",
                                              "pitch",   "thr_mode",   "hover",    "proj"};
  if (!req.is_object()) {
    why = "each line must be a JSON object";
    return false;
  }
  for (const auto& item : req.items()) {
    if (known.count(item.key()) == 0) {
      why = "unknown key \"" + item.key() + "\"";
      return false;
    }
  }
  if (!req.contains("thrust")) {
    why = "missing key \"thrust\"";
    return false;
  }

  AttitudeSetpointParams ap;
  ThrustSetpointParams tp;
  float lat_max = 0.f;
  AttitudeSetpointInput in;
  const auto toStringAtt = static_cast<const char* (*)(AttitudeStrategy)>(&toString);
  const auto toStringThr = static_cast<const char* (*)(ThrustStrategy)>(&toString);
  if (!choice(req, "mode", AttitudeStrategy::FullTilt, lineStrategies(), toStringAtt, ap.strategy,
              why) ||
      !number(req, "tilt_angle", 0.f, 0.f, kPi / 2.f, ap.tilt_angle, why) ||
      !number(req, "tilt_dir", 0.f, -kPi, kPi, ap.tilt_direction, why) ||
      !number(req, "roll", 0.f, -kPi / 2.f, kPi / 2.f, ap.roll, why) ||
      !number(req, "pitch", 0.f, -kPi / 2.f, kPi / 2.f, ap.pitch, why) ||
      !choice(req, "thr_mode", ThrustStrategy::KeepVertical,
              allValues<ThrustStrategy>(kThrustStrategyCount), toStringThr, tp.strategy, why) ||
      !choice(req, "proj", ProjectionAxes::Current,
              {ProjectionAxes::Current, ProjectionAxes::Setpoint}, &projectionName, tp.projection,
              why) ||
      !number(req, "hover", 0.5f, 1e-6f, 1.f, tp.hover_thrust, why) ||
      !number(req, "lat_max", 0.2f, 0.f, 10.f, lat_max, why) ||
      !vector<3>(req, "thrust", in.thrust_ned, why) ||
      !number(req, "yaw", 0.f, -1e6f, 1e6f, in.yaw, why)) {
    return false;
  }
  if (req.contains("q")) {
    Eigen::Vector4f q;
    if (!vector<4>(req, "q", q, why)) {
      return false;
    }
    if (q.norm() < 1e-3f) {
      why = "\"q\" must be a non-zero quaternion [w, x, y, z]";
      return false;
    }
    in.q_current = Quat(q[0], q[1], q[2], q[3]).normalized();
  }
  LateralThrustLimit limit;
  if (const Result r = limit.setConstant(lat_max); !r) {
    why = std::string("lat_max: ") + r.message;
    return false;
  }

  // Steady state: the generators run once with transitions off (a fresh generator has no history).
  AttitudeSetpointGenerator att;
  ThrustSetpointGenerator thr;
  if (const Result r = att.setParams(ap); !r) {
    why = r.message;
    return false;
  }
  if (const Result r = thr.setParams(tp); !r) {
    why = r.message;
    return false;
  }
  att.setLateralLimit(&limit);
  thr.setLateralLimit(&limit);
  const AttitudeSetpoint a = att.update(in);
  const ThrustSetpoint t = thr.update(in.thrust_ned, a.q, in.q_current);

  out = json::object();
  out["q_sp"] = json::array({a.q.w(), a.q.x(), a.q.y(), a.q.z()});
  out["thrust_body"] = array(t.thrust_body);
  const Tilt tilt = a.tilt();
  out["tilt"] = tilt.angle;
  out["tilt_dir"] = tilt.direction;
  out["lateral_bounded"] = (t.flags & kThrLateralBounded) != 0;
  out["lateral"] = t.lateral;
  out["euler"] = array(a.euler());
  return true;
}

std::string evalLine(const std::string& line) {
  // nlohmann::json reports malformed text (and, on output, invalid UTF-8) by throwing: caught here,
  // where the library is called.
  json req;
  try {
    req = json::parse(line);
  } catch (const json::exception& e) {
    return json{{"error", std::string("malformed JSON: ") + e.what()}}.dump();
  }
  json out;
  std::string why;
  const bool ok = (req.is_object() && req.contains("op")) ? evalAllocationOp(req, out, why)
                                                          : evalSetpoint(req, out, why);
  try {
    return ok ? out.dump() : json{{"error", why}}.dump();
  } catch (const json::exception& e) {
    return json{{"error", std::string("cannot write the answer: ") + e.what()}}.dump();
  }
}

}  // namespace fullact::eval
