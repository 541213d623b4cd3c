// The scenario schema table (boards/sitl/scenario/ScenarioSchema): well formed, its defaults are
// the structs' defaults, the loader's range checks are the table's (every bound of every key
// tried), and docs/scenarios.md holds the reference generated from it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "scenario/Scenario.hpp"
#include "scenario/ScenarioSchema.hpp"

using namespace fullact::sitl;
using T = ScenarioKeyType;

namespace {

std::string parentOf(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

bool endsWithItems(const std::string& s) { return s.size() > 2 && s.substr(s.size() - 2) == "[]"; }

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// A wall's normal must also be horizontal (walls are vertical; its range text says so).
bool horizontal(const std::string& path) { return path == "walls[].normal"; }

std::string vec3(const std::string& path, const std::string& v) {
  return "[" + v + ", " + v + ", " + (horizontal(path) ? "0" : v) + "]";
}

// A value inside the key's range, for the required keys of the documents built below.
std::string validValue(const ScenarioKey& k) {
  const std::string v = number(k.lo_open ? k.hi : k.lo);
  switch (k.type) {
    case T::Number:
    case T::Integer: return v;
    case T::Vec3: return vec3(k.path, number(k.hi));
    case T::String: return "FA_ATT_MODE";  // a parameter name and a label
    case T::Waypoint: return "[0, 0, 0, 0]";
    case T::List: return "[]";
    case T::Bool: return "false";
    case T::Choice: {
      const std::string c = k.choices;
      return c.substr(0, c.find('|'));
    }
    default: return "{}";
  }
}

// A whole scenario (YAML flow text) that holds `text` at `path` and whatever else is required on
// the way up; list items ("[]") become one-item lists. Long enough for any timed event.
std::string documentWith(const std::string& path, const std::string& text) {
  const std::string parent = parentOf(path);
  const std::string name = scenarioKeyName(path);
  std::string body = "{";
  for (const ScenarioKey* k : scenarioChildren(parent)) {
    if (k->required && scenarioKeyName(k->path) != name) {
      body += scenarioKeyName(k->path) + ": " + validValue(*k) + ", ";
    }
  }
  if (parent.empty() && name != "duration_s") {
    body += "duration_s: 36000, ";
  }
  body += name + ": " + text + "}";
  if (parent.empty()) {
    return body;
  }
  if (endsWithItems(parent)) {
    return documentWith(parent.substr(0, parent.size() - 2), "[" + body + "]");
  }
  return documentWith(parent, body);
}

// The same for an element of a waypoint list: every element in range, `element` set to `v`.
std::string documentWithElement(const std::string& element, double v) {
  std::string list = "[";
  const char* names[] = {"x, y, z", "x, y, z", "x, y, z", "yaw_deg", "roll_deg", "pitch_deg"};
  for (size_t i = 0; i < 6; ++i) {
    list += std::string(i ? ", " : "") + (element == names[i] ? number(v) : "0");
  }
  return documentWith("waypoints.points", "[" + list + "]]");
}

std::string concrete(std::string path) {
  for (size_t at = path.find("[]"); at != std::string::npos; at = path.find("[]", at)) {
    path.replace(at, 2, "[0]");
  }
  return path;
}

struct Parsed {
  bool ok;
  std::string error;
};

Parsed parse(const std::string& text) {
  ScenarioLoadOptions o;
  o.require_airframe = false;
  Scenario sc;
  Parsed p;
  p.ok = parseScenario(text, "t.yaml", "/nonexistent", sc, p.error, o);
  return p;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(ScenarioSchema, EveryEntryIsWellFormed) {
  std::map<std::string, int> seen;
  for (const ScenarioKey& k : scenarioKeys()) {
    SCOPED_TRACE(k.path);
    EXPECT_EQ(++seen[k.path], 1) << "listed twice";
    EXPECT_NE(k.meaning[0], '\0');
    EXPECT_EQ(findScenarioKey(k.path), &k);
    const std::string path = k.path;
    if (k.type == T::Element) {
      const std::string owner = path.substr(0, path.find('#'));
      bool holds_waypoint = false;
      for (const ScenarioKey* c : scenarioChildren(owner)) {
        holds_waypoint = holds_waypoint || c->type == T::Waypoint;
      }
      EXPECT_TRUE(holds_waypoint) << "an element belongs to a list holding a waypoint";
    } else {
      // The parent comes first and is a mapping, or the items of a list.
      const std::string parent = parentOf(path);
      if (!parent.empty()) {
        const std::string owner =
            endsWithItems(parent) ? parent.substr(0, parent.size() - 2) : parent;
        const ScenarioKey* p = findScenarioKey(owner);
        ASSERT_NE(p, nullptr) << "no parent " << owner;
        EXPECT_LT(p, &k) << "parent after its key";
        EXPECT_EQ(p->type, endsWithItems(parent) ? T::List : T::Mapping);
      }
    }
    const bool ranged = k.type == T::Number || k.type == T::Integer || k.type == T::Vec3 ||
                        k.type == T::Element || k.type == T::ParamMap;
    if (ranged) {
      EXPECT_LT(k.lo, k.hi);
      EXPECT_FALSE(scenarioRangeText(k).empty());
    }
    if (!std::isnan(k.def)) {
      EXPECT_FALSE(k.required);
      EXPECT_TRUE(k.lo_open ? k.def > k.lo : k.def >= k.lo) << "default below the range";
      EXPECT_LE(k.def, k.hi) << "default above the range";
    }
    if (k.type == T::Choice) {
      EXPECT_NE(std::string(k.choices).find('|'), std::string::npos);
    }
    if (k.type == T::Mapping || k.type == T::List) {
      EXPECT_TRUE(std::isnan(k.def));
    }
  }
  EXPECT_EQ(findScenarioKey("walls[].nope"), nullptr);
}

// The structs' member defaults (what code that builds a Scenario gets) and the table's (what a file
// that leaves a key out gets) are the same numbers.
TEST(ScenarioSchema, DefaultsAreTheStructDefaults) {
  const Scenario sc;
  const ScenarioWaypoint wp;
  const ScenarioGust gust;
  const ScenarioWall wall;
  const ScenarioForce force;
  const ScenarioRotorFailure failure;
  const ScenarioSticks sticks;
  const ScenarioOffboard offboard;
  const std::map<std::string, double> structs = {
      {"duration_s", sc.duration_s},
      {"seed", static_cast<double>(sc.seed)},
      {"log_rate_hz", sc.log_rate_hz},
      {"initial.position", sc.initial_position[0]},
      {"initial.velocity", sc.initial_velocity[0]},
      {"initial.yaw_deg", sc.initial_yaw_deg},
      {"initial.in_air", sc.initial_in_air ? 1.0 : 0.0},
      {"takeoff_alt_m", sc.takeoff_alt_m},
      {"land_at_end", sc.land_at_end ? 1.0 : 0.0},
      {"mission", sc.mission ? 1.0 : 0.0},
      {"sticks[].roll", sticks.roll},
      {"sticks[].pitch", sticks.pitch},
      {"sticks[].yaw", sticks.yaw},
      {"sticks[].throttle", sticks.throttle},
      {"sticks[].lost", sticks.lost ? 1.0 : 0.0},
      {"offboard.rate_hz", sc.offboard_rate_hz},
      {"offboard.setpoints[].lost", offboard.lost ? 1.0 : 0.0},
      {"waypoints.acceptance_m", wp.acceptance_m},
      {"waypoints.hold_s", wp.hold_s},
      {"waypoints.timeout_s", wp.timeout_s},
      {"wind.steady_mps", sc.wind.steady_mps[0]},
      {"wind.turbulence_mps", sc.wind.turbulence_mps},
      {"wind.turbulence_scale_m", sc.wind.turbulence_scale_m},
      {"wind.gusts[].start_s", gust.start_s},
      {"wind.gusts[].duration_s", gust.duration_s},
      {"walls[].stiffness_npm", wall.stiffness_npm},
      {"walls[].damping_nspm", wall.damping_nspm},
      {"walls[].friction", wall.friction},
      {"external_forces[].start_s", force.start_s},
      {"external_forces[].duration_s", force.duration_s},
      {"external_forces[].force_n", force.force_n[0]},
      {"external_forces[].torque_nm", force.torque_nm[0]},
      {"failures[].efficiency", failure.efficiency},
      {"failures[].detected", failure.detected ? 1.0 : 0.0},
      {"sensor_noise.position_m", sc.sensor_noise.position_m},
      {"sensor_noise.velocity_mps", sc.sensor_noise.velocity_mps},
      {"sensor_noise.attitude_deg", sc.sensor_noise.attitude_deg},
      {"sensor_noise.gyro_dps", sc.sensor_noise.gyro_dps},
  };
  size_t with_default = 0;
  for (const ScenarioKey& k : scenarioKeys()) {
    if (std::isnan(k.def)) {
      continue;
    }
    ++with_default;
    const auto it = structs.find(k.path);
    ASSERT_NE(it, structs.end()) << k.path << " has a default: compare it with its struct here";
    EXPECT_EQ(k.def, it->second) << k.path;
  }
  EXPECT_EQ(with_default, structs.size());
  // Vectors default to zero in every component.
  EXPECT_EQ(sc.initial_position, (ScenarioVec3{0, 0, 0}));
  EXPECT_EQ(force.torque_nm, (ScenarioVec3{0, 0, 0}));
  EXPECT_FALSE(force.body_frame);  // frame: ned
}

// Every bound of every ranged key, tried through the loader: the bound itself is accepted (or, for
// an open one, refused), a value beyond it refused with the key's path and line.
TEST(ScenarioSchema, TheLoaderChecksTheTableRanges) {
  size_t tried = 0;
  for (const ScenarioKey& k : scenarioKeys()) {
    const bool ranged = k.type == T::Number || k.type == T::Integer || k.type == T::Vec3 ||
                        k.type == T::Element || k.type == T::ParamMap;
    if (!ranged) {
      continue;
    }
    SCOPED_TRACE(k.path);
    const std::string path = k.path;
    auto doc = [&](double v) {
      if (k.type == T::Element) {
        return documentWithElement(path.substr(path.find('#') + 1), v);
      }
      const std::string value = number(v);
      if (k.type == T::Vec3) {
        return documentWith(path, vec3(path, value));
      }
      if (k.type == T::ParamMap) {
        return documentWith(path, "{FA_ATT_MODE: " + value + "}");
      }
      return documentWith(path, value);
    };
    const double step = std::max(1.0, 1e-6 * std::fabs(k.hi));
    const Parsed at_hi = parse(doc(k.hi));
    EXPECT_TRUE(at_hi.ok) << doc(k.hi) << " -> " << at_hi.error;
    const Parsed above = parse(doc(k.hi + step));
    EXPECT_FALSE(above.ok) << doc(k.hi + step);
    EXPECT_NE(above.error.find("out of range"), std::string::npos) << above.error;
    const std::string where = k.type == T::Element ? "waypoints.points[0][" : concrete(path);
    EXPECT_NE(above.error.find(where), std::string::npos) << above.error;
    EXPECT_EQ(above.error.rfind("t.yaml:1: ", 0), 0u) << above.error;
    const Parsed at_lo = parse(doc(k.lo));
    EXPECT_EQ(at_lo.ok, !k.lo_open) << doc(k.lo) << " -> " << at_lo.error;
    EXPECT_FALSE(parse(doc(k.lo - step)).ok) << doc(k.lo - step);
    ++tried;
  }
  EXPECT_GT(tried, 40u);
}

TEST(ScenarioSchema, UnknownAndMissingKeysComeFromTheTable) {
  for (const ScenarioKey& k : scenarioKeys()) {
    if (k.type != T::Mapping && k.type != T::List) {
      continue;
    }
    SCOPED_TRACE(k.path);
    const std::string items = std::string(k.path) + (k.type == T::List ? "[]" : "");
    // A key not in the table is refused with the list of those that are.
    const Parsed typo = parse(documentWith(items + ".no_such_key", "1"));
    EXPECT_FALSE(typo.ok);
    EXPECT_NE(typo.error.find(concrete(items + ".no_such_key") + ": unknown key (allowed here: "),
              std::string::npos)
        << typo.error;
    for (const ScenarioKey* c : scenarioChildren(items)) {
      EXPECT_NE(typo.error.find(scenarioKeyName(c->path)), std::string::npos) << c->path;
    }
  }
  // Each required key, left out, is named missing.
  for (const ScenarioKey& k : scenarioKeys()) {
    const std::string path = k.path;
    if (!k.required || parentOf(path).empty()) {
      continue;
    }
    SCOPED_TRACE(path);
    const std::string parent = parentOf(path);
    std::string body = "{";
    for (const ScenarioKey* c : scenarioChildren(parent)) {
      if (c->required && c != &k) {
        body += scenarioKeyName(c->path) + ": " + validValue(*c) + ", ";
      }
    }
    body += "}";
    const std::string owner = endsWithItems(parent) ? parent.substr(0, parent.size() - 2) : parent;
    const Parsed p = parse(documentWith(owner, endsWithItems(parent) ? "[" + body + "]" : body));
    EXPECT_FALSE(p.ok);
    EXPECT_NE(p.error.find(concrete(path) + ": missing"), std::string::npos) << p.error;
  }
}

// docs/scenarios.md's key reference is the table's. FULLACT_UPDATE_DOCS=1 rewrites it instead of
// failing (as the parameter reference's test).
TEST(ScenarioSchema, CommittedDocsAreUpToDate) {
  const std::string path = std::string(FULLACT_SOURCE_DIR) + "/docs/scenarios.md";
  const std::string doc = readFile(path);
  std::string expected, why;
  ASSERT_TRUE(spliceScenarioKeyDocs(doc, expected, why)) << why;
  const char* update = std::getenv("FULLACT_UPDATE_DOCS");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << expected;
    ASSERT_TRUE(static_cast<bool>(out)) << "cannot write " << path;
  }
  EXPECT_TRUE(readFile(path) == expected)
      << path << " is stale: regenerate with `make docs` (or fullact_scenario_docs "
      << "docs/scenarios.md), or run this test with FULLACT_UPDATE_DOCS=1";
  // Every key appears in it; text outside the markers is kept.
  for (const ScenarioKey& k : scenarioKeys()) {
    EXPECT_NE(expected.find("`" + scenarioKeyName(k.path) + "`"), std::string::npos) << k.path;
  }
  EXPECT_NE(expected.find("## Shipped scenarios"), std::string::npos);
  EXPECT_FALSE(spliceScenarioKeyDocs("no markers here", expected, why));
  EXPECT_NE(why.find("markers"), std::string::npos);
}
