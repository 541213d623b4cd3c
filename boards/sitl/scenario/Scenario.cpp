#include "scenario/Scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fullact::sitl {

namespace {

namespace fs = std::filesystem;

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool validParamName(const std::string& s) {
  if (s.empty() || s.size() > 16) {
    return false;
  }
  for (char c : s) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) {
      return false;
    }
  }
  return !(s[0] >= '0' && s[0] <= '9');
}

// Validating reader: every getter checks type and range and, on the first problem, records
// "<file>:<line>: <key>: <what>" and returns false. Callers stop at the first false.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const std::string& error() const { return error_; }

  bool fail(const YAML::Node& at, const std::string& key, const std::string& what) {
    return failLine(lineOf(at), key, what);
  }
  bool failLine(int line, const std::string& key, const std::string& what) {
    if (error_.empty()) {
      error_ = file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
               (key.empty() ? std::string() : key + ": ") + what;
    }
    return false;
  }

  static int lineOf(const YAML::Node& n) {
    if (!n.IsDefined()) {
      return 0;
    }
    const YAML::Mark m = n.Mark();
    return m.line >= 0 ? m.line + 1 : 0;
  }

  // `node` must be a map whose keys are all in `allowed`, each once.
  bool map(const YAML::Node& node, const std::string& path, const std::set<std::string>& allowed) {
    if (!node.IsMap()) {
      return fail(node, path.empty() ? "(top level)" : path, "must be a mapping of keys to values");
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        return fail(kv.first, path, "keys must be plain names");
      }
      const std::string key = kv.first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) {
          list += (list.empty() ? "" : ", ") + a;
        }
        return fail(kv.first, full, "unknown key (allowed here: " + list + ")");
      }
      if (!seen.insert(key).second) {
        return fail(kv.first, full, "given twice");
      }
    }
    return true;
  }

  // A finite number in [lo, hi] (or (lo, hi] when lo_open).
  bool number(const YAML::Node& node, const std::string& key, double& out, double lo, double hi,
              bool lo_open = false) {
    if (!node.IsScalar()) {
      return fail(node, key, "must be a number");
    }
    double v = 0;
    if (!YAML::convert<double>::decode(node, v) || isBoolText(node.Scalar())) {
      return fail(node, key, "must be a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) {
      return fail(node, key, "must be finite, got '" + node.Scalar() + "'");
    }
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
      return fail(
          node, key,
          fmt(v) + " is out of range " + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]");
    }
    out = v;
    return true;
  }
  bool optNumber(const YAML::Node& parent, const char* name, const std::string& path, double& out,
                 double lo, double hi, bool lo_open = false) {
    const YAML::Node n = parent[name];
    return !n.IsDefined() || number(n, join(path, name), out, lo, hi, lo_open);
  }

  bool integer(const YAML::Node& node, const std::string& key, long long& out, long long lo,
               long long hi) {
    long long v = 0;
    if (!node.IsScalar() || !YAML::convert<long long>::decode(node, v)) {
      return fail(node, key,
                  "must be a whole number" +
                      (node.IsScalar() ? ", got '" + node.Scalar() + "'" : std::string()));
    }
    if (v < lo || v > hi) {
      return fail(node, key,
                  std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
    }
    out = v;
    return true;
  }

  bool boolean(const YAML::Node& node, const std::string& key, bool& out) {
    if (!node.IsScalar() || !isBoolText(node.Scalar())) {
      return fail(node, key, "must be true or false");
    }
    out = node.as<bool>();
    return true;
  }

  bool string(const YAML::Node& node, const std::string& key, std::string& out) {
    if (!node.IsScalar()) {
      return fail(node, key, "must be a string");
    }
    out = node.Scalar();
    return true;
  }

  // A sequence of exactly 3 finite numbers, each within +-limit.
  bool vec3(const YAML::Node& node, const std::string& key, ScenarioVec3& out, double limit) {
    if (!node.IsSequence() || node.size() != 3) {
      return fail(node, key, "must be a list of 3 numbers [x, y, z]" + sizeNote(node));
    }
    ScenarioVec3 v{};
    for (size_t i = 0; i < 3; ++i) {
      if (!number(node[i], key + "[" + std::to_string(i) + "]", v[i], -limit, limit)) {
        return false;
      }
    }
    out = v;
    return true;
  }
  bool optVec3(const YAML::Node& parent, const char* name, const std::string& path,
               ScenarioVec3& out, double limit) {
    const YAML::Node n = parent[name];
    return !n.IsDefined() || vec3(n, join(path, name), out, limit);
  }

  bool sequence(const YAML::Node& node, const std::string& key) {
    if (!node.IsSequence()) {
      return fail(node, key, "must be a list");
    }
    return true;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }
  static std::string sizeNote(const YAML::Node& node) {
    return node.IsSequence() ? " (got " + std::to_string(node.size()) + ")" : std::string();
  }

 private:
  static bool isBoolText(const std::string& s) {
    static const std::set<std::string> words = {
        "true", "false", "True", "False", "TRUE", "FALSE", "yes", "no", "Yes", "No", "YES",
        "NO",   "on",    "off",  "On",    "Off",  "ON",    "OFF", "y",  "n",   "Y",  "N"};
    return words.count(s) > 0;
  }

  std::string file_;
  std::string error_;
};

