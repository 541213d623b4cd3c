// Every key a scenario file may hold, in one table: type, unit, default, range and meaning. The
// loader (Scenario.cpp) takes its allowed keys, required keys, defaults and range checks from it,
// and docs/scenarios.md's key reference is generated from it (fullact_scenario_docs; a test fails
// when the committed file differs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fullact::sitl {

enum class ScenarioKeyType : uint8_t {
  Mapping,  // keys below it: "<path>.<key>"
  List,     // of mappings: item keys "<path>[].<key>"
  String,
  Path,     // a file name
  Number,   // finite, within [lo, hi] ((lo, hi] when lo_open)
  Integer,  // whole number within [lo, hi]
  Bool,
  Vec3,      // [x, y, z], each component within [lo, hi]
  Choice,    // one of the '|'-separated words of `choices`
  ParamMap,  // NAME: number, each number within [lo, hi]
  Waypoint,  // [x, y, z, yaw_deg] or [x, y, z, yaw_deg, roll_deg, pitch_deg]: the Element rows
  Element,   // a position in a Waypoint list: path "<waypoint path>#<name>"
};

struct ScenarioKey {
  const char* path;  // "walls[].stiffness_npm": list items are "[]"
  ScenarioKeyType type;
  const char* unit;  // "" for none
  bool required;
  double def;                // default of Number, Integer, Bool (0/1), Vec3 (each); NaN: none
  const char* default_text;  // shown instead of `def` ("" for `def`)
  double lo;
  double hi;
  bool lo_open;
  const char* range_text;  // shown instead of the computed range ("" for the computed one)
  const char* choices;     // Choice: "ned|body"
  const char* meaning;
  const char* notes;  // Mapping / List: prose under the section heading
};

// The table, parents before their keys, in the order of docs/scenarios.md.
const std::vector<ScenarioKey>& scenarioKeys();

// The entry of `path`, nullptr when there is none.
const ScenarioKey* findScenarioKey(const std::string& path);

// The key as the file writes it: the last part of the path ("stiffness_npm", "x, y, z").
std::string scenarioKeyName(const std::string& path);

// The keys directly under a Mapping, a List's items ("walls[]") or the top level (""), in table
// order.
std::vector<const ScenarioKey*> scenarioChildren(const std::string& parent);

// The range of a Number, Integer, Vec3 or ParamMap key as the docs and error messages write it,
// e.g. "(0, 36000]".
std::string scenarioRangeText(const ScenarioKey& key);

// docs/scenarios.md's key reference (Markdown), between the markers below.
std::string renderScenarioKeyDocs();
constexpr const char* kScenarioDocsBegin =
    "<!-- keys: generated from boards/sitl/scenario/ScenarioSchema.cpp by fullact_scenario_docs; "
    "do not edit by hand -->";
constexpr const char* kScenarioDocsEnd = "<!-- end of generated keys -->";

// `doc` with the text between the markers replaced by renderScenarioKeyDocs(); false with `why`
// when the markers are missing or out of order.
[[nodiscard]] bool spliceScenarioKeyDocs(const std::string& doc, std::string& out,
                                         std::string& why);

}  // namespace fullact::sitl
