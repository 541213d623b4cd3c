#include "scenario/ScenarioSchema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

namespace {

using T = ScenarioKeyType;
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxPos = 10000;   // m, any coordinate
constexpr double kMaxTime = 36000;  // s, ten hours
constexpr double kMaxParam = 1e9;   // any parameter value; the parameter table checks the rest

// Builders that keep the table readable: one row per key, modifiers for what is unusual.
ScenarioKey key(const char* path, T type, const char* unit, double def, double lo, double hi,
                const char* meaning) {
  return {path, type, unit, false, def, "", lo, hi, false, "", "", meaning, ""};
}
ScenarioKey section(const char* path, T type, const char* default_text, const char* meaning,
                    const char* notes = "") {
  ScenarioKey k = key(path, type, "", kNone, 0, 0, meaning);
  k.default_text = default_text;
  k.notes = notes;
  return k;
}
ScenarioKey text(const char* path, T type, const char* default_text, const char* meaning) {
  return section(path, type, default_text, meaning);
}
ScenarioKey openBelow(ScenarioKey k) {
  k.lo_open = true;
  return k;
}
ScenarioKey required(ScenarioKey k) {
  k.required = true;
  k.def = kNone;
  return k;
}
ScenarioKey shown(ScenarioKey k, const char* default_text) {
  k.default_text = default_text;
  return k;
}
ScenarioKey ranged(ScenarioKey k, const char* range_text) {
  k.range_text = range_text;
  return k;
}

std::vector<ScenarioKey> buildTable() {
  return {
      // ---- top level ----
      ranged(text("name", T::String, "file name without `.yaml`",
                  "name in summaries and plots; names the default output folder"),
             "1 to 64 letters, digits, `_`, `-`"),
      text("description", T::String, "\"\"", "free text"),
      ranged(text("airframe", T::Path, "the runner's default airframe",
                  "airframe parameter file (`.params`); a relative path is looked up next to the "
                  "scenario file, then from the repository root"),
             "file must exist"),
      ranged(openBelow(key("duration_s", T::Number, "s", 30, 0, kMaxTime, "simulated flight time")),
             "(0, 36000], whole ms"),
      ranged(key("seed", T::Integer, "", 1, 0, 9007199254740992.0,
                 "seed of every random process (turbulence, noise); `--seed` overrides"),
             "[0, 2^53]"),
      ranged(openBelow(key("log_rate_hz", T::Number, "Hz", 100, 0, kScenarioStepHz,
                           "rate of the CSV/ULog samples (the last step is always logged)")),
             "divides 1000: 1000, 500, 250, 200, 125, 100, ..."),
      section("initial", T::Mapping, "", "start state, below"),
      key("initial.position", T::Vec3, "m", 0, -kMaxPos, kMaxPos, "start position"),
      key("initial.velocity", T::Vec3, "m/s", 0, -100, 100, "start velocity"),
      key("initial.yaw_deg", T::Number, "deg", 0, -360, 360, "start heading"),
      key("initial.in_air", T::Bool, "", 0, 0, 0,
          "true: start hovering at `position` (motors at hover, flying from t = 0, as the paper's "
          "simulations); false: start landed"),
      key("takeoff_alt_m", T::Number, "m", 0, 0, 1000,
          "> 0: climb this far above the start before the first waypoint; 0: fly straight to it"),
      key("land_at_end", T::Bool, "", 0, 0, 0,
          "after the last waypoint, descend to the start altitude"),
      ranged(shown(key("parameters", T::ParamMap, "", kNone, -kMaxParam, kMaxParam,
                       "values applied at the start (after the airframe file)"),
                   "none"),
             "per parameter"),

      section("parameter_changes", T::List, "none", "timed parameter changes, below",
              "Applied when the simulated time reaches `time_s` (e.g. `{time_s: 10, name: "
              "FA_ATT_MODE, value: 2}` switches to zero-tilt mid-flight, bumplessly at "
              "`FA_SW_RATE`). Sorted by time when loaded, file order kept for equal times. When a "
              "change falls due the runner checks it with the controller's whole parameter set "
              "(`FlightController::checkParameters`): a change the controller would refuse (e.g. "
              "`MPC_THR_HOVER` below `MPC_THR_MIN`) is not made; a geometry change (`CA_ROTOR*`, "
              "`CA_R_REV`) waits for the next disarm. Each change is written to the ULog as a "
              "parameter message with the value in force, and refused or deferred ones as a "
              "warning on stderr and in the ULog; all are listed in summary.json "
              "(`parameter_changes`). `SIH_*` parameters build the plant, which is built once: "
              "they cannot change in flight."),
      ranged(required(key("parameter_changes[].time_s", T::Number, "s", 0, 0, kMaxTime,
                          "simulated time of the change")),
             "[0, `duration_s`]"),
      ranged(required(text("parameter_changes[].name", T::String, "",
                           "parameter name (`A-Z`, `0-9`, `_`, at most 16 characters)")),
             "a FullAct parameter, not `SIH_*`"),
      ranged(required(key("parameter_changes[].value", T::Number, "", 0, -kMaxParam, kMaxParam,
                          "the new value")),
             "per parameter"),

      section("waypoints", T::Mapping, "no waypoints (hover at the start)", "below"),
      openBelow(key("waypoints.acceptance_m", T::Number, "m", 0.3, 0, 100,
                    "default acceptance radius of every point")),
      key("waypoints.hold_s", T::Number, "s", 0, 0, kMaxTime, "default hold time at every point"),
      shown(key("waypoints.timeout_s", T::Number, "s", 0, 0, kMaxTime,
                "default: move on after this long even if not reached"),
            "0 (none)"),
      required(section(
          "waypoints.points", T::List, "", "the waypoints, in order",
          "Each point is either a list `[x, y, z, yaw_deg]` (the paper's 4-D waypoint) or "
          "`[x, y, z, yaw_deg, roll_deg, pitch_deg]` (for fixed-attitude or full-pose flight), or "
          "a mapping with the keys below, which overrides the block's defaults for that point. A "
          "waypoint is reached when the vehicle is within `acceptance_m` of it; the next one "
          "becomes active after a further `hold_s` seconds, or after `timeout_s` seconds since it "
          "became active when that is set (a point pushed into a wall is never reached: "
          "`waypoint_reached_s` in summary.json is then null for it).")),
      required(
          text("waypoints.points[].at", T::Waypoint, "", "the point, in one of the list forms")),
      shown(openBelow(key("waypoints.points[].acceptance_m", T::Number, "m", kNone, 0, 100,
                          "acceptance radius of this point")),
            "`waypoints.acceptance_m`"),
      shown(key("waypoints.points[].hold_s", T::Number, "s", kNone, 0, kMaxTime,
                "hold time at this point"),
            "`waypoints.hold_s`"),
      shown(key("waypoints.points[].timeout_s", T::Number, "s", kNone, 0, kMaxTime,
                "give up this point after this long (0: never)"),
            "`waypoints.timeout_s`"),
      key("waypoints.points[]#x, y, z", T::Element, "m", kNone, -kMaxPos, kMaxPos, "position, NED"),
      key("waypoints.points[]#yaw_deg", T::Element, "deg", kNone, -360, 360, "heading"),
      key("waypoints.points[]#roll_deg", T::Element, "deg", kNone, -90, 90,
          "roll of the attitude (6-element form)"),
      key("waypoints.points[]#pitch_deg", T::Element, "deg", kNone, -90, 90,
          "pitch of the attitude (6-element form)"),

      key("mission", T::Bool, "", 0, 0, 0,
          "true: the waypoints are uploaded as a mission and flown in mission mode (AUTO_MISSION: "
          "a jerk-limited trajectory to each, `acceptance_m` horizontally and NAV_MC_ALT_RAD "
          "vertically, `hold_s` there, a landing item when `land_at_end`); false: each waypoint "
          "is a position step"),

      section("sticks", T::List, "none", "the pilot's sticks, a time line, below",
              "Each entry holds from `time_s` until the next; the sticks are sent at 50 Hz "
              "(PX4 manual_control_setpoint ranges). An entry with `lost: true` stops sending: "
              "after COM_RC_LOSS_T the manual modes fail safe (Hold, then Land)."),
      required(key("sticks[].time_s", T::Number, "s", 0, 0, kMaxTime, "from this time on")),
      key("sticks[].roll", T::Number, "-", 0, -1, 1, "roll stick, right positive"),
      key("sticks[].pitch", T::Number, "-", 0, -1, 1, "pitch stick, forward positive"),
      key("sticks[].yaw", T::Number, "-", 0, -1, 1, "yaw stick, clockwise positive"),
      key("sticks[].throttle", T::Number, "-", 0, -1, 1,
          "throttle stick, up positive (0: centred, hold the altitude)"),
      key("sticks[].lost", T::Bool, "", 0, 0, 0, "true: stop sending from here on"),

      section("offboard", T::Mapping, "none", "an offboard computer's setpoint stream, below"),
      openBelow(key("offboard.rate_hz", T::Number, "Hz", 20, 0, 1000,
                    "stream rate (OFFBOARD needs more than 2 Hz)")),
      required(section("offboard.setpoints", T::List, "", "the setpoints, a time line",
                       "Each entry is sent from `time_s` until the next. Components not given are "
                       "not controlled (PX4 trajectory_setpoint's NaN rule). An entry with `lost: "
                       "true` stops the stream: after COM_OF_LOSS_T OFFBOARD fails safe (Hold, "
                       "then Land).")),
      required(
          key("offboard.setpoints[].time_s", T::Number, "s", 0, 0, kMaxTime, "from this time on")),
      shown(key("offboard.setpoints[].position", T::Vec3, "m", kNone, -kMaxPos, kMaxPos,
                "position setpoint, NED"),
            "not controlled"),
      shown(key("offboard.setpoints[].velocity", T::Vec3, "m/s", kNone, -100, 100,
                "velocity setpoint, NED (feed-forward with a position)"),
            "not controlled"),
      shown(key("offboard.setpoints[].acceleration", T::Vec3, "m/s^2", kNone, -100, 100,
                "acceleration setpoint, NED (feed-forward)"),
            "not controlled"),
      shown(key("offboard.setpoints[].yaw_deg", T::Number, "deg", kNone, -360, 360, "heading"),
            "hold the heading"),
      key("offboard.setpoints[].lost", T::Bool, "", 0, 0, 0, "true: stop the stream from here on"),

      section("mode_changes", T::List, "none", "timed mode requests, below",
              "A ground station's mode switch (PX4 DO_SET_MODE) at `time_s`. A refused request "
              "(e.g. `offboard` without a stream, `mission` without waypoints) is printed with its "
              "reason and the flight goes on in the mode it was in."),
      ranged(required(key("mode_changes[].time_s", T::Number, "s", 0, 0, kMaxTime,
                          "simulated time of the request")),
             "[0, `duration_s`]"),
      [] {
        ScenarioKey k = required(text("mode_changes[].mode", T::Choice, "",
                                      "the mode (PX4's: `hold` is AUTO_LOITER, `mission` "
                                      "AUTO_MISSION, `rtl` AUTO_RTL)"));
        k.choices = "manual|stabilized|altctl|posctl|acro|offboard|mission|hold|rtl|land|takeoff";
        return k;
      }(),

      section("wind", T::Mapping, "no wind", "below"),
      key("wind.steady_mps", T::Vec3, "m/s", 0, -60, 60,
          "mean wind, the direction the air moves (`[5, 0, 0]` blows toward North)"),
      shown(key("wind.turbulence_mps", T::Number, "m/s", 0, 0, 30,
                "Dryden turbulence intensity (standard deviation of each component)"),
            "0 (off)"),
      openBelow(
          key("wind.turbulence_scale_m", T::Number, "m", 50, 0, 10000, "Dryden length scale")),
      section("wind.gusts", T::List, "none", "discrete gusts, below",
              "Each gust is a 1 - cos pulse that adds `peak_mps` at its middle."),
      key("wind.gusts[].start_s", T::Number, "s", 0, 0, kMaxTime, "start of the gust"),
      openBelow(key("wind.gusts[].duration_s", T::Number, "s", 1, 0, kMaxTime, "its length")),
      required(key("wind.gusts[].peak_mps", T::Vec3, "m/s", 0, -60, 60,
                   "wind added at the middle of the gust, NED")),

      section("walls", T::List, "none", "below",
              "Flat walls. A wall is the plane through `point` with unit normal `normal` pointing "
              "into free space; everything behind it is solid. Contact is a spring-damper on the "
              "penetration with Coulomb friction along the surface."),
      required(
          key("walls[].point", T::Vec3, "m", 0, -kMaxPos, kMaxPos, "a point on the wall surface")),
      ranged(required(key("walls[].normal", T::Vec3, "", 0, -1e6, 1e6,
                          "normalized when loaded; walls are vertical")),
             "horizontal (z = 0), not zero, each within +-1e6"),
      ranged(openBelow(key("walls[].stiffness_npm", T::Number, "N/m", 2000, 0, 1e7,
                           "normal force per metre of penetration")),
             "(0, 1e7], and stable at the 1 ms step for the vehicle's mass (the runner names the "
             "limit)"),
      ranged(key("walls[].damping_nspm", T::Number, "N s/m", 100, 0, 1e6,
                 "normal force per m/s of penetration speed"),
             "[0, 1e6], and stable at the 1 ms step for the vehicle's mass (the runner names the "
             "limit)"),
      key("walls[].friction", T::Number, "-", 0.3, 0, 2, "Coulomb friction coefficient"),

      section("external_forces", T::List, "none", "below",
              "A constant force and torque applied at the centre of mass during the window, "
              "in NED axes or in body axes (FRD, turning with the vehicle). A wrench that spins "
              "the vehicle faster than the 1 ms step integrates ends the run as diverged."),
      key("external_forces[].start_s", T::Number, "s", 0, 0, kMaxTime, "start of the window"),
      openBelow(key("external_forces[].duration_s", T::Number, "s", 1, 0, kMaxTime, "its length")),
      key("external_forces[].force_n", T::Vec3, "N", 0, -1e4, 1e4, "force"),
      key("external_forces[].torque_nm", T::Vec3, "N m", 0, -1e3, 1e3, "torque"),
      [] {
        ScenarioKey k = text("external_forces[].frame", T::Choice, "`ned`",
                             "axes of force and torque (`body`: both FRD)");
        k.choices = "ned|body";
        return k;
      }(),

      section("failures", T::List, "none", "below",
              "From `time_s` on the rotor produces `efficiency` times its commanded thrust; 0 is a "
              "dead rotor. The runner rejects a rotor index the airframe does not have."),
      ranged(required(key("failures[].rotor", T::Integer, "", 0, 0, kMaxRotors - 1,
                          "rotor index, 0-based as `CA_ROTORn`")),
             "[0, 11], below the airframe's rotor count"),
      ranged(required(
                 key("failures[].time_s", T::Number, "s", 0, 0, kMaxTime, "when the rotor fails")),
             "[0, `duration_s`]"),
      key("failures[].efficiency", T::Number, "-", 0, 0, 1, "remaining thrust fraction"),
      key("failures[].detected", T::Bool, "", 0, 0, 0,
          "true: a dead rotor (`efficiency` 0) is reported to the controller's failure detector, "
          "which takes it out of the allocation after `FA_FD_DELAY` (a partial loss is never "
          "reported, as an ESC cannot see it); with `FA_FAIL_MODE` 1 the controller then flies "
          "the failure flight (docs/control.md, \"Rotor failures\"). Off by default, so the "
          "paper's scenarios fly as they always did"),

      section("sensor_noise", T::Mapping, "no noise", "below",
              "Standard deviations of white noise added to the state the controller sees (the "
              "truth is logged)."),
      key("sensor_noise.position_m", T::Number, "m", 0, 0, 10, "position"),
      key("sensor_noise.velocity_mps", T::Number, "m/s", 0, 0, 10, "velocity"),
      key("sensor_noise.attitude_deg", T::Number, "deg", 0, 0, 30, "attitude (about each axis)"),
      key("sensor_noise.gyro_dps", T::Number, "deg/s", 0, 0, 100, "body rates"),

      section("variants", T::List, "none",
              "named parameter sets, the same flight flown once per entry, below",
              "Runs that reproduce a figure of the paper fly the same scenario once per variant. "
              "`fullact_sitl` flies the plain scenario (no variant) by default, one variant with "
              "`--variant LABEL`, or every variant with `--variant all`, each into "
              "`DIR/<label>/`. Without variants the scenario is flown once."),
      ranged(required(text("variants[].label", T::String, "", "names the run's output folder")),
             "1 to 64 letters, digits, `_`, `-`; unique"),
      ranged(shown(key("variants[].parameters", T::ParamMap, "", kNone, -kMaxParam, kMaxParam,
                       "applied after the scenario's `parameters`, before `--set`"),
                   "none"),
             "per parameter"),
  };
}

// Numbers as the docs write them: 30, 0.3, 1e7, -10000.
std::string docNumber(double v) {
  if (v != 0.0 && std::fabs(v) >= 1e5) {
    const double e = std::round(std::log10(std::fabs(v)));
    if (std::fabs(v) == std::pow(10.0, e)) {
      return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(e));
    }
  }
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string parentOf(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

// The path under which a container's keys are listed.
std::string itemsOf(const ScenarioKey& k) {
  return k.type == T::List ? std::string(k.path) + "[]" : std::string(k.path);
}

std::string cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    o += c == '|' ? std::string("\\|") : std::string(1, c);
  }
  return o;
}

