// SITL scenario files (YAML): one flight, described in docs/scenarios.md (every key, unit, default
// and range, generated from the table in ScenarioSchema.cpp). loadScenario validates the whole file
// before anything flies; an error names the file, the line and the key path, e.g.
// "wall.yaml:14: walls[0].normal: must not be the zero vector".
//
// Units: metres, seconds, newtons, NED frame; angles in degrees in the file (as PX4's user-facing
// parameters) and in the *_deg fields here. The runner converts to radians with degToRad.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fullact::sitl {

using ScenarioVec3 = std::array<double, 3>;

// Degrees of the *_deg fields to radians, in double (the model's precision).
constexpr double degToRad(double deg) { return deg * 3.14159265358979323846 / 180.0; }

// The SITL steps plant and controller together at the rate loop's 1 kHz: a flight lasts a whole
// number of steps and a log sample falls every whole number of steps, so the loader refuses a
// `duration_s` or a `log_rate_hz` that would have to be rounded.
constexpr double kScenarioStepHz = 1000.0;

struct ScenarioWaypoint {
  ScenarioVec3 position{};  // m, NED
  double yaw_deg{0};
  bool has_attitude{false};  // roll/pitch given (6-element form): for fixed-attitude / full-pose
  double roll_deg{0};
  double pitch_deg{0};
  double acceptance_m{0.3};  // reached when the distance to `position` is below this ...
  double hold_s{0};          // ... and then held this long before the next waypoint
  double timeout_s{0};       // > 0: move on after this long even if not reached (e.g. a push
                             // into a wall); 0 = wait until reached
  int line{0};               // line in the file, for the runner's messages
};

// A parameter value by name (PX4 name, at most 16 characters). INT32 parameters hold whole numbers.
struct ScenarioParam {
  std::string name;
  double value{0};
  int line{0};
};

struct ScenarioParamChange {
  double time_s{0};  // simulated time of the change
  std::string name;
  double value{0};
  int line{0};
};

struct ScenarioGust {
  double start_s{0};
  double duration_s{1};
  ScenarioVec3 peak_mps{};  // wind added at the middle of the gust (1 - cos profile), NED
};

struct ScenarioWind {
  ScenarioVec3 steady_mps{};      // mean wind, NED (the direction the air moves)
  double turbulence_mps{0};       // Dryden turbulence intensity (standard deviation), 0 = off
  double turbulence_scale_m{50};  // Dryden length scale
  std::vector<ScenarioGust> gusts;
};

// A flat wall: the half-space behind `point` against `normal` is solid. `normal` (unit) points from
// the wall into free space.
struct ScenarioWall {
  ScenarioVec3 point{};
  ScenarioVec3 normal{-1, 0, 0};
  double stiffness_npm{2000};  // N/m of penetration
  double damping_nspm{100};    // N s/m of penetration speed
  double friction{0.3};        // Coulomb coefficient along the wall
  int line{0};
};

struct ScenarioForce {
  double start_s{0};
  double duration_s{1};
  ScenarioVec3 force_n{};
  ScenarioVec3 torque_nm{};
  bool body_frame{false};  // false: force in NED; true: force and torque in body FRD
};

struct ScenarioRotorFailure {
  int rotor{0};  // 0-based, as CA_ROTORn
  double time_s{0};
  double efficiency{0};  // remaining thrust fraction, 0 = dead rotor
  int line{0};
  bool detected{false};  // a dead rotor is reported to the controller (FA_FD_DELAY later)
};

struct ScenarioSensorNoise {
  double position_m{0};  // standard deviations of white noise on the estimate
  double velocity_mps{0};
  double attitude_deg{0};
  double gyro_dps{0};
};

// A named set of parameter values: the same flight repeated with each variant (the paper's
// scenarios fly once per strategy). The runner applies a variant after `parameters` and before
// --set.
struct ScenarioVariant {
  std::string label;
  std::vector<ScenarioParam> parameters;
  int line{0};
};

// The pilot's sticks from `time_s` on (held until the next entry), PX4 manual_control_setpoint
// ranges; `lost` stops sending (the radio link is lost until a later entry).
struct ScenarioSticks {
  double time_s{0};
  double roll{0};
  double pitch{0};
  double yaw{0};
  double throttle{0};
  bool lost{false};
  int line{0};
};

