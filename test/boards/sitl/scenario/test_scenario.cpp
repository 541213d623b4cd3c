// Scenario loader: every key read back, defaults, every kind of error named with key and line (and
// the output left untouched), airframe resolution, and the shipped scenario files.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fullact/parameters/Parameters.hpp"
#include "scenario/Scenario.hpp"

using namespace fullact::sitl;
namespace fs = std::filesystem;

namespace {

const std::string kRepo = FULLACT_SOURCE_DIR;
const std::string kScenarios = kRepo + "/boards/sitl/scenarios";

// The runner's kind of check: the name must be in FullAct's parameter table, the value in range and
// whole for INT32 parameters.
bool tableCheck(const std::string& name, double value, std::string& why) {
  fullact::ParamId id;
  if (!fullact::findParam(name.c_str(), &id)) {
    why = "unknown parameter " + name;
    return false;
  }
  const fullact::ParamMeta& m = fullact::paramMeta(id);
  if (value < m.min || value > m.max) {
    why = name + " = " + std::to_string(value) + " out of range";
    return false;
  }
  if (m.type == fullact::ParamType::INT32 && value != std::floor(value)) {
    why = name + " must be a whole number";
    return false;
  }
  return true;
}

ScenarioLoadOptions noAirframeCheck() {
  ScenarioLoadOptions o;
  o.require_airframe = false;
  return o;
}

struct Parsed {
  bool ok;
  std::string error;
  Scenario sc;
};

Parsed parse(const std::string& text, const ScenarioLoadOptions& opt = noAirframeCheck()) {
  Parsed p;
  p.sc.name = "untouched";
  p.ok = parseScenario(text, "t.yaml", "/nonexistent", p.sc, p.error, opt);
  return p;
}

}  // namespace

