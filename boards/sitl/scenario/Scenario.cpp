#include "scenario/Scenario.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "host_io.hpp"
#include "scenario/ScenarioSchema.hpp"

namespace fullact::sitl {

namespace {

namespace fs = std::filesystem;
using T = ScenarioKeyType;
using board::echo;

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

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// A mapping of the file being read: the node, its place in the schema ("walls[]") and its key path
// in messages ("walls[0]").
struct Section {
  YAML::Node node;
  std::string schema;
  std::string at;
};

// Validating reader: every getter checks type and range against the schema table and, on the first
// problem, records "<file>:<line>: <key>: <what>" and returns false. Callers stop at the first
// false. An absent optional key takes the table's default (when it has one).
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
  static std::string sizeNote(const YAML::Node& node) {
    return node.IsSequence() ? " (got " + std::to_string(node.size()) + ")" : std::string();
  }

  // `node` must be a mapping of the schema's keys under `schema`, each at most once, the required
  // ones present.
  bool open(const YAML::Node& node, const std::string& schema, const std::string& at,
            Section& out) {
    if (!node.IsMap()) {
      return fail(node, at.empty() ? "(top level)" : at, "must be a mapping of keys to values");
    }
    const std::vector<const ScenarioKey*> keys = scenarioChildren(schema);
    std::set<std::string> allowed;
    for (const ScenarioKey* k : keys) {
      allowed.insert(scenarioKeyName(k->path));
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        return fail(kv.first, at, "keys must be plain names");
      }
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) {
          list += (list.empty() ? "" : ", ") + a;
        }
        return fail(kv.first, join(at, echo(key)), "unknown key (allowed here: " + list + ")");
      }
      if (!seen.insert(key).second) {
        return fail(kv.first, join(at, key), "given twice");
      }
    }
    for (const ScenarioKey* k : keys) {
      const std::string name = scenarioKeyName(k->path);
      if (k->required && !node[name].IsDefined()) {
        return fail(node, join(at, name), "missing");
      }
    }
    out = {node, schema, at};
    return true;
  }

  // The key `name` of `s` when given, else nothing to read (defaults applied by the caller's get).
  const ScenarioKey* spec(const Section& s, const char* name, T type) {
    const ScenarioKey* k = findScenarioKey(join(s.schema, name));
    if (k == nullptr || k->type != type) {
      failLine(lineOf(s.node), join(s.at, name), "no such key of this type in the schema table");
      return nullptr;
    }
    return k;
  }

  bool get(const Section& s, const char* name, double& out) {
    const ScenarioKey* k = spec(s, name, T::Number);
    if (k == nullptr) return false;
    const YAML::Node n = s.node[name];
    if (!n.IsDefined()) {
      out = std::isnan(k->def) ? out : k->def;
      return true;
    }
    return number(n, join(s.at, name), *k, out);
  }

  bool get(const Section& s, const char* name, ScenarioVec3& out) {
    const ScenarioKey* k = spec(s, name, T::Vec3);
    if (k == nullptr) return false;
    const YAML::Node n = s.node[name];
    if (!n.IsDefined()) {
      if (!std::isnan(k->def)) out = {k->def, k->def, k->def};
      return true;
    }
    const std::string key = join(s.at, name);
    if (!n.IsSequence() || n.size() != 3) {
      return fail(n, key, "must be a list of 3 numbers [x, y, z]" + sizeNote(n));
    }
    ScenarioVec3 v{};
    for (size_t i = 0; i < 3; ++i) {
      if (!number(n[i], index(key, i), *k, v[i])) {
        return false;
      }
    }
    out = v;
    return true;
  }

  bool get(const Section& s, const char* name, bool& out) {
    const ScenarioKey* k = spec(s, name, T::Bool);
    if (k == nullptr) return false;
    const YAML::Node n = s.node[name];
    if (!n.IsDefined()) {
      out = std::isnan(k->def) ? out : k->def != 0.0;
      return true;
    }
    if (!n.IsScalar() || quoted(n) || !isBoolText(n.Scalar())) {
      return fail(n, join(s.at, name), "must be true or false");
    }
    out = n.as<bool>();
    return true;
  }

  bool get(const Section& s, const char* name, std::string& out, T type = T::String) {
    if (spec(s, name, type) == nullptr) return false;
    const YAML::Node n = s.node[name];
    return !n.IsDefined() || string(n, join(s.at, name), out);
  }

  bool integer(const Section& s, const char* name, long long& out) {
    const ScenarioKey* k = spec(s, name, T::Integer);
    if (k == nullptr) return false;
    const YAML::Node n = s.node[name];
    if (!n.IsDefined()) {
      out = std::isnan(k->def) ? out : static_cast<long long>(k->def);
      return true;
    }
    const std::string key = join(s.at, name);
    long long v = 0;
    if (!n.IsScalar() || quoted(n) || !YAML::convert<long long>::decode(n, v)) {
      return fail(
          n, key,
          "must be a whole number" + (n.IsScalar() ? ", got " + scalarText(n) : std::string()));
    }
    const auto lo = static_cast<long long>(k->lo);
    const auto hi = static_cast<long long>(k->hi);
    if (v < lo || v > hi) {
      return fail(n, key,
                  std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
    }
    out = v;
    return true;
  }

  // A Choice key: one of the table's words, or `out` unchanged when absent.
  bool choice(const Section& s, const char* name, std::string& out) {
    const ScenarioKey* k = spec(s, name, T::Choice);
    if (k == nullptr) return false;
    const YAML::Node n = s.node[name];
    if (!n.IsDefined()) return true;
    const std::string key = join(s.at, name);
    std::string word;
    if (!string(n, key, word)) return false;
    std::vector<std::string> words;
    std::stringstream ss(k->choices);
    for (std::string w; std::getline(ss, w, '|');) {
      words.push_back(w);
    }
    if (std::find(words.begin(), words.end(), word) != words.end()) {
      out = word;
      return true;
    }
    std::string list;
    for (size_t i = 0; i < words.size(); ++i) {
      list += (i == 0 ? "" : (i + 1 == words.size() ? " or " : ", ")) + ("'" + words[i] + "'");
    }
    return fail(n, key, "must be " + list + ", got '" + echo(word) + "'");
  }

  // A finite number within the range of `k`.
  bool number(const YAML::Node& node, const std::string& key, const ScenarioKey& k, double& out) {
    if (!node.IsScalar()) {
      return fail(node, key, "must be a number");
    }
    double v = 0;
    if (quoted(node) || !YAML::convert<double>::decode(node, v) || isBoolText(node.Scalar())) {
      return fail(node, key, "must be a number, got " + scalarText(node));
    }
    if (!std::isfinite(v)) {
      return fail(node, key, "must be finite, got " + scalarText(node));
    }
    if ((k.lo_open ? !(v > k.lo) : !(v >= k.lo)) || !(v <= k.hi)) {
      return fail(node, key,
                  fmt(v) + " is out of range " + (k.lo_open ? "(" : "[") + fmt(k.lo) + ", " +
                      fmt(k.hi) + "]");
    }
    out = v;
    return true;
  }

  bool string(const YAML::Node& node, const std::string& key, std::string& out) {
    if (!node.IsScalar()) {
      return fail(node, key, "must be a string");
    }
    out = node.Scalar();
    return true;
  }

  bool sequence(const YAML::Node& node, const std::string& key) {
    if (!node.IsSequence()) {
      return fail(node, key, "must be a list");
    }
    return true;
  }

 private:
  // A quoted scalar ('5', "true") is a string in YAML, whatever it spells.
  static bool quoted(const YAML::Node& n) { return n.Tag() == "!"; }
  static std::string scalarText(const YAML::Node& n) {
    return quoted(n) ? "the string '" + echo(n.Scalar()) + "'" : "'" + echo(n.Scalar()) + "'";
  }
  static bool isBoolText(const std::string& s) {
    static const std::set<std::string> words = {
        "true", "false", "True", "False", "TRUE", "FALSE", "yes", "no", "Yes", "No", "YES",
        "NO",   "on",    "off",  "On",    "Off",  "ON",    "OFF", "y",  "n",   "Y",  "N"};
    return words.count(s) > 0;
  }

  std::string file_;
  std::string error_;
};

