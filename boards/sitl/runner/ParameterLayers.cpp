#include "ParameterLayers.hpp"

#include <cmath>
#include <cstdlib>

#include "param_file.hpp"

namespace fullact::sitl {

bool checkParameter(const std::string& name, double value, std::string& why) {
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "unknown parameter " + name;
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

bool parseOverride(const std::string& text, std::pair<std::string, double>& out, std::string& why) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    why = "--set " + text + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "--set " + text + ": unknown parameter " + name;
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
    why = "--set " + text + ": value is not a number";
    return false;
  }
  std::string refused;
  if (!checkParameter(name, v, refused)) {
    why = "--set " + text + ": " + refused;
    return false;
  }
  out = {name, v};
  return true;
}

ScenarioLoadOptions scenarioLoadOptions(const std::string& repo_root) {
  ScenarioLoadOptions o;
  o.repo_root = repo_root;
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
