// fullact_sitl's engine: flies one scenario in lockstep (controller at its loop rates against
// simulated time) and writes the CSV, the ULog and summary.json. A library so the closed-loop tests
// fly the shipped scenarios exactly as the executable does.
//
// A flight ends at its duration, or earlier: at a crash (an impact the vehicle does not survive),
// at a divergence (the first state that is not finite: nothing after it is logged) or when the
// stop flag is set (a signal). Each of these still finishes the files; the summary's `outcome`
// says which, and only a flight flown to its end counts as ok.
//
// The rooms it is built from, each usable by another front end: ParameterLayers (where parameter
// values come from), SitlVehicle (parameters, plant and controller of one flight), Sequencer (the
// scenario's waypoints and timed events), ModeInputs (mission, sticks, offboard stream, mode
// requests), SampleBuilder (one log tick), RunWriter (the files).
#pragma once

#include <atomic>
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
  std::string record;    // replay file of the controller's inputs (ReplayRecorder); empty: none
  bool realtime{false};  // pace simulated time to the wall clock
  bool progress{false};  // progress lines on stderr for long runs
  // Called with every logged sample (closed-loop tests assert on the time series).
  std::function<void(const LogSample&)> on_sample;
  // Called with every warning (a refused or deferred parameter change, a crash); fullact_sitl
  // prints them on stderr. They are in the ULog and summary.json too.
  std::function<void(const std::string&)> on_warning;
  // When set and true, the flight stops at the next step and the files are finished (outcome
  // "interrupted"); installStopSignals() gives the flag SIGINT and SIGTERM set.
  const std::atomic<bool>* stop{nullptr};
};

struct RunResult {
  bool ok{false};     // flown to the end of its duration and every file written
  std::string error;  // why not: refused at setup, a write failed, crashed, diverged, interrupted
  bool files_complete{false};  // the files (if any were asked for) are complete: summary.json
                               // says "complete": true
  Summary summary;
  std::string label;               // variant label, "" for the plain scenario
  std::vector<std::string> files;  // what was written
  std::vector<std::string> notes;  // refused mode requests, with their time and reason
};

// Carries out what one Sequencer update asked, at time `t` [s]: the due parameter changes, the
// activated waypoint's setpoint, the reached waypoint (summary and log), the landing. A change is
// made only when the controller would accept the whole set with it (checkParameters): refused, it
// is not made and a warning names it; a geometry change while armed waits for the next disarm
// (deferred, a warning); either way the ULog gets the value in force and the summary a record.
// false with `why` when the step cannot be carried out (a value the parameter table refuses names
// `scenario_path` and its line).
[[nodiscard]] bool applySequencerStep(const SequencerStep& step, const Sequencer& sequencer,
                                      const std::string& scenario_path, double t,
                                      SitlVehicle& vehicle, RunWriter& writer, Summary& summary,
                                      std::string& why);

// Reports the deferred geometry changes of `vehicle` once the controller applied them (its
// kFcGeometryPending flag cleared in `out`): logged as changed, or as refused with the
// controller's message.
[[nodiscard]] bool reportDeferredChanges(const FlightControllerOutput& out, double t,
                                         SitlVehicle& vehicle, RunWriter& writer, Summary& summary,
                                         std::string& why);

// Flies `scenario` for its duration_s, with `variant` (one of scenario.variants, or nullptr)
// applied after its parameters. A refused parameter, airframe or setup ends the run before flight.
RunResult runScenario(const Scenario& scenario, const ScenarioVariant* variant,
                      const RunOptions& options);

}  // namespace fullact::sitl