// An offboard setpoint from `time_s` on, sent at `Scenario::offboard_rate_hz` (NaN: not
// controlled); `lost` stops the stream.
struct ScenarioOffboard {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double time_s{0};
  ScenarioVec3 position{kNaN, kNaN, kNaN};      // m, NED
  ScenarioVec3 velocity{kNaN, kNaN, kNaN};      // m/s, NED
  ScenarioVec3 acceleration{kNaN, kNaN, kNaN};  // m/s^2, NED
  double yaw_deg{kNaN};
  bool lost{false};
  int line{0};
};

// A mode request at `time_s` (a ground station's DO_SET_MODE); a refusal is reported, not fatal.
struct ScenarioModeChange {
  double time_s{0};
  std::string mode;  // one of the `mode_changes[].mode` words (ScenarioSchema.cpp)
  int line{0};
};

struct Scenario {
  std::string path;  // the file loaded
  std::string name;  // `name`, default: file name without extension (validRunName)
  std::string description;
  std::string airframe;             // resolved path of the airframe file, "" = the runner's default
  ScenarioVec3 initial_position{};  // m, NED
  ScenarioVec3 initial_velocity{};  // m/s, NED
  double initial_yaw_deg{0};
  bool initial_in_air{false};  // true: start hovering at initial_position (flying from t = 0)
  double takeoff_alt_m{0};     // > 0: climb this far above the start before the first waypoint
  bool land_at_end{false};     // descend to the start altitude after the last waypoint
  std::vector<ScenarioWaypoint> waypoints;
  bool mission{false};  // the waypoints are a mission flown in AUTO_MISSION (else position steps)
  std::vector<ScenarioSticks> sticks;                  // sorted by time (stable)
  double offboard_rate_hz{20};                         // rate of the offboard stream
  std::vector<ScenarioOffboard> offboard;              // sorted by time (stable)
  std::vector<ScenarioModeChange> mode_changes;        // sorted by time (stable)
  std::vector<ScenarioParam> parameters;               // applied at start, in file order
  std::vector<ScenarioParamChange> parameter_changes;  // sorted by time (stable)
  ScenarioWind wind;
  std::vector<ScenarioWall> walls;
  std::vector<ScenarioForce> external_forces;
  std::vector<ScenarioRotorFailure> failures;
  ScenarioSensorNoise sensor_noise;
  std::vector<ScenarioVariant> variants;
  double duration_s{30};
  uint64_t seed{1};
  double log_rate_hz{100};
};

struct ScenarioLoadOptions {
  // Second place to look for a relative airframe path when it is not found next to the scenario
  // file (normally the repository root). Empty: only next to the file.
  std::string repo_root;
  // Fail when the airframe file does not exist.
  bool require_airframe{true};
  // Optional checks of parameter names and values (the runner passes ones backed by the parameter
  // table): return false with `why` to reject; the loader adds file, line and key. The name check
  // comes first and is reported at the name; `in_flight` is true for `parameter_changes`, which
  // change a parameter during the flight. The value check's refusal is reported at the value.
  std::function<bool(const std::string& name, bool in_flight, std::string& why)>
      check_parameter_name;
  std::function<bool(const std::string& name, double value, std::string& why)> check_parameter;
};

// Whether `text` may name a run or a variant: it names an output folder, so 1 to 64 letters,
// digits, '_' or '-'.
bool validRunName(const std::string& text);

// Loads and validates a scenario file (keys, defaults and ranges: ScenarioSchema.hpp). On failure
// `out` is left unchanged and `error` says what and where.
[[nodiscard]] bool loadScenario(const std::string& path, Scenario& out, std::string& error,
                                const ScenarioLoadOptions& options = {});

// The same from text; `file_label` names the source in messages, `base_dir` resolves the airframe.
[[nodiscard]] bool parseScenario(const std::string& yaml_text, const std::string& file_label,
                                 const std::string& base_dir, Scenario& out, std::string& error,
                                 const ScenarioLoadOptions& options = {});

}  // namespace fullact::sitl