TEST(Scenario, EveryKeyIsRead) {
  const std::string text = R"(name: all_keys
description: every key once
airframe: /abs/frame.params
duration_s: 12.5
seed: 42
log_rate_hz: 250
initial:
  position: [1, 2, -3]
  velocity: [0.5, 0, 0]
  yaw_deg: -45
  in_air: true
takeoff_alt_m: 2.5
land_at_end: yes
parameters:
  FA_ATT_MODE: 2
  MPC_XY_P: 1.5
parameter_changes:
  - {time_s: 8, name: FA_ATT_MODE, value: 3}
  - {time_s: 4, name: FA_TILT_ANG, value: 7.5}
waypoints:
  acceptance_m: 0.2
  hold_s: 1
  timeout_s: 9
  points:
    - [2, 2, -4, 0]
    - [2, 6, -3, 30, 5, -10]
    - {at: [0, 0, -1, 90], acceptance_m: 0.5, hold_s: 4, timeout_s: 0}
wind:
  steady_mps: [3, -1, 0]
  turbulence_mps: 1.2
  turbulence_scale_m: 80
  gusts:
    - {start_s: 5, duration_s: 2, peak_mps: [4, 0, 0]}
walls:
  - {point: [3, 0, 0], normal: [-2, 0, 0], stiffness_npm: 5000, damping_nspm: 20, friction: 0.5}
external_forces:
  - {start_s: 1, duration_s: 0.5, force_n: [0, 5, 0], torque_nm: [0, 0, 0.1], frame: body}
failures:
  - {rotor: 3, time_s: 10, efficiency: 0.5}
sensor_noise: {position_m: 0.01, velocity_mps: 0.02, attitude_deg: 0.1, gyro_dps: 0.5}
variants:
  - {label: a, parameters: {FA_THR_MODE: 0}}
  - {label: b-2}
)";
  const Parsed p = parse(text);
  ASSERT_TRUE(p.ok) << p.error;
  const Scenario& s = p.sc;
  EXPECT_EQ(s.name, "all_keys");
  EXPECT_EQ(s.description, "every key once");
  EXPECT_EQ(s.airframe, "/abs/frame.params");
  EXPECT_DOUBLE_EQ(s.duration_s, 12.5);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.log_rate_hz, 250);
  EXPECT_EQ(s.initial_position, (ScenarioVec3{1, 2, -3}));
  EXPECT_EQ(s.initial_velocity, (ScenarioVec3{0.5, 0, 0}));
  EXPECT_DOUBLE_EQ(s.initial_yaw_deg, -45);
  EXPECT_TRUE(s.initial_in_air);
  EXPECT_DOUBLE_EQ(s.takeoff_alt_m, 2.5);
  EXPECT_TRUE(s.land_at_end);
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[0].name, "FA_ATT_MODE");
  EXPECT_EQ(s.parameters[0].value, 2);
  EXPECT_EQ(s.parameters[0].line, 15);
  EXPECT_EQ(s.parameters[1].name, "MPC_XY_P");
  ASSERT_EQ(s.parameter_changes.size(), 2u);  // sorted by time
  EXPECT_EQ(s.parameter_changes[0].name, "FA_TILT_ANG");
  EXPECT_DOUBLE_EQ(s.parameter_changes[0].time_s, 4);
  EXPECT_EQ(s.parameter_changes[0].line, 19);
  EXPECT_EQ(s.parameter_changes[1].name, "FA_ATT_MODE");
  ASSERT_EQ(s.waypoints.size(), 3u);
  EXPECT_EQ(s.waypoints[0].position, (ScenarioVec3{2, 2, -4}));
  EXPECT_FALSE(s.waypoints[0].has_attitude);
  EXPECT_DOUBLE_EQ(s.waypoints[0].acceptance_m, 0.2);
  EXPECT_DOUBLE_EQ(s.waypoints[0].hold_s, 1);
  EXPECT_DOUBLE_EQ(s.waypoints[0].timeout_s, 9);
  EXPECT_EQ(s.waypoints[0].line, 25);
  EXPECT_TRUE(s.waypoints[1].has_attitude);
  EXPECT_DOUBLE_EQ(s.waypoints[1].yaw_deg, 30);
  EXPECT_DOUBLE_EQ(s.waypoints[1].roll_deg, 5);
  EXPECT_DOUBLE_EQ(s.waypoints[1].pitch_deg, -10);
  EXPECT_DOUBLE_EQ(s.waypoints[2].yaw_deg, 90);
  EXPECT_DOUBLE_EQ(s.waypoints[2].acceptance_m, 0.5);
  EXPECT_DOUBLE_EQ(s.waypoints[2].hold_s, 4);
  EXPECT_DOUBLE_EQ(s.waypoints[2].timeout_s, 0);
  EXPECT_EQ(s.wind.steady_mps, (ScenarioVec3{3, -1, 0}));
  EXPECT_DOUBLE_EQ(s.wind.turbulence_mps, 1.2);
  EXPECT_DOUBLE_EQ(s.wind.turbulence_scale_m, 80);
  ASSERT_EQ(s.wind.gusts.size(), 1u);
  EXPECT_DOUBLE_EQ(s.wind.gusts[0].start_s, 5);
  EXPECT_DOUBLE_EQ(s.wind.gusts[0].duration_s, 2);
  EXPECT_EQ(s.wind.gusts[0].peak_mps, (ScenarioVec3{4, 0, 0}));
  ASSERT_EQ(s.walls.size(), 1u);
  EXPECT_EQ(s.walls[0].normal, (ScenarioVec3{-1, 0, 0}));  // normalized
  EXPECT_DOUBLE_EQ(s.walls[0].stiffness_npm, 5000);
  EXPECT_DOUBLE_EQ(s.walls[0].damping_nspm, 20);
  EXPECT_DOUBLE_EQ(s.walls[0].friction, 0.5);
  ASSERT_EQ(s.external_forces.size(), 1u);
  EXPECT_TRUE(s.external_forces[0].body_frame);
  EXPECT_EQ(s.external_forces[0].force_n, (ScenarioVec3{0, 5, 0}));
  EXPECT_EQ(s.external_forces[0].torque_nm, (ScenarioVec3{0, 0, 0.1}));
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_EQ(s.failures[0].rotor, 3);
  EXPECT_DOUBLE_EQ(s.failures[0].efficiency, 0.5);
  EXPECT_DOUBLE_EQ(s.sensor_noise.gyro_dps, 0.5);
  EXPECT_DOUBLE_EQ(s.sensor_noise.position_m, 0.01);
  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_EQ(s.variants[0].label, "a");
  ASSERT_EQ(s.variants[0].parameters.size(), 1u);
  EXPECT_EQ(s.variants[0].parameters[0].name, "FA_THR_MODE");
  EXPECT_TRUE(s.variants[1].parameters.empty());
}

