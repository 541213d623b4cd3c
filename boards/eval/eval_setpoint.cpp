#include "eval_setpoint.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "ops_allocation.hpp"

namespace fullact::eval {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& why) { throw std::invalid_argument(why); }

float number(const json& req, const char* key, float fallback, float lo, float hi) {
  if (!req.contains(key)) {
    return fallback;
  }
  const json& v = req.at(key);
  if (!v.is_number()) {
    fail(std::string("\"") + key + "\" must be a number");
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi) {
    fail(std::string("\"") + key + "\" must be finite and within [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  }
  return static_cast<float>(d);
}

template <int N>
Eigen::Matrix<float, N, 1> vector(const json& req, const char* key) {
  const json& v = req.at(key);
  if (!v.is_array() || v.size() != N) {
    fail(std::string("\"") + key + "\" must be an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<float, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!v[static_cast<size_t>(i)].is_number() ||
        !std::isfinite(v[static_cast<size_t>(i)].get<double>())) {
      fail(std::string("\"") + key + "\" must hold finite numbers");
    }
    out[i] = v[static_cast<size_t>(i)].get<float>();
  }
  return out;
}

template <typename Enum>
Enum choice(const json& req, const char* key, Enum fallback, const std::map<std::string, Enum>& names) {
  if (!req.contains(key)) {
    return fallback;
  }
  const json& v = req.at(key);
  if (v.is_string()) {
    const auto it = names.find(v.get<std::string>());
    if (it != names.end()) {
      return it->second;
    }
  }
  std::string valid;
  for (const auto& [name, value] : names) {
    valid += (valid.empty() ? "" : ", ") + name;
  }
  fail(std::string("\"") + key + "\" must be one of: " + valid);
}

json array(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json evalSetpoint(const json& req) {
  static const std::set<std::string> known = {"mode", "thrust", "yaw", "q", "lat_max",
                                              "tilt_angle", "tilt_dir", "roll", "pitch",
                                              "thr_mode", "hover", "proj"};
  if (!req.is_object()) {
    fail("each line must be a JSON object");
  }
  for (const auto& item : req.items()) {
    if (known.count(item.key()) == 0) {
      fail("unknown key \"" + item.key() + "\"");
    }
  }
  if (!req.contains("thrust")) {
    fail("missing key \"thrust\"");
  }

  AttitudeSetpointParams ap;
  ap.strategy = choice<AttitudeStrategy>(req, "mode", AttitudeStrategy::FullTilt,
                                         {{"full_tilt", AttitudeStrategy::FullTilt},
                                          {"min_tilt", AttitudeStrategy::MinimumTilt},
                                          {"zero_tilt", AttitudeStrategy::ZeroTilt},
                                          {"fixed_tilt", AttitudeStrategy::FixedTilt},
                                          {"fixed_attitude", AttitudeStrategy::FixedAttitude}});
  ap.tilt_angle = number(req, "tilt_angle", 0.f, 0.f, kPi / 2.f);
  ap.tilt_direction = number(req, "tilt_dir", 0.f, -kPi, kPi);
  ap.roll = number(req, "roll", 0.f, -kPi / 2.f, kPi / 2.f);
  ap.pitch = number(req, "pitch", 0.f, -kPi / 2.f, kPi / 2.f);

  ThrustSetpointParams tp;
  tp.strategy = choice<ThrustStrategy>(req, "thr_mode", ThrustStrategy::KeepVertical,
                                       {{"rotate", ThrustStrategy::RotateOnly},
                                        {"keep_vertical", ThrustStrategy::KeepVertical},
                                        {"keep_direction", ThrustStrategy::KeepDirection}});
  tp.projection = choice<ProjectionAxes>(req, "proj", ProjectionAxes::Current,
                                         {{"current", ProjectionAxes::Current},
                                          {"setpoint", ProjectionAxes::Setpoint}});
  tp.hover_thrust = number(req, "hover", 0.5f, 1e-6f, 1.f);

  LateralThrustLimit limit;
  if (!limit.setConstant(number(req, "lat_max", 0.2f, 0.f, 10.f))) {
    fail("lat_max: must be finite and >= 0");
  }

  AttitudeSetpointInput in;
  in.thrust_ned = vector<3>(req, "thrust");
  in.yaw = number(req, "yaw", 0.f, -1e6f, 1e6f);
  if (req.contains("q")) {
    const Eigen::Vector4f q = vector<4>(req, "q");
    if (q.norm() < 1e-3f) {
      fail("\"q\" must be a non-zero quaternion [w, x, y, z]");
    }
    in.q_current = Quat(q[0], q[1], q[2], q[3]).normalized();
  }

  // Steady state: the generators run once with transitions off (a fresh generator has no history).
  AttitudeSetpointGenerator att;
  ThrustSetpointGenerator thr;
  if (const Result r = att.setParams(ap); !r) fail(r.message);
  if (const Result r = thr.setParams(tp); !r) fail(r.message);
  att.setLateralLimit(&limit);
  thr.setLateralLimit(&limit);
  const AttitudeSetpoint a = att.update(in);
  const ThrustSetpoint t = thr.update(in.thrust_ned, a.q, in.q_current);

  json out;
  out["q_sp"] = json::array({a.q.w(), a.q.x(), a.q.y(), a.q.z()});
  out["thrust_body"] = array(t.thrust_body);
  const Tilt tilt = a.tilt();
  out["tilt"] = tilt.angle;
  out["tilt_dir"] = tilt.direction;
  out["lateral_bounded"] = (t.flags & kThrLateralBounded) != 0;
  out["lateral"] = t.lateral;
  out["euler"] = array(a.euler());
  return out;
}

std::string evalLine(const std::string& line) {
  try {
    const json req = json::parse(line);
    if (req.is_object() && req.contains("op")) {
      return evalAllocationOp(req).dump();
    }
    return evalSetpoint(req).dump();
  } catch (const json::exception& e) {
    return json{{"error", std::string("malformed JSON: ") + e.what()}}.dump();
  } catch (const std::exception& e) {
    return json{{"error", e.what()}}.dump();
  }
}

}  // namespace fullact::eval
