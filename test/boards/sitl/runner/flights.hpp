// What the closed-loop runner tests share: scenarios from text or from the shipped folder, a
// variant by label, and a flight through the runner with every logged sample kept.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "SitlRunner.hpp"

namespace fullact::sitl::test {

using Overrides = std::vector<std::pair<std::string, double>>;

// A scenario written inline; airframe paths are relative to the shipped scenarios' folder.
inline Scenario inlineScenario(const std::string& yaml) {
  Scenario sc;
  std::string error;
  const std::string dir = std::string(FULLACT_SOURCE_DIR) + "/boards/sitl/scenarios";
  EXPECT_TRUE(
      parseScenario(yaml, "inline.yaml", dir, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR)))
      << error;
  return sc;
}

inline Scenario shippedScenario(const std::string& name) {
  Scenario sc;
  std::string error;
  const std::string path =
      std::string(FULLACT_SOURCE_DIR) + "/boards/sitl/scenarios/" + name + ".yaml";
  EXPECT_TRUE(loadScenario(path, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR))) << error;
  return sc;
}

inline const ScenarioVariant* variantOf(const Scenario& sc, const std::string& label) {
  for (const auto& v : sc.variants) {
    if (v.label == label) {
      return &v;
    }
  }
  ADD_FAILURE() << "no variant " << label;
  return nullptr;
}

struct Flight {
  RunResult result;
  std::vector<LogSample> samples;
};

// Flies without writing files; the run must finish and every logged value be finite.
inline Flight fly(const Scenario& sc, const ScenarioVariant* v, Overrides overrides = {}) {
  Flight f;
  RunOptions opt;
  opt.overrides = std::move(overrides);
  opt.on_sample = [&f](const LogSample& s) { f.samples.push_back(s); };
  f.result = runScenario(sc, v, opt);
  EXPECT_TRUE(f.result.ok) << f.result.error;
  EXPECT_FALSE(f.result.summary.anyNonfinite());
  return f;
}
inline Flight fly(const Scenario& sc, Overrides overrides = {}) {
  return fly(sc, nullptr, std::move(overrides));
}

}  // namespace fullact::sitl::test