TEST(Scenario, DefaultsOfAnEmptyMapping) {
  const Parsed p = parse("{}");
  ASSERT_TRUE(p.ok) << p.error;
  const Scenario d;
  EXPECT_EQ(p.sc.name, "t");  // from the file label
  EXPECT_EQ(p.sc.airframe, "");
  EXPECT_DOUBLE_EQ(p.sc.duration_s, d.duration_s);
  EXPECT_EQ(p.sc.seed, d.seed);
  EXPECT_TRUE(p.sc.waypoints.empty());
  EXPECT_FALSE(p.sc.initial_in_air);
  EXPECT_DOUBLE_EQ(p.sc.wind.turbulence_scale_m, 50);
  // Per-waypoint defaults when the block gives none.
  const Parsed w = parse("waypoints: {points: [[1, 2, 3, 4]]}");
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_DOUBLE_EQ(w.sc.waypoints[0].acceptance_m, 0.3);
  EXPECT_DOUBLE_EQ(w.sc.waypoints[0].hold_s, 0);
  const Parsed wall = parse("walls: [{point: [0, 0, 0], normal: [0, 3, -4]}]");
  EXPECT_FALSE(wall.ok);  // walls are vertical: a normal with a down component is refused
  EXPECT_EQ(wall.error,
            "t.yaml:1: walls[0].normal: must be horizontal (z = 0): walls are vertical");
  const Parsed vertical = parse("walls: [{point: [0, 0, 0], normal: [3, 4, 0]}]");
  ASSERT_TRUE(vertical.ok) << vertical.error;
  EXPECT_NEAR(vertical.sc.walls[0].normal[0], 0.6, 1e-15);
  EXPECT_NEAR(vertical.sc.walls[0].normal[1], 0.8, 1e-15);
  const Parsed wall_default = parse("walls: [{point: [0, 0, 0], normal: [0, 1, 0]}]");
  ASSERT_TRUE(wall_default.ok) << wall_default.error;
  EXPECT_DOUBLE_EQ(wall_default.sc.walls[0].stiffness_npm, 2000);
}