// The table entry of a key the reader relies on (present by construction; the schema test checks).
const ScenarioKey& schemaKey(const char* path) {
  static const ScenarioKey none{"", T::Number, "", false, 0, "", 1, 0, false, "", "", "", ""};
  const ScenarioKey* k = findScenarioKey(path);
  return k != nullptr ? *k : none;
}

// yaml-cpp takes a quoted scalar that runs to the end of the file (`name: "abc` and a newline)
// as if it were closed. Every quoted scalar of the tree must find its closing quote in the text.
bool quoteClosed(const std::string& text, size_t pos) {
  const char q = text[pos];
  for (size_t i = pos + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;  // escaped character
    } else if (text[i] == q) {
      if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is a quote inside a single-quoted scalar
      } else {
        return true;
      }
    }
  }
  return false;
}

bool quotesClosed(Reader& r, const YAML::Node& node, const std::string& text) {
  if (!node.IsDefined()) {
    return true;
  }
  if (node.IsScalar()) {
    const YAML::Mark m = node.Mark();
    const bool is_quote =
        m.pos >= 0 && static_cast<size_t>(m.pos) < text.size() &&
        (text[static_cast<size_t>(m.pos)] == '"' || text[static_cast<size_t>(m.pos)] == '\'');
    if (node.Tag() == "!" && is_quote && !quoteClosed(text, static_cast<size_t>(m.pos))) {
      return r.fail(node, "", "unterminated quoted string (no closing quote before the end)");
    }
    return true;
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (node.IsMap() ? !(quotesClosed(r, it->first, text) && quotesClosed(r, it->second, text))
                     : !quotesClosed(r, *it, text)) {
      return false;
    }
  }
  return true;
}

