#include "ParameterLayers.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "host_io.hpp"
#include "param_file.hpp"
#include "scenario/ScenarioSchema.hpp"

namespace fullact::sitl {

bool checkParameterName(const std::string& name, bool in_flight, std::string& why) {
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "unknown parameter " + board::echo(name);
    return false;
  }
  if (in_flight && name.rfind("SIH_", 0) == 0) {
    why = name + " describes the simulated vehicle, which is built once at the start: it cannot " +
          "change in flight (set it in `parameters`)";
    return false;
  }
  return true;
}

bool checkParameter(const std::string& name, double value, std::string& why) {
  if (!checkParameterName(name, false, why)) {
    return false;
  }
  ParameterStore scratch;
  const Result r = scratch.setByName(name.c_str(), static_cast<float>(value));
  if (!r) {
    why = r.message;
    return false;
  }
  return true;
}

bool setParameter(ParameterStore& store, const std::string& name, double value, std::string& why) {
  const Result r = store.setByName(name.c_str(), static_cast<float>(value));
  if (!r) {
    why = name + ": " + r.message;
    return false;
  }
  return true;
}

std::string paramValueText(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(value));
  return std::string(buf, r.ptr);
}

bool parseOverride(const std::string& text, std::pair<std::string, double>& out, std::string& why) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    why = "--set " + board::echo(text) + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "--set " + board::echo(text) + ": unknown parameter " + board::echo(name);
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
    why = "--set " + board::echo(text) + ": value is not a number";
    return false;
  }
  std::string refused;
  if (!checkParameter(name, v, refused)) {
    why = "--set " + board::echo(text) + ": " + refused;
    return false;
  }
  out = {name, v};
  return true;
}

bool parseSeed(const std::string& text, uint64_t& out, std::string& why) {
  // The range is the scenario key's, so a seed means the same on the command line and in a file.
  const ScenarioKey* key = findScenarioKey("seed");
  const auto hi = static_cast<uint64_t>(key != nullptr ? key->hi : 0.0);
  const bool digits = !text.empty() && text.size() <= 20 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  uint64_t v = 0;
  for (size_t i = 0; digits && i < text.size() && v <= hi; ++i) {
    v = v * 10 + static_cast<uint64_t>(text[i] - '0');
  }
  if (!digits || v > hi) {
    why = "--seed " + board::echo(text) + ": must be a whole number within " +
          (key != nullptr ? scenarioRangeText(*key) : std::string("range"));
    return false;
  }
  out = v;
  return true;
}

ScenarioLoadOptions scenarioLoadOptions(const std::string& repo_root) {
  ScenarioLoadOptions o;
  o.repo_root = repo_root;
  o.check_parameter_name = checkParameterName;
  o.check_parameter = checkParameter;
  return o;
}

bool layerParameters(const Scenario& sc, const ScenarioVariant* variant,
                     const std::string& default_airframe, const ParameterOverrides& overrides,
                     ParameterStore& store, std::string& airframe, std::string& why) {
  airframe = sc.airframe.empty() ? default_airframe : sc.airframe;
  if (airframe.empty()) {
    why = "no airframe: the scenario names none and no default was given";
    return false;
  }
  const board::ParamFileResult af = board::loadParamFile(store, airframe);
  if (!af.ok) {
    why = "airframe " + af.error;
    return false;
  }
  std::string refused;
  for (const auto& p : sc.parameters) {
    if (!setParameter(store, p.name, p.value, refused)) {
      why = sc.path + ":" + std::to_string(p.line) + ": " + refused;
      return false;
    }
  }
  if (variant != nullptr) {
    for (const auto& p : variant->parameters) {
      if (!setParameter(store, p.name, p.value, refused)) {
        why =
            sc.path + ":" + std::to_string(p.line) + ": variant " + variant->label + ": " + refused;
        return false;
      }
    }
  }
  for (const auto& [name, value] : overrides) {
    if (!setParameter(store, name, value, refused)) {
      why = "--set " + refused;
      return false;
    }
  }
  return true;
}

}  // namespace fullact::sitl
