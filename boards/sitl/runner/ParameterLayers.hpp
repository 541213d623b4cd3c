// The parameters of a SITL flight and where they come from. Layers, later ones win: the airframe
// file, the scenario's `parameters`, the selected variant, then each --set NAME=VALUE. Also the
// parameter-table checks the scenario loader and the command line use, so a name or value the
// flight would refuse is refused when the file or the option is read.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fullact/parameters/Parameters.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

// --set NAME=VALUE pairs in command-line order.
using ParameterOverrides = std::vector<std::pair<std::string, double>>;

// Whether `name` is in FullAct's parameter table and, when `in_flight`, may change during a flight
// (not SIH_*: the plant is built once); false with the reason.
[[nodiscard]] bool checkParameterName(const std::string& name, bool in_flight, std::string& why);

// Whether `name` is in FullAct's parameter table and the table accepts `value` for it (range,
// whole number for INT32); false with the reason.
[[nodiscard]] bool checkParameter(const std::string& name, double value, std::string& why);

// Parses a seed as --seed gives it: decimal digits only, within the scenario key's range
// [0, 2^53]; false with the reason.
[[nodiscard]] bool parseSeed(const std::string& text, uint64_t& out, std::string& why);

// Sets one parameter by name; false with "NAME: reason", the store unchanged.
[[nodiscard]] bool setParameter(ParameterStore& store, const std::string& name, double value,
                                std::string& why);

// A parameter value as messages write it: the shortest text of the float the store holds.
std::string paramValueText(double value);

// Parses "NAME=VALUE" as given to --set; false with `why` when malformed, NAME is unknown or the
// value is refused.
[[nodiscard]] bool parseOverride(const std::string& text, std::pair<std::string, double>& out,
                                 std::string& why);

// The loader options that check scenario parameter names and values with checkParameter; relative
// airframe paths are also looked up from `repo_root`.
ScenarioLoadOptions scenarioLoadOptions(const std::string& repo_root);

// Fills `store` with the layers of `scenario` (the airframe file it names, else
// `default_airframe`), `variant` (nullptr: none) and `overrides`; `airframe` is set to the file
// used. false with `why` naming the file and line (or the --set) of the first refused value.
[[nodiscard]] bool layerParameters(const Scenario& scenario, const ScenarioVariant* variant,
                                   const std::string& default_airframe,
                                   const ParameterOverrides& overrides, ParameterStore& store,
                                   std::string& airframe, std::string& why);

}  // namespace fullact::sitl
