// fullact_sitl's engine: flies one scenario in lockstep (controller at its loop rates against
// simulated time) and writes the CSV, the ULog and summary.json. A library so the closed-loop tests
// fly the shipped scenarios exactly as the executable does.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "log/Summary.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

struct RunOptions {
  std::string out_dir;  // created if missing; empty: no files written (tests)
  // --set NAME=VALUE, applied after the airframe file, the scenario's parameters and the variant.
  std::vector<std::pair<std::string, double>> overrides;
  std::optional<uint64_t> seed;  // replaces the scenario's seed
  bool realtime{false};          // pace simulated time to the wall clock
  bool progress{false};          // progress lines on stderr for long runs
  std::string default_airframe;  // used when the scenario names none
  // Called with every logged sample (closed-loop tests assert on the time series).
  std::function<void(const LogSample&)> on_sample;
};

struct RunResult {
  bool ok{false};
  std::string error;  // why the run could not start or was aborted
  Summary summary;
  std::string label;  // variant label, "" for the plain scenario
  std::vector<std::string> files;  // what was written
};

// Flies `scenario`, with `variant` (one of scenario.variants, or nullptr) applied after its
// parameters. Never throws; a refused parameter, airframe or setup ends the run before flight.
RunResult runScenario(const Scenario& scenario, const ScenarioVariant* variant,
                      const RunOptions& options);

// Parses "NAME=VALUE" as given to --set; false with `why` when malformed or NAME is unknown.
bool parseOverride(const std::string& text, std::pair<std::string, double>& out, std::string& why);

// The loader hook that checks scenario parameter names and ranges against the parameter table.
ScenarioLoadOptions scenarioLoadOptions(const std::string& repo_root);

}  // namespace fullact::sitl