// One malformed file per row: the message must name the key (or YAML problem) and the line, and the
// output must stay untouched.
TEST(Scenario, ErrorsNameKeyAndLine) {
  struct Case {
    const char* text;
    const char* needle;
    int line;
  };
  const Case cases[] = {
      {"duration_s: 10\nbogus: 1\n", "bogus: unknown key", 2},
      {"initial:\n  position: [0, 0, 0]\n  yaw: 3\n", "initial.yaw: unknown key", 3},
      {"seed: 1\nseed: 2\n", "seed: given twice", 2},
      {"duration_s: -5\n", "duration_s: -5 is out of range (0, 36000]", 1},
      {"duration_s: 0\n", "duration_s: 0 is out of range", 1},
      {"duration_s: ten\n", "duration_s: must be a number, got 'ten'", 1},
      {"duration_s: true\n", "duration_s: must be a number", 1},
      {"duration_s: [1]\n", "duration_s: must be a number", 1},
      {"duration_s: .nan\n", "duration_s: must be finite", 1},
      {"duration_s: .inf\n", "duration_s: must be finite", 1},
      {"seed: -1\n", "seed: -1 is out of range", 1},
      {"seed: 1.5\n", "seed: must be a whole number, got '1.5'", 1},
      {"land_at_end: maybe\n", "land_at_end: must be true or false", 1},
      {"log_rate_hz: 0\n", "log_rate_hz: 0 is out of range", 1},
      {"initial:\n  position: [0, 0]\n",
       "initial.position: must be a list of 3 numbers [x, y, z] (got 2)", 2},
      {"initial:\n  position: [0, 0, x]\n", "initial.position[2]: must be a number", 2},
      {"initial: {yaw_deg: 400}\n", "initial.yaw_deg: 400 is out of range [-360, 360]", 1},
      {"initial: {in_air: 3}\n", "initial.in_air: must be true or false", 1},
      {"initial: 5\n", "initial: must be a mapping", 1},
      {"waypoints:\n  points:\n    - [1, 2, 3]\n",
       "waypoints.points[0]: a waypoint is [x, y, z, yaw_deg]", 3},
      {"waypoints:\n  points:\n    - [1, 2, 3, 4]\n    - [1, 2, 3, 4, 5]\n",
       "waypoints.points[1]: a waypoint is", 4},
      {"waypoints:\n  points:\n    - [1, 2, 3, 4, 5, 6, 7]\n", "(got 7)", 3},
      {"waypoints:\n  points:\n    - 3\n", "waypoints.points[0]: a waypoint is", 3},
      {"waypoints:\n  points:\n    - [1, 2, 3, 4, 95, 0]\n",
       "waypoints.points[0][4] (roll_deg): 95 is out of range [-90, 90]", 3},
      {"waypoints:\n  acceptance_m: 0\n  points: []\n",
       "waypoints.acceptance_m: 0 is out of range (0, 100]", 2},
      {"waypoints:\n  acceptance_m: -1\n  points: []\n",
       "waypoints.acceptance_m: -1 is out of range", 2},
      {"waypoints:\n  points:\n    - {at: [1, 2, 3, 4], acceptance_m: 0}\n",
       "waypoints.points[0].acceptance_m: 0 is out of range", 3},
      {"waypoints:\n  points:\n    - {at: [1, 2, 3, 4], hold_s: -1}\n",
       "waypoints.points[0].hold_s: -1 is out of range", 3},
      {"waypoints:\n  points:\n    - {hold_s: 1}\n", "waypoints.points[0].at: missing", 3},
      {"waypoints:\n  points:\n    - {at: [1, 2, 3, 4], speed: 1}\n",
       "waypoints.points[0].speed: unknown key", 3},
      {"waypoints:\n  hold_s: 1\n", "waypoints.points: missing", 2},
      {"waypoints:\n  points: {a: 1}\n", "waypoints.points: must be a list", 2},
      {"parameters:\n  fa_att_mode: 2\n", "parameters.fa_att_mode: not a parameter name", 2},
      {"parameters:\n  ABCDEFGHIJKLMNOPQ: 2\n",
       "parameters.ABCDEFGHIJKLMNOPQ: not a parameter name", 2},
      {"parameters:\n  FA_ATT_MODE: two\n", "parameters.FA_ATT_MODE: must be a number, got 'two'",
       2},
      {"parameters:\n  FA_ATT_MODE: 1\n  FA_ATT_MODE: 2\n", "parameters.FA_ATT_MODE: given twice",
       3},
      {"parameters: [1, 2]\n", "parameters: must be a mapping NAME: value", 1},
      {"parameter_changes:\n  - {time_s: 1, value: 2}\n", "parameter_changes[0].name: missing", 2},
      {"parameter_changes:\n  - {time_s: -1, name: A, value: 2}\n",
       "parameter_changes[0].time_s: -1 is out of range", 2},
      {"parameter_changes:\n  - {time_s: 1, name: a b, value: 2}\n",
       "parameter_changes[0].name: 'a b' is not a parameter name", 2},
      {"duration_s: 10\nparameter_changes:\n  - {time_s: 11, name: A, value: 2}\n",
       "parameter_changes.time_s: 11 s is after the end of the flight (duration_s 10)", 3},
      {"wind:\n  steady_mps: [1, 2, 3, 4]\n", "wind.steady_mps: must be a list of 3 numbers", 2},
      {"wind:\n  turbulence_mps: -1\n", "wind.turbulence_mps: -1 is out of range [0, 30]", 2},
      {"wind:\n  turbulence_scale_m: 0\n", "wind.turbulence_scale_m: 0 is out of range (0, 10000]",
       2},
      {"wind:\n  gusts:\n    - {start_s: 1, duration_s: 0, peak_mps: [1, 0, 0]}\n",
       "wind.gusts[0].duration_s: 0 is out of range", 3},
      {"wind:\n  gusts:\n    - {start_s: 1}\n", "wind.gusts[0].peak_mps: missing", 3},
      {"walls:\n  - point: [3, 0, 0]\n    normal: [0, 0, 0]\n",
       "walls[0].normal: must not be the zero vector", 3},
      {"walls:\n  - {normal: [1, 0, 0]}\n", "walls[0].point: missing", 2},
      {"walls:\n  - {point: [0, 0, 0], normal: [1, 0, 0], stiffness_npm: 0}\n",
       "walls[0].stiffness_npm: 0 is out of range", 2},
      {"walls:\n  - {point: [0, 0, 0], normal: [1, 0, 0], friction: -0.1}\n",
       "walls[0].friction: -0.1 is out of range [0, 2]", 2},
      {"walls: {point: [0, 0, 0]}\n", "walls: must be a list", 1},
      {"external_forces:\n  - {force_n: [1, 0, 0], frame: world}\n",
       "external_forces[0].frame: must be 'ned' or 'body', got 'world'", 2},
      {"external_forces:\n  - {duration_s: -1}\n",
       "external_forces[0].duration_s: -1 is out of range", 2},
      {"failures:\n  - {rotor: 12, time_s: 1}\n", "failures[0].rotor: 12 is out of range [0, 11]",
       2},
      {"failures:\n  - {rotor: -1, time_s: 1}\n", "failures[0].rotor: -1 is out of range", 2},
      {"failures:\n  - {rotor: 1.5, time_s: 1}\n", "failures[0].rotor: must be a whole number", 2},
      {"failures:\n  - {rotor: 1, time_s: 1, efficiency: 2}\n",
       "failures[0].efficiency: 2 is out of range [0, 1]", 2},
      {"failures:\n  - {rotor: 1}\n", "failures[0].time_s: missing", 2},
      {"duration_s: 5\nfailures:\n  - {rotor: 1, time_s: 6}\n",
       "failures.time_s: 6 s is after the end of the flight", 3},
      {"sensor_noise:\n  gyro_dps: -1\n", "sensor_noise.gyro_dps: -1 is out of range", 2},
      {"sensor_noise:\n  gyro: 1\n", "sensor_noise.gyro: unknown key", 2},
      {"variants:\n  - {label: a}\n  - {label: a}\n", "variants[1].label: 'a' used twice", 3},
      {"variants:\n  - {label: 'a b'}\n", "variants[0].label: 'a b' must be 1 to 64 letters", 2},
      {"variants:\n  - {parameters: {A: 1}}\n", "variants[0].label: missing", 2},
      {"variants:\n  - {label: x, parameters: {bad: 1}}\n",
       "variants[0].parameters.bad: not a parameter name", 2},
      {"name: [a]\n", "name: must be a string", 1},
      {"airframe: ''\n", "airframe: must not be empty", 1},
      {"- 1\n- 2\n", "(top level): must be a mapping", 1},
      {"", "empty scenario", 0},
      {"duration_s: 10\nwaypoints:\n  points: [[1, 2, 3, 4]\n", "YAML syntax error", 4},
      {"a: b: c\n", "YAML syntax error", 1},
  };
  for (const Case& c : cases) {
    const Parsed p = parse(c.text);
    EXPECT_FALSE(p.ok) << c.text;
    EXPECT_NE(p.error.find(c.needle), std::string::npos) << "text:\n"
                                                         << c.text << "error: " << p.error;
    const std::string where = c.line > 0 ? "t.yaml:" + std::to_string(c.line) + ":" : "t.yaml: ";
    EXPECT_EQ(p.error.rfind(where, 0), 0u) << "text:\n" << c.text << "error: " << p.error;
    EXPECT_EQ(p.sc.name, "untouched") << c.text;
  }
}

