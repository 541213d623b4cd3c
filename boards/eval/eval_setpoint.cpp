#include "eval_setpoint.hpp"

#include <cmath>
#include <set>
#include <vector>

#include "eval_keys.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "host_io.hpp"
#include "ops_allocation.hpp"

namespace fullact::eval {

namespace {

using nlohmann::json;

constexpr double kPiD = 3.14159265358979323846;
// Ranges of docs/eval.md: wide enough for any unit of thrust (normalized, m/s^2, N of a small
// vehicle), narrow enough that the float generators answer finite numbers for all of them.
constexpr double kMaxThrust = 1e3;
constexpr double kMaxYaw = 4.0 * kPiD;
constexpr double kMaxQuat = 1e3;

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

// FA_PROJ_AXES has no name in the library; these are docs/eval.md's.
const char* projectionName(ProjectionAxes p) {
  return p == ProjectionAxes::Setpoint ? "setpoint" : "current";
}

bool floatNumber(const json& req, const char* key, double fallback, double lo, double hi,
                 float& out, std::string& why) {
  double d = 0.0;
  if (!number(req, key, true, fallback, lo, hi, d, why)) {
    return false;
  }
  out = static_cast<float>(d);
  return true;
}

// A quaternion [w, x, y, z] of any non-zero length, normalized in double (its components may be
// larger than a float's square can hold).
bool quaternion(const json& req, const char* key, Quat& out, std::string& why) {
  std::vector<double> q(4);
  if (!numbers(req, key, -kMaxQuat, kMaxQuat, q, why)) {
    return false;
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n >= 1e-3)) {
    why = quoted(key) + " must be a quaternion [w, x, y, z] of length at least 1e-3";
    return false;
  }
  out = Quat(static_cast<float>(q[0] / n), static_cast<float>(q[1] / n),
             static_cast<float>(q[2] / n), static_cast<float>(q[3] / n));
  return true;
}

json array(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// nlohmann keeps the last of two equal keys: the parser's callback sees every key, so a repeated
// one is noticed (and the line refused) instead of silently winning.
struct DuplicateKeys {
  std::vector<std::set<std::string>> open;
  std::string first;
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open.emplace_back();
    } else if (event == json::parse_event_t::object_end && !open.empty()) {
      open.pop_back();
    } else if (event == json::parse_event_t::key && !open.empty() && parsed.is_string() &&
               !open.back().insert(parsed.get<std::string>()).second && first.empty()) {
      first = parsed.get<std::string>();
    }
    return true;
  }
};

std::string dumpSafe(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string errorLine(const std::string& why) { return dumpSafe(json{{"error", why}}); }

}  // namespace

bool evalSetpoint(const json& req, json& out, std::string& why) {
  if (!req.is_object()) {
    why = "each line must be a JSON object";
    return false;
  }
  if (!onlyKnownKeys(req,
                     {"mode", "thrust", "yaw", "q", "q_pose", "lat_max", "tilt_angle", "tilt_dir",
                      "roll", "pitch", "thr_mode", "hover", "proj"},
                     why)) {
    return false;
  }

  AttitudeSetpointParams ap;
  ThrustSetpointParams tp;
  float lat_max = 0.f;
  AttitudeSetpointInput in;
  std::vector<double> thrust(3);
  const auto toStringAtt = static_cast<const char* (*)(AttitudeStrategy)>(&toString);
  const auto toStringThr = static_cast<const char* (*)(ThrustStrategy)>(&toString);
  if (!numbers(req, "thrust", -kMaxThrust, kMaxThrust, thrust, why) ||
      !choice(req, "mode", AttitudeStrategy::FullTilt,
              allValues<AttitudeStrategy>(kAttitudeStrategyCount), toStringAtt, ap.strategy, why) ||
      !floatNumber(req, "tilt_angle", 0.0, 0.0, kPiD / 2.0, ap.tilt_angle, why) ||
      !floatNumber(req, "tilt_dir", 0.0, -kPiD, kPiD, ap.tilt_direction, why) ||
      !floatNumber(req, "roll", 0.0, -kPiD / 2.0, kPiD / 2.0, ap.roll, why) ||
      !floatNumber(req, "pitch", 0.0, -kPiD / 2.0, kPiD / 2.0, ap.pitch, why) ||
      !choice(req, "thr_mode", ThrustStrategy::KeepVertical,
              allValues<ThrustStrategy>(kThrustStrategyCount), toStringThr, tp.strategy, why) ||
      !choice(req, "proj", ProjectionAxes::Current,
              {ProjectionAxes::Current, ProjectionAxes::Setpoint}, &projectionName, tp.projection,
              why) ||
      !floatNumber(req, "hover", 0.5, 1e-6, 1.0, tp.hover_thrust, why) ||
      !floatNumber(req, "lat_max", 0.2, 0.0, 10.0, lat_max, why) ||
      !floatNumber(req, "yaw", 0.0, -kMaxYaw, kMaxYaw, in.yaw, why)) {
    return false;
  }
  in.thrust_ned = Vec3(static_cast<float>(thrust[0]), static_cast<float>(thrust[1]),
                       static_cast<float>(thrust[2]));
  if (req.contains("q") && !quaternion(req, "q", in.q_current, why)) {
    return false;
  }
  // Full-pose flies the pose's attitude; without one, level at the desired yaw (the controller's
  // pose setpoint when no 6-D setpoint is given).
  in.q_pose = quatFromYaw(in.yaw);
  if (req.contains("q_pose") && !quaternion(req, "q_pose", in.q_pose, why)) {
    return false;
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
  // where the library is called. Its messages quote the input, so they are echoed, bounded.
  try {
    DuplicateKeys duplicates;
    json req = json::parse(line, std::ref(duplicates));
    if (!duplicates.first.empty()) {
      return errorLine("key \"" + board::echo(duplicates.first) + "\" given twice");
    }
    json out;
    std::string why;
    const bool ok = (req.is_object() && req.contains("op")) ? evalAllocationOp(req, out, why)
                                                            : evalSetpoint(req, out, why);
    return ok ? dumpSafe(out) : errorLine(why);
  } catch (const json::parse_error& e) {
    return errorLine("malformed JSON: " + board::echo(e.what(), 200));
  } catch (const std::exception& e) {
    return errorLine(std::string("cannot evaluate the line: ") + board::echo(e.what(), 200));
  }
}

}  // namespace fullact::eval