std::string typeText(const ScenarioKey& k) {
  const std::string unit = k.unit;
  switch (k.type) {
    case T::Mapping: return "mapping";
    case T::List: return "list";
    case T::String: return "string";
    case T::Path: return "path";
    case T::Number:
    case T::Element: return unit.empty() ? "number" : unit;
    case T::Integer: return "integer";
    case T::Bool: return "bool";
    case T::Vec3: return "[x, y, z]" + (unit.empty() ? "" : " " + unit);
    case T::ParamMap: return "mapping NAME: number";
    case T::Waypoint: return "list of 4 or 6 numbers";
    case T::Choice: {
      std::string o;
      std::string c = k.choices;
      size_t start = 0;
      while (start <= c.size()) {
        const size_t bar = std::min(c.find('|', start), c.size());
        o += (o.empty() ? "`" : " | `") + c.substr(start, bar - start) + "`";
        start = bar + 1;
      }
      return o;
    }
  }
  return "";
}

std::string defaultText(const ScenarioKey& k) {
  if (k.default_text[0] != '\0') {
    return k.default_text;
  }
  if (k.required) {
    return "required";
  }
  if (std::isnan(k.def)) {
    return "";
  }
  switch (k.type) {
    case T::Bool: return k.def != 0.0 ? "true" : "false";
    case T::Vec3: {
      const std::string d = docNumber(k.def);
      return "[" + d + ", " + d + ", " + d + "]";
    }
    default: return docNumber(k.def);
  }
}