// ---- sections ----------------------------------------------------------------------------------

bool readParamMap(Reader& r, const YAML::Node& node, const std::string& path,
                  const ScenarioKey& spec, const ScenarioLoadOptions& opt,
                  std::vector<ScenarioParam>& out) {
  if (!node.IsMap()) {
    return r.fail(node, path, "must be a mapping NAME: value");
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::string key = path + "." + echo(name);
    if (!validParamName(name)) {
      return r.fail(kv.first, key, "not a parameter name (A-Z, 0-9, _, at most 16 characters)");
    }
    if (!seen.insert(name).second) {
      return r.fail(kv.first, key, "given twice");
    }
    ScenarioParam p;
    p.name = name;
    p.line = Reader::lineOf(kv.first);
    if (!r.number(kv.second, key, spec, p.value)) {
      return false;
    }
    std::string why;
    if (opt.check_parameter_name && !opt.check_parameter_name(name, false, why)) {
      return r.fail(kv.first, key, why.empty() ? "rejected" : why);
    }
    if (opt.check_parameter && !opt.check_parameter(name, p.value, why)) {
      return r.fail(kv.first, key, why.empty() ? "rejected" : why);
    }
    out.push_back(p);
  }
  return true;
}

bool readInitial(Reader& r, const YAML::Node& n, Scenario& sc) {
  Section s;
  return r.open(n, "initial", "initial", s) && r.get(s, "in_air", sc.initial_in_air) &&
         r.get(s, "position", sc.initial_position) && r.get(s, "velocity", sc.initial_velocity) &&
         r.get(s, "yaw_deg", sc.initial_yaw_deg);
}

// A waypoint list: its elements' ranges are the schema's "<schema>#..." rows.
bool readPoint(Reader& r, const YAML::Node& at, const std::string& key, ScenarioWaypoint& wp) {
  if (!at.IsSequence() || (at.size() != 4 && at.size() != 6)) {
    return r.fail(at, key,
                  "a waypoint is [x, y, z, yaw_deg] or [x, y, z, yaw_deg, roll_deg, pitch_deg]" +
                      Reader::sizeNote(at));
  }
  const ScenarioKey& xyz = schemaKey("waypoints.points[]#x, y, z");
  for (size_t i = 0; i < 3; ++i) {
    if (!r.number(at[i], index(key, i), xyz, wp.position[i])) return false;
  }
  if (!r.number(at[3], index(key, 3) + " (yaw_deg)", schemaKey("waypoints.points[]#yaw_deg"),
                wp.yaw_deg)) {
    return false;
  }
  if (at.size() == 6) {
    wp.has_attitude = true;
    if (!r.number(at[4], index(key, 4) + " (roll_deg)", schemaKey("waypoints.points[]#roll_deg"),
                  wp.roll_deg) ||
        !r.number(at[5], index(key, 5) + " (pitch_deg)", schemaKey("waypoints.points[]#pitch_deg"),
                  wp.pitch_deg)) {
      return false;
    }
  }
  return true;
}