// ---- sections ----------------------------------------------------------------------------------

constexpr double kMaxPos = 10000;   // m, any coordinate
constexpr double kMaxTime = 36000;  // s

bool readParamMap(Reader& r, const YAML::Node& node, const std::string& path,
                  const ScenarioLoadOptions& opt, std::vector<ScenarioParam>& out) {
  if (!node.IsMap()) {
    return r.fail(node, path, "must be a mapping NAME: value");
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::string key = path + "." + name;
    if (!validParamName(name)) {
      return r.fail(kv.first, key, "not a parameter name (A-Z, 0-9, _, at most 16 characters)");
    }
    if (!seen.insert(name).second) {
      return r.fail(kv.first, key, "given twice");
    }
    ScenarioParam p;
    p.name = name;
    p.line = Reader::lineOf(kv.first);
    if (!r.number(kv.second, key, p.value, -1e9, 1e9)) {
      return false;
    }
    std::string why;
    if (opt.check_parameter && !opt.check_parameter(name, p.value, why)) {
      return r.fail(kv.first, key, why.empty() ? "rejected" : why);
    }
    out.push_back(p);
  }
  return true;
}

bool readInitial(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.map(n, "initial", {"position", "velocity", "yaw_deg", "in_air"})) return false;
  if (n["in_air"].IsDefined() && !r.boolean(n["in_air"], "initial.in_air", sc.initial_in_air)) {
    return false;
  }
  return r.optVec3(n, "position", "initial", sc.initial_position, kMaxPos) &&
         r.optVec3(n, "velocity", "initial", sc.initial_velocity, 100) &&
         r.optNumber(n, "yaw_deg", "initial", sc.initial_yaw_deg, -360, 360);
}

bool readPoint(Reader& r, const YAML::Node& at, const std::string& key, ScenarioWaypoint& wp) {
  if (!at.IsSequence() || (at.size() != 4 && at.size() != 6)) {
    return r.fail(at, key,
                  "a waypoint is [x, y, z, yaw_deg] or [x, y, z, yaw_deg, roll_deg, pitch_deg]" +
                      Reader::sizeNote(at));
  }
  for (size_t i = 0; i < 3; ++i) {
    if (!r.number(at[i], Reader::index(key, i), wp.position[i], -kMaxPos, kMaxPos)) return false;
  }
  if (!r.number(at[3], Reader::index(key, 3) + " (yaw_deg)", wp.yaw_deg, -360, 360)) return false;
  if (at.size() == 6) {
    wp.has_attitude = true;
    if (!r.number(at[4], Reader::index(key, 4) + " (roll_deg)", wp.roll_deg, -90, 90) ||
        !r.number(at[5], Reader::index(key, 5) + " (pitch_deg)", wp.pitch_deg, -90, 90)) {
      return false;
    }
  }
  return true;
}