void renderSection(std::ostringstream& o, const std::string& heading, const char* notes,
                   const std::string& items) {
  o << "\n### " << heading << "\n";
  if (notes[0] != '\0') {
    o << "\n" << notes << "\n";
  }
  const std::vector<const ScenarioKey*> keys = scenarioChildren(items);
  if (!keys.empty()) {
    o << "\n| key | type, unit | default | range | meaning |\n|---|---|---|---|---|\n";
    for (const ScenarioKey* k : keys) {
      o << "| `" << scenarioKeyName(k->path) << "` | " << cell(typeText(*k)) << " | "
        << cell(defaultText(*k)) << " | " << cell(scenarioRangeText(*k)) << " | "
        << cell(k->meaning) << " |\n";
    }
  }
  // The positions of a waypoint list, after the keys that take one.
  for (const ScenarioKey* k : keys) {
    if (k->type != T::Waypoint) {
      continue;
    }
    o << "\nA waypoint list (`" << scenarioKeyName(k->path) << "`, or the point itself):\n\n"
      << "| element | unit | range | meaning |\n|---|---|---|---|\n";
    const std::string prefix = items + "#";
    for (const ScenarioKey& e : scenarioKeys()) {
      if (e.type == T::Element && std::string(e.path).rfind(prefix, 0) == 0) {
        o << "| `" << scenarioKeyName(e.path) << "` | " << e.unit << " | " << scenarioRangeText(e)
          << " | " << e.meaning << " |\n";
      }
    }
  }
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeys() {
  static const std::vector<ScenarioKey> table = buildTable();
  return table;
}

const ScenarioKey* findScenarioKey(const std::string& path) {
  for (const ScenarioKey& k : scenarioKeys()) {
    if (path == k.path) {
      return &k;
    }
  }
  return nullptr;
}

std::string scenarioKeyName(const std::string& path) {
  const size_t cut = path.find_last_of(".#");
  return cut == std::string::npos ? path : path.substr(cut + 1);
}

std::vector<const ScenarioKey*> scenarioChildren(const std::string& parent) {
  std::vector<const ScenarioKey*> out;
  for (const ScenarioKey& k : scenarioKeys()) {
    if (k.type != T::Element && parentOf(k.path) == parent) {
      out.push_back(&k);
    }
  }
  return out;
}

std::string scenarioRangeText(const ScenarioKey& k) {
  if (k.range_text[0] != '\0') {
    return k.range_text;
  }
  switch (k.type) {
    case T::Number:
    case T::Integer:
    case T::Element:
    case T::ParamMap:
      return std::string(k.lo_open ? "(" : "[") + docNumber(k.lo) + ", " + docNumber(k.hi) + "]";
    case T::Vec3: return "each within +-" + docNumber(k.hi);
    default: return "";
  }
}

std::string renderScenarioKeyDocs() {
  std::ostringstream o;
  o << "\n## Keys\n";
  renderSection(o, "Top level", "", "");
  o << "\nBooleans are YAML's `true`/`false` (also `yes`/`no`, `on`/`off`).\n";
  for (const ScenarioKey& k : scenarioKeys()) {
    if (k.type == T::Mapping || k.type == T::List) {
      renderSection(o, std::string("`") + k.path + "`" + (k.type == T::List ? " (list)" : ""),
                    k.notes, itemsOf(k));
    }
  }
  o << "\n";
  return o.str();
}

bool spliceScenarioKeyDocs(const std::string& doc, std::string& out, std::string& why) {
  const size_t begin = doc.find(kScenarioDocsBegin);
  const size_t end = doc.find(kScenarioDocsEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    why = std::string("the markers ") + kScenarioDocsBegin + " and " + kScenarioDocsEnd +
          " must appear in this order";
    return false;
  }
  const size_t content = begin + std::string(kScenarioDocsBegin).size();
  out = doc.substr(0, content) + "\n" + renderScenarioKeyDocs() + doc.substr(end);
  return true;
}

}  // namespace fullact::sitl