// Inputs the loader used to accept silently or report poorly: each is refused with the key and the
// line, the output untouched, and the message stays short whatever the input's size.
TEST(Scenario, InputsThatUsedToSlipThrough) {
  struct Case {
    std::string text;
    std::string needle;
    int line;
  };
  const std::string long_name(70'000, 'a');
  const std::string huge_key(1'000'000, 'k');
  const Case cases[] = {
      {"name: x\n---\nname: y\n", "a second YAML document ('---')", 2},  // at the '---'
      {"name: x\n---\n", "a second YAML document ('---')", 2},
      // Found by fuzz_scenario: yaml-cpp's LoadAll looped forever on a stray ',' at the top.
      {",darUE:\n", "YAML syntax error: unexpected ','", 1},
      {",\n", "YAML syntax error: unexpected ','", 1},
      {"duration_s: '5'\n", "duration_s: must be a number, got the string '5'", 1},
      {"duration_s: \"5\"\n", "duration_s: must be a number, got the string '5'", 1},
      {"seed: '3'\n", "seed: must be a whole number, got the string '3'", 1},
      {"initial: {in_air: 'true'}\n", "initial.in_air: must be true or false", 1},
      {"initial: {position: [0, '1', 2]}\n",
       "initial.position[1]: must be a number, got the string", 1},
      {"name: \"abc\n", "unterminated quoted string", 1},
      {"duration_s: 3\ndescription: 'it''s\n\n", "unterminated quoted string", 2},
      {"name: ../../x\n", "name: '../../x' is not a valid name", 1},
      {"name: a\xff"
       "b\n",
       "name: 'a\\xffb' is not a valid name", 1},
      {"name: " + long_name + "\n", "name: '" + std::string(64, 'a') + "...' is not a valid name",
       1},
      {"duration_s: " + huge_key + "\n",
       "duration_s: must be a number, got '" + std::string(64, 'k') + "...'", 1},
      {"? " + huge_key + "\n: 1\n", std::string(64, 'k') + "...: unknown key", 1},
      {"log_rate_hz: 300\n", "log_rate_hz: 300 Hz does not divide the 1000 Hz simulation rate", 1},
      {"log_rate_hz: 2000\n", "log_rate_hz: 2000 is out of range (0, 1000]", 1},
      {"duration_s: 1.0005\n", "duration_s: 1.0005 s is not a whole number of the 1 ms", 1},
      {"walls: [{point: [0, 0, 0], normal: [1, 0, 0.1]}]\n", "walls[0].normal: must be horizontal",
       1},
  };
  for (const Case& c : cases) {
    const Parsed p = parse(c.text);
    const std::string shown = c.text.substr(0, 80);
    EXPECT_FALSE(p.ok) << shown;
    EXPECT_LT(p.error.size(), 400u) << shown;
    EXPECT_NE(p.error.find(c.needle), std::string::npos) << shown << "\nerror: " << p.error;
    EXPECT_EQ(p.error.rfind("t.yaml:" + std::to_string(c.line) + ":", 0), 0u)
        << shown << "\nerror: " << p.error;
    EXPECT_EQ(p.sc.name, "untouched") << shown;
  }
  // A quoted string where a string belongs is fine, and a closed quote at the end of the file too.
  EXPECT_TRUE(parse("name: 'ok'\ndescription: \"a \\\" b\"").ok);
  EXPECT_TRUE(parse("description: 'it''s'\n").ok);
  // The last step is logged whatever the rate, and rates that divide 1000 Hz are taken exactly.
  EXPECT_TRUE(parse("log_rate_hz: 1000\nduration_s: 1.005\n").ok);
  EXPECT_TRUE(parse("log_rate_hz: 125\n").ok);
}

// The run's name comes from the file name when `name` is absent: a file name that cannot name an
// output folder is refused, saying what to do.
TEST(Scenario, DefaultNameMustBeAValidName) {
  Scenario sc;
  std::string err;
  ScenarioLoadOptions o = noAirframeCheck();
  EXPECT_FALSE(parseScenario("duration_s: 3\n", "dir/my run.yaml", "", sc, err, o));
  EXPECT_EQ(err,
            "dir/my run.yaml: name: the file name 'my run' cannot name the run (1 to 64 letters, "
            "digits, '_' or '-': it names the output folder): give a `name`");
  EXPECT_TRUE(parseScenario("name: my_run\n", "dir/my run.yaml", "", sc, err, o)) << err;
  EXPECT_EQ(sc.name, "my_run");
}

// Only small regular files are scenario files: a device, a directory or a FIFO is refused at once.
TEST(Scenario, FilesThatAreNotFilesAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("fullact_scn_nf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path fifo = dir / "fifo.yaml";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Scenario sc;
  std::string err;
  EXPECT_FALSE(loadScenario("/dev/zero", sc, err));
  EXPECT_EQ(err, "/dev/zero: is not a regular file (a device, FIFO or socket)");
  EXPECT_FALSE(loadScenario(dir.string(), sc, err));
  EXPECT_EQ(err, dir.string() + ": is a directory, not a file");
  EXPECT_FALSE(loadScenario(fifo.string(), sc, err));
  EXPECT_EQ(err, fifo.string() + ": is not a regular file (a device, FIFO or socket)");
  // An airframe that is a directory is named as one (it used to read as "not found").
  ScenarioLoadOptions o;
  EXPECT_FALSE(parseScenario("airframe: " + dir.string() + "\n", "t.yaml", "", sc, err, o));
  EXPECT_EQ(err, "t.yaml:1: airframe: '" + dir.string() + "' is a directory");
  fs::remove_all(dir);
}

TEST(Scenario, ParameterCheckerRejectsWithLine) {
  ScenarioLoadOptions o = noAirframeCheck();
  o.check_parameter = tableCheck;
  Parsed p = parse("duration_s: 5\nparameters:\n  FA_ATT_MODE: 2\n  NOT_A_PARAM: 1\n", o);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.error, "t.yaml:4: parameters.NOT_A_PARAM: unknown parameter NOT_A_PARAM");
  p = parse("parameters:\n  FA_ATT_MODE: 9\n", o);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.find("t.yaml:2: parameters.FA_ATT_MODE: FA_ATT_MODE = 9"), std::string::npos)
      << p.error;
  p = parse("parameter_changes:\n  - {time_s: 1, name: FA_ATT_MODE, value: 1.5}\n", o);
  EXPECT_FALSE(p.ok);
  // A bad value is named as the value, not the name.
  EXPECT_NE(
      p.error.find("t.yaml:2: parameter_changes[0].value: FA_ATT_MODE must be a whole number"),
      std::string::npos)
      << p.error;
  p = parse("variants:\n  - label: v\n    parameters:\n      FA_THR_MODE: 7\n", o);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.find("t.yaml:4: variants[0].parameters.FA_THR_MODE"), std::string::npos)
      << p.error;
  p = parse("parameters:\n  FA_ATT_MODE: 3\n  FA_TILT_ANG: 7.5\n", o);
  EXPECT_TRUE(p.ok) << p.error;
}