bool readWaypoints(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.map(n, "waypoints", {"acceptance_m", "hold_s", "timeout_s", "points"})) return false;
  double acceptance = 0.3;
  double hold = 0;
  double timeout = 0;
  if (!r.optNumber(n, "acceptance_m", "waypoints", acceptance, 0, 100, true) ||
      !r.optNumber(n, "hold_s", "waypoints", hold, 0, kMaxTime) ||
      !r.optNumber(n, "timeout_s", "waypoints", timeout, 0, kMaxTime)) {
    return false;
  }
  const YAML::Node pts = n["points"];
  if (!pts.IsDefined()) {
    return r.fail(n, "waypoints.points", "missing (the list of waypoints)");
  }
  if (!r.sequence(pts, "waypoints.points")) return false;
  for (size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node p = pts[i];
    const std::string key = Reader::index("waypoints.points", i);
    ScenarioWaypoint wp;
    wp.acceptance_m = acceptance;
    wp.hold_s = hold;
    wp.timeout_s = timeout;
    wp.line = Reader::lineOf(p);
    if (p.IsMap()) {
      if (!r.map(p, key, {"at", "acceptance_m", "hold_s", "timeout_s"})) return false;
      if (!p["at"].IsDefined()) return r.fail(p, key + ".at", "missing");
      if (!readPoint(r, p["at"], key + ".at", wp) ||
          !r.optNumber(p, "acceptance_m", key, wp.acceptance_m, 0, 100, true) ||
          !r.optNumber(p, "hold_s", key, wp.hold_s, 0, kMaxTime) ||
          !r.optNumber(p, "timeout_s", key, wp.timeout_s, 0, kMaxTime)) {
        return false;
      }
    } else if (!readPoint(r, p, key, wp)) {
      return false;
    }
    sc.waypoints.push_back(wp);
  }
  return true;
}

bool readParamChanges(Reader& r, const YAML::Node& n, const ScenarioLoadOptions& opt,
                      Scenario& sc) {
  if (!r.sequence(n, "parameter_changes")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node c = n[i];
    const std::string key = Reader::index("parameter_changes", i);
    if (!r.map(c, key, {"time_s", "name", "value"})) return false;
    for (const char* req : {"time_s", "name", "value"}) {
      if (!c[req].IsDefined()) return r.fail(c, key + "." + req, "missing");
    }
    ScenarioParamChange pc;
    pc.line = Reader::lineOf(c);
    if (!r.number(c["time_s"], key + ".time_s", pc.time_s, 0, kMaxTime) ||
        !r.string(c["name"], key + ".name", pc.name) ||
        !r.number(c["value"], key + ".value", pc.value, -1e9, 1e9)) {
      return false;
    }
    if (!validParamName(pc.name)) {
      return r.fail(
          c["name"], key + ".name",
          "'" + pc.name + "' is not a parameter name (A-Z, 0-9, _, at most 16 characters)");
    }
    std::string why;
    if (opt.check_parameter && !opt.check_parameter(pc.name, pc.value, why)) {
      return r.fail(c["name"], key + ".name", why.empty() ? "rejected" : why);
    }
    sc.parameter_changes.push_back(pc);
  }
  std::stable_sort(sc.parameter_changes.begin(), sc.parameter_changes.end(),
                   [](const ScenarioParamChange& a, const ScenarioParamChange& b) {
                     return a.time_s < b.time_s;
                   });
  return true;
}

