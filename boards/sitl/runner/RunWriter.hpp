// The files of one SITL run: flight.csv and flight.ulg (boards/sitl/log) as the flight goes, then
// summary.json. Without an output directory nothing is written and every call succeeds, so the
// closed-loop tests fly exactly the code path of fullact_sitl.
#pragma once

#include <cstdint>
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
  // Creates `out_dir` and the logs, with the ULog info messages and every parameter of `store` as
  // the initial set. An empty `out_dir`: no files.
  [[nodiscard]] bool open(const std::string& out_dir, const RunInfo& info,
                          const ParameterStore& store, std::string& why);
  // A parameter changed in flight: its new value from `store` and a logged message with the value
  // the scenario asked for.
  [[nodiscard]] bool parameterChanged(const ParameterStore& store, const std::string& name,
                                      double requested, uint64_t time_us, std::string& why);
  [[nodiscard]] bool waypointReached(size_t index, uint64_t time_us, std::string& why);
  [[nodiscard]] bool write(const LogSample& sample, std::string& why);
  // Closes the logs and writes summary.json: `summary` followed by the run's identity and the
  // strategy parameters of `store`.
  [[nodiscard]] bool finish(const Summary& summary, const ParameterStore& store, std::string& why);

  bool writing() const { return writing_; }
  const std::vector<std::string>& files() const { return files_; }  // written so far

 private:
  FlightLog log_;
  RunInfo info_;
  std::string out_dir_;
  bool writing_{false};
  std::vector<std::string> files_;
};

}  // namespace fullact::sitl