TEST(Scenario, AirframeResolution) {
  const fs::path dir = fs::temp_directory_path() / ("fullact_scn_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "frame.params") << "1\t1\tCA_ROTOR_COUNT\t6\t6\n";
  const std::string file = (dir / "sub" / "s.yaml").string();
  std::ofstream(file) << "airframe: ../frame.params\n";
  Scenario sc;
  std::string err;
  ASSERT_TRUE(loadScenario(file, sc, err)) << err;
  EXPECT_EQ(fs::path(sc.airframe), fs::weakly_canonical(dir / "frame.params"));
  EXPECT_EQ(sc.path, file);
  EXPECT_EQ(sc.name, "s");

  // Not next to the file: the repository root is the second place.
  std::ofstream(file) << "airframe: boards/airframes/paper_hexa.params\n";
  ScenarioLoadOptions o;
  o.repo_root = kRepo;
  ASSERT_TRUE(loadScenario(file, sc, err, o)) << err;
  EXPECT_EQ(fs::path(sc.airframe),
            fs::weakly_canonical(kRepo + "/boards/airframes/paper_hexa.params"));

  // Nowhere: an error naming the key, the line and where it looked; the output unchanged.
  std::ofstream(file) << "duration_s: 3\nairframe: missing.params\n";
  sc.name = "kept";
  EXPECT_FALSE(loadScenario(file, sc, err, o));
  EXPECT_NE(err.find("s.yaml:2: airframe: file 'missing.params' not found (looked at "),
            std::string::npos)
      << err;
  EXPECT_EQ(sc.name, "kept");

  EXPECT_FALSE(loadScenario((dir / "none.yaml").string(), sc, err));
  EXPECT_NE(err.find("none.yaml: cannot open: No such file or directory"), std::string::npos)
      << err;
  fs::remove_all(dir);
}

TEST(Scenario, ShippedFilesLoadAndCheckAgainstTheParameterTable) {
  ScenarioLoadOptions o;
  o.repo_root = kRepo;
  o.check_parameter = tableCheck;
  const char* names[] = {"paper_waypoints", "wall_contact", "fixed_tilt_gusts", "zero_tilt_gusts",
                         "thrust_methods"};
  for (const char* n : names) {
    Scenario sc;
    std::string err;
    const std::string path = kScenarios + "/" + n + ".yaml";
    ASSERT_TRUE(loadScenario(path, sc, err, o)) << err;
    EXPECT_EQ(sc.name, n);
    EXPECT_FALSE(sc.waypoints.empty()) << n;
    EXPECT_EQ(fs::path(sc.airframe),
              fs::weakly_canonical(kRepo + "/boards/airframes/paper_hexa.params"))
        << n;
    EXPECT_GT(sc.duration_s, 0) << n;
  }
  // A directory listing check: every shipped file is in the list above.
  size_t count = 0;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    count += e.path().extension() == ".yaml";
  }
  EXPECT_EQ(count, sizeof(names) / sizeof(names[0]));
}