bool readWind(Reader& r, const YAML::Node& n, Scenario& sc) {
  ScenarioWind& w = sc.wind;
  if (!r.map(n, "wind", {"steady_mps", "turbulence_mps", "turbulence_scale_m", "gusts"}))
    return false;
  if (!r.optVec3(n, "steady_mps", "wind", w.steady_mps, 60) ||
      !r.optNumber(n, "turbulence_mps", "wind", w.turbulence_mps, 0, 30) ||
      !r.optNumber(n, "turbulence_scale_m", "wind", w.turbulence_scale_m, 0, 10000, true)) {
    return false;
  }
  const YAML::Node g = n["gusts"];
  if (!g.IsDefined()) return true;
  if (!r.sequence(g, "wind.gusts")) return false;
  for (size_t i = 0; i < g.size(); ++i) {
    const std::string key = Reader::index("wind.gusts", i);
    ScenarioGust gust;
    if (!r.map(g[i], key, {"start_s", "duration_s", "peak_mps"})) return false;
    if (!g[i]["peak_mps"].IsDefined()) return r.fail(g[i], key + ".peak_mps", "missing");
    if (!r.optNumber(g[i], "start_s", key, gust.start_s, 0, kMaxTime) ||
        !r.optNumber(g[i], "duration_s", key, gust.duration_s, 0, kMaxTime, true) ||
        !r.vec3(g[i]["peak_mps"], key + ".peak_mps", gust.peak_mps, 60)) {
      return false;
    }
    w.gusts.push_back(gust);
  }
  return true;
}

bool readWalls(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "walls")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = Reader::index("walls", i);
    const YAML::Node w = n[i];
    ScenarioWall wall;
    wall.line = Reader::lineOf(w);
    if (!r.map(w, key, {"point", "normal", "stiffness_npm", "damping_nspm", "friction"}))
      return false;
    for (const char* req : {"point", "normal"}) {
      if (!w[req].IsDefined()) return r.fail(w, key + "." + req, "missing");
    }
    if (!r.vec3(w["point"], key + ".point", wall.point, kMaxPos) ||
        !r.vec3(w["normal"], key + ".normal", wall.normal, 1e6) ||
        !r.optNumber(w, "stiffness_npm", key, wall.stiffness_npm, 0, 1e7, true) ||
        !r.optNumber(w, "damping_nspm", key, wall.damping_nspm, 0, 1e6) ||
        !r.optNumber(w, "friction", key, wall.friction, 0, 2)) {
      return false;
    }
    const double len = std::sqrt(wall.normal[0] * wall.normal[0] + wall.normal[1] * wall.normal[1] +
                                 wall.normal[2] * wall.normal[2]);
    if (!(len > 1e-9)) {
      return r.fail(w["normal"], key + ".normal", "must not be the zero vector");
    }
    for (double& c : wall.normal) {
      c /= len;
    }
    sc.walls.push_back(wall);
  }
  return true;
}

bool readForces(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "external_forces")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = Reader::index("external_forces", i);
    const YAML::Node f = n[i];
    ScenarioForce force;
    if (!r.map(f, key, {"start_s", "duration_s", "force_n", "torque_nm", "frame"})) return false;
    if (!r.optNumber(f, "start_s", key, force.start_s, 0, kMaxTime) ||
        !r.optNumber(f, "duration_s", key, force.duration_s, 0, kMaxTime, true) ||
        !r.optVec3(f, "force_n", key, force.force_n, 1e4) ||
        !r.optVec3(f, "torque_nm", key, force.torque_nm, 1e3)) {
      return false;
    }
    if (f["frame"].IsDefined()) {
      std::string frame;
      if (!r.string(f["frame"], key + ".frame", frame)) return false;
      if (frame != "ned" && frame != "body") {
        return r.fail(f["frame"], key + ".frame", "must be 'ned' or 'body', got '" + frame + "'");
      }
      force.body_frame = frame == "body";
    }
    sc.external_forces.push_back(force);
  }
  return true;
}

bool readFailures(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "failures")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = Reader::index("failures", i);
    const YAML::Node f = n[i];
    ScenarioRotorFailure fail;
    fail.line = Reader::lineOf(f);
    if (!r.map(f, key, {"rotor", "time_s", "efficiency"})) return false;
    for (const char* req : {"rotor", "time_s"}) {
      if (!f[req].IsDefined()) return r.fail(f, key + "." + req, "missing");
    }
    long long rotor = 0;
    if (!r.integer(f["rotor"], key + ".rotor", rotor, 0, 11) ||
        !r.number(f["time_s"], key + ".time_s", fail.time_s, 0, kMaxTime) ||
        !r.optNumber(f, "efficiency", key, fail.efficiency, 0, 1)) {
      return false;
    }
    fail.rotor = static_cast<int>(rotor);
    sc.failures.push_back(fail);
  }
  return true;
}