bool readWaypoints(Reader& r, const YAML::Node& n, Scenario& sc) {
  Section s;
  ScenarioWaypoint defaults;
  if (!r.open(n, "waypoints", "waypoints", s) || !r.get(s, "acceptance_m", defaults.acceptance_m) ||
      !r.get(s, "hold_s", defaults.hold_s) || !r.get(s, "timeout_s", defaults.timeout_s)) {
    return false;
  }
  const YAML::Node pts = n["points"];
  if (!r.sequence(pts, "waypoints.points")) return false;
  for (size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node p = pts[i];
    const std::string key = index("waypoints.points", i);
    ScenarioWaypoint wp = defaults;
    wp.line = Reader::lineOf(p);
    if (p.IsMap()) {
      Section ps;
      if (!r.open(p, "waypoints.points[]", key, ps) || !readPoint(r, p["at"], key + ".at", wp) ||
          !r.get(ps, "acceptance_m", wp.acceptance_m) || !r.get(ps, "hold_s", wp.hold_s) ||
          !r.get(ps, "timeout_s", wp.timeout_s)) {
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
    const std::string key = index("parameter_changes", i);
    Section s;
    ScenarioParamChange pc;
    pc.line = Reader::lineOf(c);
    if (!r.open(c, "parameter_changes[]", key, s) || !r.get(s, "time_s", pc.time_s) ||
        !r.get(s, "name", pc.name) || !r.get(s, "value", pc.value)) {
      return false;
    }
    if (!validParamName(pc.name)) {
      return r.fail(
          c["name"], key + ".name",
          "'" + echo(pc.name) + "' is not a parameter name (A-Z, 0-9, _, at most 16 characters)");
    }
    std::string why;
    if (opt.check_parameter_name && !opt.check_parameter_name(pc.name, true, why)) {
      return r.fail(c["name"], key + ".name", why.empty() ? "rejected" : why);
    }
    if (opt.check_parameter && !opt.check_parameter(pc.name, pc.value, why)) {
      return r.fail(c["value"], key + ".value", why.empty() ? "rejected" : why);
    }
    sc.parameter_changes.push_back(pc);
  }
  std::stable_sort(sc.parameter_changes.begin(), sc.parameter_changes.end(),
                   [](const ScenarioParamChange& a, const ScenarioParamChange& b) {
                     return a.time_s < b.time_s;
                   });
  return true;
}

template <typename E>
void sortByTime(std::vector<E>& v) {
  std::stable_sort(v.begin(), v.end(), [](const E& a, const E& b) { return a.time_s < b.time_s; });
}

bool readSticks(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "sticks")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    Section s;
    ScenarioSticks st;
    st.line = Reader::lineOf(n[i]);
    if (!r.open(n[i], "sticks[]", index("sticks", i), s) || !r.get(s, "time_s", st.time_s) ||
        !r.get(s, "roll", st.roll) || !r.get(s, "pitch", st.pitch) || !r.get(s, "yaw", st.yaw) ||
        !r.get(s, "throttle", st.throttle) || !r.get(s, "lost", st.lost)) {
      return false;
    }
    sc.sticks.push_back(st);
  }
  sortByTime(sc.sticks);
  return true;
}

