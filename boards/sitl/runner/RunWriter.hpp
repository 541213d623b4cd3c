// What one SITL run reports: flight.csv and flight.ulg (boards/sitl/log) as the flight goes, then
// summary.json, and its warnings (to a sink, e.g. stderr, and into the ULog). Without an output
// directory no file is written and every call succeeds, so the closed-loop tests fly exactly the
// code path of fullact_sitl.
//
// The folder holds one run's files or none of them: open() removes an earlier run's files, the logs
// are written under temporary names with every write checked, and finish() renames them and then
// writes summary.json with "complete": true, last. A run that cannot finish (a write failed, a
// step was refused) calls fail(): the logs' temporary files go and summary.json says
// "complete": false with the error. Every front end ends a run through finish() or fail(),
// including one stopped by a signal: its handler only sets a flag (StopSignal.hpp) that the front
// end's loop polls before calling finish().
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fullact/parameters/Parameters.hpp"
#include "log/FlightLog.hpp"
#include "log/Summary.hpp"

namespace fullact::sitl {

// What the files say the run was.
struct RunInfo {
  std::string scenario;  // scenario name
  std::string variant;   // variant label, "" for the plain scenario
  std::string airframe;  // path of the airframe file (the logs name its file name)
  uint64_t seed{0};
};

class RunWriter {
 public:
  // Creates `out_dir`, removes the files of an earlier run in it and opens the logs, with the ULog
  // info messages and every parameter of `store` as the initial set. An empty `out_dir`: no files.
  [[nodiscard]] bool open(const std::string& out_dir, const RunInfo& info,
                          const ParameterStore& store, std::string& why);
  // Where warnings go besides the ULog (fullact_sitl: stderr); none by default.
  void setWarningSink(std::function<void(const std::string&)> sink) { sink_ = std::move(sink); }

  // A parameter change took effect: `value` (the one in force) as a ULog parameter message and a
  // logged "NAME -> value".
  [[nodiscard]] bool parameterChanged(const std::string& name, double value, uint64_t time_us,
                                      std::string& why);
  [[nodiscard]] bool waypointReached(size_t index, uint64_t time_us, std::string& why);
  // A logged string at `level`; a Warning also goes to the warning sink (how a run ended is its
  // front end's to report).
  [[nodiscard]] bool event(UlogLevel level, uint64_t time_us, const std::string& text,
                           std::string& why);
  [[nodiscard]] bool write(const LogSample& sample, std::string& why);

  // The clean finish: closes and renames the logs, then writes summary.json (`summary`, the run's
  // identity, the strategy parameters of `store` and "complete": true).
  [[nodiscard]] bool finish(const Summary& summary, const ParameterStore& store, std::string& why);
  // The run could not finish: removes the logs and writes summary.json with "complete": false and
  // `error`, if it can.
  void fail(const Summary& summary, const ParameterStore& store, const std::string& error);

  bool writing() const { return writing_; }
  const std::vector<std::string>& files() const { return files_; }  // written (complete) so far

 private:
  nlohmann::ordered_json identity(const ParameterStore& store) const;

  FlightLog log_;
  RunInfo info_;
  std::string out_dir_;
  bool writing_{false};
  std::vector<std::string> files_;
  std::function<void(const std::string&)> sink_;
};

}  // namespace fullact::sitl