bool readNoise(Reader& r, const YAML::Node& n, Scenario& sc) {
  ScenarioSensorNoise& s = sc.sensor_noise;
  if (!r.map(n, "sensor_noise", {"position_m", "velocity_mps", "attitude_deg", "gyro_dps"}))
    return false;
  return r.optNumber(n, "position_m", "sensor_noise", s.position_m, 0, 10) &&
         r.optNumber(n, "velocity_mps", "sensor_noise", s.velocity_mps, 0, 10) &&
         r.optNumber(n, "attitude_deg", "sensor_noise", s.attitude_deg, 0, 30) &&
         r.optNumber(n, "gyro_dps", "sensor_noise", s.gyro_dps, 0, 100);
}

bool readVariants(Reader& r, const YAML::Node& n, const ScenarioLoadOptions& opt, Scenario& sc) {
  if (!r.sequence(n, "variants")) return false;
  std::set<std::string> labels;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = Reader::index("variants", i);
    const YAML::Node v = n[i];
    ScenarioVariant var;
    var.line = Reader::lineOf(v);
    if (!r.map(v, key, {"label", "parameters"})) return false;
    if (!v["label"].IsDefined()) return r.fail(v, key + ".label", "missing");
    if (!r.string(v["label"], key + ".label", var.label)) return false;
    const bool label_ok =
        !var.label.empty() && std::all_of(var.label.begin(), var.label.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 c == '_' || c == '-';
        });
    if (!label_ok) {
      return r.fail(v["label"], key + ".label",
                    "'" + var.label + "' must be letters, digits, '_' or '-' (it names a folder)");
    }
    if (!labels.insert(var.label).second) {
      return r.fail(v["label"], key + ".label", "'" + var.label + "' used twice");
    }
    if (v["parameters"].IsDefined() &&
        !readParamMap(r, v["parameters"], key + ".parameters", opt, var.parameters)) {
      return false;
    }
    sc.variants.push_back(var);
  }
  return true;
}

bool resolveAirframe(Reader& r, const YAML::Node& node, const std::string& base_dir,
                     const ScenarioLoadOptions& opt, std::string& out) {
  std::string text;
  if (!r.string(node, "airframe", text)) return false;
  if (text.empty()) return r.fail(node, "airframe", "must not be empty");
  const fs::path p(text);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    candidates.push_back(fs::path(base_dir.empty() ? "." : base_dir) / p);
    if (!opt.repo_root.empty()) {
      candidates.push_back(fs::path(opt.repo_root) / p);
    }
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      out = fs::weakly_canonical(c, ec).string();
      if (ec) out = c.lexically_normal().string();
      return true;
    }
  }
  if (!opt.require_airframe) {
    out = candidates.front().lexically_normal().string();
    return true;
  }
  std::string tried;
  for (const fs::path& c : candidates) {
    tried += (tried.empty() ? "" : ", ") + c.lexically_normal().string();
  }
  return r.fail(node, "airframe", "file '" + text + "' not found (looked at " + tried + ")");
}

