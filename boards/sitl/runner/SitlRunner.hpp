// fullact_sitl's engine: flies one scenario in lockstep (controller at its loop rates against
// simulated time) and writes the CSV, the ULog and summary.json. A library so the closed-loop tests
// fly the shipped scenarios exactly as the executable does.
//
// The rooms it is built from, each usable by another front end: ParameterLayers (where parameter
// values come from), SitlVehicle (parameters, plant and controller of one flight), Sequencer (the
// scenario's waypoints and timed events), ModeInputs (mission, sticks, offboard stream, mode
// requests), SampleBuilder (one log tick), RunWriter (the files).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ParameterLayers.hpp"
#include "RunWriter.hpp"
#include "Sequencer.hpp"
#include "SitlVehicle.hpp"
#include "log/Summary.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

struct RunOptions : SetupOptions {
  std::string out_dir;   // created if missing; empty: no files written (tests)
  bool realtime{false};  // pace simulated time to the wall clock
  bool progress{false};  // progress lines on stderr for long runs
  // Called with every logged sample (closed-loop tests assert on the time series).
  std::function<void(const LogSample&)> on_sample;
};

struct RunResult {
  bool ok{false};
  std::string error;  // why the run could not start or was aborted
  Summary summary;
  std::string label;               // variant label, "" for the plain scenario
  std::vector<std::string> files;  // what was written
  std::vector<std::string> notes;  // refused mode requests, with their time and reason
};

// Carries out what one Sequencer update asked, at time `t` [s]: the due parameter changes (set
// and logged), the activated waypoint's setpoint, the reached waypoint (summary and log), the
// landing. false with `why` (a refused change names `scenario_path` and its line).
[[nodiscard]] bool applySequencerStep(const SequencerStep& step, const Sequencer& sequencer,
                                      const std::string& scenario_path, double t,
                                      SitlVehicle& vehicle, RunWriter& writer, Summary& summary,
                                      std::string& why);

// Flies `scenario` for its duration_s, with `variant` (one of scenario.variants, or nullptr)
// applied after its parameters. A refused parameter, airframe or setup ends the run before flight.
RunResult runScenario(const Scenario& scenario, const ScenarioVariant* variant,
                      const RunOptions& options);

}  // namespace fullact::sitl