bool readOffboard(Reader& r, const YAML::Node& n, Scenario& sc) {
  Section s;
  if (!r.open(n, "offboard", "offboard", s) || !r.get(s, "rate_hz", sc.offboard_rate_hz)) {
    return false;
  }
  const YAML::Node sp = n["setpoints"];
  if (!r.sequence(sp, "offboard.setpoints")) return false;
  for (size_t i = 0; i < sp.size(); ++i) {
    Section e;
    ScenarioOffboard o;
    o.line = Reader::lineOf(sp[i]);
    if (!r.open(sp[i], "offboard.setpoints[]", index("offboard.setpoints", i), e) ||
        !r.get(e, "time_s", o.time_s) || !r.get(e, "position", o.position) ||
        !r.get(e, "velocity", o.velocity) || !r.get(e, "acceleration", o.acceleration) ||
        !r.get(e, "yaw_deg", o.yaw_deg) || !r.get(e, "lost", o.lost)) {
      return false;
    }
    sc.offboard.push_back(o);
  }
  sortByTime(sc.offboard);
  return true;
}

bool readModeChanges(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "mode_changes")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    Section s;
    ScenarioModeChange m;
    m.line = Reader::lineOf(n[i]);
    if (!r.open(n[i], "mode_changes[]", index("mode_changes", i), s) ||
        !r.get(s, "time_s", m.time_s) || !r.choice(s, "mode", m.mode)) {
      return false;
    }
    sc.mode_changes.push_back(m);
  }
  sortByTime(sc.mode_changes);
  return true;
}

bool readWind(Reader& r, const YAML::Node& n, Scenario& sc) {
  ScenarioWind& w = sc.wind;
  Section s;
  if (!r.open(n, "wind", "wind", s) || !r.get(s, "steady_mps", w.steady_mps) ||
      !r.get(s, "turbulence_mps", w.turbulence_mps) ||
      !r.get(s, "turbulence_scale_m", w.turbulence_scale_m)) {
    return false;
  }
  const YAML::Node g = n["gusts"];
  if (!g.IsDefined()) return true;
  if (!r.sequence(g, "wind.gusts")) return false;
  for (size_t i = 0; i < g.size(); ++i) {
    Section gs;
    ScenarioGust gust;
    if (!r.open(g[i], "wind.gusts[]", index("wind.gusts", i), gs) ||
        !r.get(gs, "start_s", gust.start_s) || !r.get(gs, "duration_s", gust.duration_s) ||
        !r.get(gs, "peak_mps", gust.peak_mps)) {
      return false;
    }
    w.gusts.push_back(gust);
  }
  return true;
}

bool readWalls(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "walls")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = index("walls", i);
    Section s;
    ScenarioWall wall;
    wall.line = Reader::lineOf(n[i]);
    if (!r.open(n[i], "walls[]", key, s) || !r.get(s, "point", wall.point) ||
        !r.get(s, "normal", wall.normal) || !r.get(s, "stiffness_npm", wall.stiffness_npm) ||
        !r.get(s, "damping_nspm", wall.damping_nspm) || !r.get(s, "friction", wall.friction)) {
      return false;
    }
    const double len = std::sqrt(wall.normal[0] * wall.normal[0] + wall.normal[1] * wall.normal[1] +
                                 wall.normal[2] * wall.normal[2]);
    if (!(len > 1e-9)) {
      return r.fail(n[i]["normal"], key + ".normal", "must not be the zero vector");
    }
    if (wall.normal[2] != 0.0) {
      return r.fail(n[i]["normal"], key + ".normal",
                    "must be horizontal (z = 0): walls are vertical");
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
    Section s;
    ScenarioForce force;
    std::string frame = "ned";
    if (!r.open(n[i], "external_forces[]", index("external_forces", i), s) ||
        !r.get(s, "start_s", force.start_s) || !r.get(s, "duration_s", force.duration_s) ||
        !r.get(s, "force_n", force.force_n) || !r.get(s, "torque_nm", force.torque_nm) ||
        !r.choice(s, "frame", frame)) {
      return false;
    }
    force.body_frame = frame == "body";
    sc.external_forces.push_back(force);
  }
  return true;
}

bool readFailures(Reader& r, const YAML::Node& n, Scenario& sc) {
  if (!r.sequence(n, "failures")) return false;
  for (size_t i = 0; i < n.size(); ++i) {
    Section s;
    ScenarioRotorFailure fail;
    fail.line = Reader::lineOf(n[i]);
    long long rotor = 0;
    if (!r.open(n[i], "failures[]", index("failures", i), s) || !r.integer(s, "rotor", rotor) ||
        !r.get(s, "time_s", fail.time_s) || !r.get(s, "efficiency", fail.efficiency) ||
        !r.get(s, "detected", fail.detected)) {
      return false;
    }
    fail.rotor = static_cast<int>(rotor);
    sc.failures.push_back(fail);
  }
  return true;
}