bool readScenario(Reader& r, const YAML::Node& root, const std::string& base_dir,
                  const ScenarioLoadOptions& opt, Scenario& sc) {
  if (root.IsNull() || !root.IsDefined()) {
    return r.failLine(0, "", "empty scenario (expected a mapping of keys, see docs/scenarios.md)");
  }
  if (!r.map(root, "",
             {"name", "description", "airframe", "duration_s", "seed", "log_rate_hz", "initial",
              "takeoff_alt_m", "land_at_end", "parameters", "parameter_changes", "waypoints",
              "wind", "walls", "external_forces", "failures", "sensor_noise", "variants"})) {
    return false;
  }
  if (root["name"].IsDefined() && !r.string(root["name"], "name", sc.name)) return false;
  if (root["description"].IsDefined() &&
      !r.string(root["description"], "description", sc.description)) {
    return false;
  }
  if (root["airframe"].IsDefined() &&
      !resolveAirframe(r, root["airframe"], base_dir, opt, sc.airframe)) {
    return false;
  }
  if (!r.optNumber(root, "duration_s", "", sc.duration_s, 0, kMaxTime, true) ||
      !r.optNumber(root, "log_rate_hz", "", sc.log_rate_hz, 0, 10000, true) ||
      !r.optNumber(root, "takeoff_alt_m", "", sc.takeoff_alt_m, 0, 1000)) {
    return false;
  }
  if (root["seed"].IsDefined()) {
    long long seed = 0;
    if (!r.integer(root["seed"], "seed", seed, 0, (1LL << 53))) return false;
    sc.seed = static_cast<uint64_t>(seed);
  }
  if (root["land_at_end"].IsDefined() &&
      !r.boolean(root["land_at_end"], "land_at_end", sc.land_at_end)) {
    return false;
  }
  if (root["initial"].IsDefined() && !readInitial(r, root["initial"], sc)) return false;
  if (root["parameters"].IsDefined() &&
      !readParamMap(r, root["parameters"], "parameters", opt, sc.parameters)) {
    return false;
  }
  if (root["parameter_changes"].IsDefined() &&
      !readParamChanges(r, root["parameter_changes"], opt, sc)) {
    return false;
  }
  if (root["waypoints"].IsDefined() && !readWaypoints(r, root["waypoints"], sc)) return false;
  if (root["wind"].IsDefined() && !readWind(r, root["wind"], sc)) return false;
  if (root["walls"].IsDefined() && !readWalls(r, root["walls"], sc)) return false;
  if (root["external_forces"].IsDefined() && !readForces(r, root["external_forces"], sc))
    return false;
  if (root["failures"].IsDefined() && !readFailures(r, root["failures"], sc)) return false;
  if (root["sensor_noise"].IsDefined() && !readNoise(r, root["sensor_noise"], sc)) return false;
  if (root["variants"].IsDefined() && !readVariants(r, root["variants"], opt, sc)) return false;

  // Cross-key checks: timed events must fall inside the flight.
  for (const auto& pc : sc.parameter_changes) {
    if (pc.time_s > sc.duration_s) {
      return r.failLine(pc.line, "parameter_changes.time_s",
                        fmt(pc.time_s) + " s is after the end of the flight (duration_s " +
                            fmt(sc.duration_s) + ")");
    }
  }
  for (const auto& f : sc.failures) {
    if (f.time_s > sc.duration_s) {
      return r.failLine(f.line, "failures.time_s",
                        fmt(f.time_s) + " s is after the end of the flight (duration_s " +
                            fmt(sc.duration_s) + ")");
    }
  }
  return true;
}

}  // namespace

Result parseScenario(const std::string& yaml_text, const std::string& file_label,
                     const std::string& base_dir, Scenario& out, std::string& error,
                     const ScenarioLoadOptions& options) {
  Reader r(file_label);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    error = file_label + ":" + std::to_string(e.mark.line + 1) + ":" +
            std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg;
    return Result::failure("invalid scenario");
  }
  Scenario sc;
  sc.path = file_label;
  sc.name = fs::path(file_label).stem().string();
  bool ok = false;
  try {
    ok = readScenario(r, root, base_dir, options, sc);
  } catch (const YAML::Exception& e) {
    // Conversions are checked before use, so this is a yaml-cpp surprise; still report where.
    r.failLine(e.mark.line + 1, "", e.msg);
    ok = false;
  }
  if (!ok) {
    error = r.error();
    return Result::failure("invalid scenario");
  }
  out = std::move(sc);
  return Result::success();
}

Result loadScenario(const std::string& path, Scenario& out, std::string& error,
                    const ScenarioLoadOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot read scenario file";
    return Result::failure("cannot read scenario");
  }
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return parseScenario(ss.str(), path, base, out, error, options);
}

}  // namespace fullact::sitl
