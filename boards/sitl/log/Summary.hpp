// Summary of one SITL run, written as summary.json (keys in docs/logs.md).
//
// Angles are those of the simulated vehicle (LogSample::q), not of the setpoint; angles, errors,
// lateral thrust and saturation are counted over the samples with `flying` set (takeoff to the
// end). any_nonfinite, final_pos and sim_time_s cover every sample.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>  // the whole of json.hpp only where JSON is built or read
#include <optional>
#include <string>
#include <vector>

#include "log/LogSample.hpp"

namespace fullact::sitl {

// How a run ended: flown to the end of its duration, or stopped early by a crash (an impact the
// vehicle does not survive), a divergence (the simulated state stopped being finite) or a request
// to stop (a signal).
enum class RunOutcome : uint8_t { Flown, Crashed, Diverged, Interrupted };
const char* toString(RunOutcome outcome);  // "flown", "crashed", "diverged", "interrupted"

// A parameter change the scenario asked for, and what became of it: "applied", "refused" (the
// controller would refuse the set: not made) or "deferred" (geometry, applied at the next disarm).
struct ParameterChangeRecord {
  double time_s{0};
  std::string name;
  double requested{0};
  double in_force{0};  // the value the controller uses after the change
  std::string result;
  std::string reason;  // why refused or deferred, "" when applied
};

class Summary {
 public:
  // Number of waypoints of the scenario: waypoint_reached_s has that many entries (null = not
  // reached).
  void setWaypointCount(size_t n);
  // The runner's event: waypoint `index` accepted at simulated time `t_s` (first report counts).
  // Returns false when the index is out of range.
  [[nodiscard]] bool waypointReached(size_t index, double t_s);
  void add(const LogSample& s);
  void setWallTime(double wall_time_s) { wall_time_s_ = wall_time_s; }
  // The run ended early at simulated time `t_s`, for `reason` (the first call counts).
  void setOutcome(RunOutcome outcome, double t_s, const std::string& reason);
  void addParameterChange(const ParameterChangeRecord& record) { changes_.push_back(record); }

  // Keys in a fixed order; NaN values (nothing flown) appear as null. `extra` keys are appended
  // after the standard ones (e.g. scenario name, seed, strategy).
  nlohmann::ordered_json toJson() const;
  nlohmann::ordered_json toJson(const nlohmann::ordered_json& extra) const;
  [[nodiscard]] bool writeFile(const std::string& path, std::string& error) const;
  [[nodiscard]] bool writeFile(const std::string& path, std::string& error,
                               const nlohmann::ordered_json& extra) const;

  // Accessors for tests and the runner's pass/fail checks.
  double maxTiltDeg() const { return max_tilt_deg_; }
  double maxAbsRollDeg() const { return max_roll_deg_; }
  double maxAbsPitchDeg() const { return max_pitch_deg_; }
  double rmsPosErr() const;
  double saturationFraction() const;
  // Fractions of the flying samples with the feasibility guard / the bounded push active (0 when
  // nothing flew), and the guard's largest deviation.
  double guardFraction() const { return fraction(guarded_); }
  double guardMaxDeviationDeg() const { return max_guard_deviation_deg_; }
  double pushLimitedFraction() const { return fraction(push_limited_); }
  double maxLateralThrust() const { return max_lat_; }
  bool anyNonfinite() const { return any_nonfinite_; }
  double simTimeS() const { return sim_time_s_; }
  const std::vector<std::optional<double>>& waypointReachedS() const { return reached_; }
  size_t flyingSamples() const { return flying_; }
  std::optional<double> takeoffS() const { return takeoff_s_; }
  RunOutcome outcome() const { return outcome_; }
  std::optional<double> outcomeS() const { return outcome_s_; }
  const std::string& outcomeReason() const { return outcome_reason_; }
  const std::vector<ParameterChangeRecord>& parameterChanges() const { return changes_; }
  // The attitude and thrust strategies of the flying samples, in the order they were first used
  // (an underactuated airframe flies full-tilt whatever FA_ATT_MODE says).
  const std::vector<int>& attitudeStrategiesFlown() const { return att_flown_; }
  const std::vector<int>& thrustStrategiesFlown() const { return thr_flown_; }

 private:
  double fraction(size_t n) const {
    return flying_ > 0 ? static_cast<double>(n) / static_cast<double>(flying_) : 0.0;
  }
  std::vector<std::optional<double>> reached_;
  size_t samples_{0};
  size_t flying_{0};
  size_t saturated_{0};
  size_t guarded_{0};
  size_t push_limited_{0};
  double max_guard_deviation_deg_{0};
  size_t err_count_{0};
  double err_sq_sum_{0};
  double max_tilt_deg_{0};
  double max_roll_deg_{0};
  double max_pitch_deg_{0};
  double max_lat_{0};
  bool any_nonfinite_{false};
  double sim_time_s_{0};
  double wall_time_s_{0};
  std::array<double, 3> final_pos_{LogSample::kNaN, LogSample::kNaN, LogSample::kNaN};
  std::optional<double> takeoff_s_;
  RunOutcome outcome_{RunOutcome::Flown};
  std::optional<double> outcome_s_;
  std::string outcome_reason_;
  std::vector<ParameterChangeRecord> changes_;
  std::vector<int> att_flown_;
  std::vector<int> thr_flown_;
};

// True when every number in the sample is finite, except the fields where NaN has a meaning
// (position setpoint components: not controlled; motors past motor_count: unused).
bool sampleFinite(const LogSample& s);

}  // namespace fullact::sitl