bool readNoise(Reader& r, const YAML::Node& n, Scenario& sc) {
  ScenarioSensorNoise& noise = sc.sensor_noise;
  Section s;
  return r.open(n, "sensor_noise", "sensor_noise", s) && r.get(s, "position_m", noise.position_m) &&
         r.get(s, "velocity_mps", noise.velocity_mps) &&
         r.get(s, "attitude_deg", noise.attitude_deg) && r.get(s, "gyro_dps", noise.gyro_dps);
}

bool readVariants(Reader& r, const YAML::Node& n, const ScenarioLoadOptions& opt, Scenario& sc) {
  if (!r.sequence(n, "variants")) return false;
  std::set<std::string> labels;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string key = index("variants", i);
    const YAML::Node v = n[i];
    Section s;
    ScenarioVariant var;
    var.line = Reader::lineOf(v);
    if (!r.open(v, "variants[]", key, s) || !r.get(s, "label", var.label)) return false;
    if (!validRunName(var.label)) {
      return r.fail(v["label"], key + ".label",
                    "'" + echo(var.label) +
                        "' must be 1 to 64 letters, digits, '_' or '-' (it names a folder)");
    }
    if (!labels.insert(var.label).second) {
      return r.fail(v["label"], key + ".label", "'" + var.label + "' used twice");
    }
    if (v["parameters"].IsDefined() &&
        !readParamMap(r, v["parameters"], key + ".parameters", schemaKey("variants[].parameters"),
                      opt, var.parameters)) {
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
    const fs::file_status st = fs::status(c, ec);
    if (fs::is_regular_file(st)) {
      out = fs::weakly_canonical(c, ec).string();
      if (ec) out = c.lexically_normal().string();
      return true;
    }
    if (fs::exists(st)) {
      return r.fail(node, "airframe",
                    "'" + echo(c.lexically_normal().string(), 512) + "' is " +
                        (fs::is_directory(st) ? "a directory" : "not a regular file"));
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
  return r.fail(node, "airframe",
                "file '" + echo(text) + "' not found (looked at " + echo(tried, 512) + ")");
}

bool readScenario(Reader& r, const YAML::Node& root, const std::string& base_dir,
                  const ScenarioLoadOptions& opt, Scenario& sc) {
  if (root.IsNull() || !root.IsDefined()) {
    return r.failLine(0, "", "empty scenario (expected a mapping of keys, see docs/scenarios.md)");
  }
  Section s;
  const std::string file_name = sc.name;
  if (!r.open(root, "", "", s) || !r.get(s, "name", sc.name) ||
      !r.get(s, "description", sc.description)) {
    return false;
  }
  if (!validRunName(sc.name)) {
    // The name becomes an output folder (out/sitl/<name>) and a ULog string.
    const std::string rule = " (1 to 64 letters, digits, '_' or '-': it names the output folder)";
    if (root["name"].IsDefined()) {
      return r.fail(root["name"], "name", "'" + echo(sc.name) + "' is not a valid name" + rule);
    }
    return r.failLine(
        0, "name",
        "the file name '" + echo(file_name) + "' cannot name the run" + rule + ": give a `name`");
  }
  if (root["airframe"].IsDefined() &&
      !resolveAirframe(r, root["airframe"], base_dir, opt, sc.airframe)) {
    return false;
  }
  long long seed = static_cast<long long>(sc.seed);
  if (!r.get(s, "duration_s", sc.duration_s) || !r.get(s, "log_rate_hz", sc.log_rate_hz) ||
      !r.get(s, "takeoff_alt_m", sc.takeoff_alt_m) || !r.integer(s, "seed", seed) ||
      !r.get(s, "land_at_end", sc.land_at_end) || !r.get(s, "mission", sc.mission)) {
    return false;
  }
  sc.seed = static_cast<uint64_t>(seed);
  // Whole steps only: nothing is rounded silently (kScenarioStepHz).
  const double steps = sc.duration_s * kScenarioStepHz;
  if (std::fabs(steps - std::round(steps)) > 1e-6 * std::max(1.0, steps)) {
    return r.fail(root["duration_s"], "duration_s",
                  fmt(sc.duration_s) + " s is not a whole number of the " +
                      fmt(1e3 / kScenarioStepHz) + " ms simulation steps");
  }
  const double per_sample = kScenarioStepHz / sc.log_rate_hz;
  if (std::fabs(per_sample - std::round(per_sample)) > 1e-9 * per_sample) {
    return r.fail(root["log_rate_hz"], "log_rate_hz",
                  fmt(sc.log_rate_hz) + " Hz does not divide the " + fmt(kScenarioStepHz) +
                      " Hz simulation rate (e.g. 1000, 500, 250, 200, 100, 50, 10)");
  }
  if (root["initial"].IsDefined() && !readInitial(r, root["initial"], sc)) return false;
  if (root["parameters"].IsDefined() &&
      !readParamMap(r, root["parameters"], "parameters", schemaKey("parameters"), opt,
                    sc.parameters)) {
    return false;
  }
  if (root["parameter_changes"].IsDefined() &&
      !readParamChanges(r, root["parameter_changes"], opt, sc)) {
    return false;
  }
  if (root["waypoints"].IsDefined() && !readWaypoints(r, root["waypoints"], sc)) return false;
  if (root["sticks"].IsDefined() && !readSticks(r, root["sticks"], sc)) return false;
  if (root["offboard"].IsDefined() && !readOffboard(r, root["offboard"], sc)) return false;
  if (root["mode_changes"].IsDefined() && !readModeChanges(r, root["mode_changes"], sc)) {
    return false;
  }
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
  for (const auto& m : sc.mode_changes) {
    if (m.time_s > sc.duration_s) {
      return r.failLine(m.line, "mode_changes.time_s",
                        fmt(m.time_s) + " s is after the end of the flight (duration_s " +
                            fmt(sc.duration_s) + ")");
    }
  }
  if (sc.mission) {
    for (const auto& w : sc.waypoints) {
      if (w.has_attitude || w.timeout_s > 0.0) {
        return r.failLine(w.line, "waypoints.points",
                          "a mission waypoint has no attitude and no timeout (`mission: true`)");
      }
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

// Where each document of a YAML text starts, for at most two documents. yaml-cpp's LoadAll never
// returns on a stray token it cannot place (a ',' at the top: each call yields an empty document
// without consuming it), so the documents are walked with a bounded count instead.
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

bool parseScenario(const std::string& yaml_text, const std::string& file_label,
                   const std::string& base_dir, Scenario& out, std::string& error,
                   const ScenarioLoadOptions& options) {
  Reader r(file_label);
  YAML::Node root;
  try {
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    for (int i = 0; i < 2 && parser.HandleNextDocument(docs); ++i) {
    }
    if (docs.starts.size() > 1) {
      const YAML::Mark& m = docs.starts[1];
      if (m.pos == docs.starts[0].pos) {
        const size_t at = static_cast<size_t>(std::max(m.pos, 0));
        error = file_label + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) +
                ": YAML syntax error: unexpected '" +
                echo(yaml_text.substr(std::min(at, yaml_text.size()), 1), 4) + "'";
        return false;
      }
      r.failLine(m.line + 1, "",
                 "a second YAML document ('---'): a scenario file holds one scenario");
      error = r.error();
      return false;
    }
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    error = file_label + ":" + std::to_string(e.mark.line + 1) + ":" +
            std::to_string(e.mark.column + 1) + ": YAML syntax error: " + echo(e.msg, 200);
    return false;
  }
  if (!quotesClosed(r, root, yaml_text)) {
    error = r.error();
    return false;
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
    return false;
  }
  out = std::move(sc);
  return true;
}

bool loadScenario(const std::string& path, Scenario& out, std::string& error,
                  const ScenarioLoadOptions& options) {
  std::string text;
  if (!board::readInputFile(path, text, error)) {
    return false;
  }
  const std::string base = fs::path(path).parent_path().string();
  return parseScenario(text, path, base, out, error, options);
}

bool validRunName(const std::string& text) {
  return !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

}  // namespace fullact::sitl