TEST(Scenario, PaperScenarioIsThePapers) {
  ScenarioLoadOptions o;
  o.repo_root = kRepo;
  Scenario sc;
  std::string err;
  ASSERT_TRUE(loadScenario(kScenarios + "/paper_waypoints.yaml", sc, err, o)) << err;
  ASSERT_EQ(sc.waypoints.size(), 2u);
  EXPECT_EQ(sc.waypoints[0].position, (ScenarioVec3{2, 2, -4}));
  EXPECT_EQ(sc.waypoints[0].yaw_deg, 0);
  EXPECT_EQ(sc.waypoints[1].position, (ScenarioVec3{2, 6, -3}));
  EXPECT_EQ(sc.waypoints[1].yaw_deg, 30);
  EXPECT_DOUBLE_EQ(sc.waypoints[0].acceptance_m, 0.3);
  EXPECT_DOUBLE_EQ(sc.waypoints[1].hold_s, 3);
  EXPECT_EQ(sc.initial_position, (ScenarioVec3{0, 0, 0}));
  // One variant per attitude strategy of the paper's figure, FA_ATT_MODE 0..4.
  ASSERT_EQ(sc.variants.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    ASSERT_FALSE(sc.variants[i].parameters.empty());
    EXPECT_EQ(sc.variants[i].parameters[0].name, "FA_ATT_MODE");
    EXPECT_EQ(sc.variants[i].parameters[0].value, static_cast<double>(i));
  }

  Scenario ft;
  ASSERT_TRUE(loadScenario(kScenarios + "/fixed_tilt_gusts.yaml", ft, err, o)) << err;
  bool tilt_75 = false;
  for (const auto& p : ft.parameters) {
    tilt_75 = tilt_75 || (p.name == "FA_TILT_ANG" && p.value == 7.5);
  }
  EXPECT_TRUE(tilt_75);
  EXPECT_FALSE(ft.wind.gusts.empty());
  EXPECT_GT(ft.wind.turbulence_mps, 0);

  Scenario wall;
  ASSERT_TRUE(loadScenario(kScenarios + "/wall_contact.yaml", wall, err, o)) << err;
  ASSERT_EQ(wall.walls.size(), 1u);
  EXPECT_EQ(wall.walls[0].normal, (ScenarioVec3{-1, 0, 0}));
  EXPECT_DOUBLE_EQ(wall.walls[0].point[0], 3);
  // The push waypoint lies behind the wall surface and times out instead of being reached.
  EXPECT_GT(wall.waypoints[1].position[0], 3);
  EXPECT_GT(wall.waypoints[1].timeout_s, 0);

  Scenario thr;
  ASSERT_TRUE(loadScenario(kScenarios + "/thrust_methods.yaml", thr, err, o)) << err;
  ASSERT_EQ(thr.variants.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(thr.variants[i].parameters[0].name, "FA_THR_MODE");
    EXPECT_EQ(thr.variants[i].parameters[0].value, static_cast<double>(i));
  }
}

// The example at the end of docs/scenarios.md is a valid scenario.
TEST(Scenario, DocumentationExampleLoads) {
  std::ifstream f(kRepo + "/docs/scenarios.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  const size_t start = doc.rfind("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("```", start + 8);
  ASSERT_NE(end, std::string::npos);
  const std::string yaml = doc.substr(start + 8, end - start - 8);
  ScenarioLoadOptions o;
  o.check_parameter = tableCheck;
  Scenario sc;
  std::string err;
  ASSERT_TRUE(parseScenario(yaml, "docs/scenarios.md", kScenarios, sc, err, o)) << err;
  EXPECT_EQ(sc.name, "switch_mid_flight");
  ASSERT_EQ(sc.parameter_changes.size(), 1u);
  EXPECT_EQ(sc.parameter_changes[0].value, 2);
  EXPECT_EQ(sc.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.waypoints[1].hold_s, 5);
}
