// Setting up a SITL flight (boards/sitl/runner ParameterLayers and SitlVehicle): the parameter
// layers and their error messages, --set parsing, the scenario's environment for the model, the
// vehicle placed, launched and stepped, and a sequencer step carried out on it.
#include <gtest/gtest.h>

#include <cmath>

#include "SitlRunner.hpp"
#include "SitlVehicle.hpp"
#include "param_file.hpp"

using namespace fullact::sitl;
using fullact::ParamId;
using fullact::sim::Vec3d;

namespace {

const std::string kHexa = std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params";

Scenario layered() {
  Scenario sc;
  sc.path = "s.yaml";
  sc.airframe = kHexa;
  sc.parameters = {{"MPC_XY_P", 1.1, 4}, {"MPC_Z_P", 0.7, 5}};
  ScenarioVariant v;
  v.label = "v";
  v.parameters = {{"MPC_XY_P", 1.2, 9}};
  sc.variants = {v};
  return sc;
}

}  // namespace

TEST(ParameterLayers, LaterLayersWin) {
  const Scenario sc = layered();
  fullact::ParameterStore airframe_only;
  ASSERT_TRUE(fullact::board::loadParamFile(airframe_only, kHexa).ok);

  std::string airframe, why;
  fullact::ParameterStore s1;
  ASSERT_TRUE(layerParameters(sc, nullptr, "", {}, s1, airframe, why)) << why;
  EXPECT_EQ(airframe, kHexa);
  EXPECT_FLOAT_EQ(s1.getFloat(ParamId::MPC_XY_P), 1.1f);
  EXPECT_FLOAT_EQ(s1.getFloat(ParamId::MPC_Z_P), 0.7f);
  EXPECT_EQ(s1.getFloat(ParamId::MPC_THR_HOVER), airframe_only.getFloat(ParamId::MPC_THR_HOVER));

  fullact::ParameterStore s2;
  ASSERT_TRUE(layerParameters(sc, &sc.variants[0], "", {}, s2, airframe, why)) << why;
  EXPECT_FLOAT_EQ(s2.getFloat(ParamId::MPC_XY_P), 1.2f);
  EXPECT_FLOAT_EQ(s2.getFloat(ParamId::MPC_Z_P), 0.7f);

  fullact::ParameterStore s3;
  ASSERT_TRUE(layerParameters(sc, &sc.variants[0], "", {{"MPC_XY_P", 1.3}, {"MPC_XY_P", 1.4}}, s3,
                              airframe, why))
      << why;
  EXPECT_FLOAT_EQ(s3.getFloat(ParamId::MPC_XY_P), 1.4f);  // the last --set

  // The default airframe only when the scenario names none.
  Scenario bare;
  fullact::ParameterStore s4;
  ASSERT_TRUE(layerParameters(bare, nullptr, kHexa, {}, s4, airframe, why)) << why;
  EXPECT_EQ(airframe, kHexa);
}

TEST(ParameterLayers, RefusalsNameTheirLayer) {
  Scenario sc = layered();
  std::string airframe, why;
  auto refused = [&](const Scenario& s, const ScenarioVariant* v, const ParameterOverrides& o,
                     const std::string& default_airframe) {
    fullact::ParameterStore store;
    why.clear();
    EXPECT_FALSE(layerParameters(s, v, default_airframe, o, store, airframe, why));
    return why;
  };
  EXPECT_EQ(refused(Scenario{}, nullptr, {}, ""),
            "no airframe: the scenario names none and no default was given");
  Scenario missing = sc;
  missing.airframe = "/nonexistent/frame.params";
  EXPECT_EQ(refused(missing, nullptr, {}, ""),
            "airframe /nonexistent/frame.params: cannot open: No such file or directory");

  Scenario bad = sc;
  bad.parameters[1].value = 99;
  EXPECT_EQ(refused(bad, nullptr, {}, "").rfind("s.yaml:5: MPC_Z_P: ", 0), 0u) << why;
  ScenarioVariant bad_variant = sc.variants[0];
  bad_variant.parameters[0].value = -1;
  EXPECT_EQ(refused(sc, &bad_variant, {}, "").rfind("s.yaml:9: variant v: MPC_XY_P: ", 0), 0u)
      << why;
  EXPECT_EQ(refused(sc, nullptr, {{"FA_ATT_MODE", 9}}, "").rfind("--set FA_ATT_MODE: ", 0), 0u)
      << why;
}

TEST(ParameterLayers, OverrideTextAndTableCheck) {
  std::pair<std::string, double> kv;
  std::string why;
  ASSERT_TRUE(parseOverride("FA_ATT_MODE=2", kv, why)) << why;
  EXPECT_EQ(kv.first, "FA_ATT_MODE");
  EXPECT_EQ(kv.second, 2.0);
  ASSERT_TRUE(parseOverride("MPC_XY_P=1.5e-1", kv, why)) << why;
  EXPECT_DOUBLE_EQ(kv.second, 0.15);

  const std::pair<const char*, const char*> bad[] = {
      {"FA_ATT_MODE", "--set FA_ATT_MODE: expected NAME=VALUE"},
      {"=2", "--set =2: expected NAME=VALUE"},
      {"FA_ATT_MODE=", "--set FA_ATT_MODE=: expected NAME=VALUE"},
      {"NOT_A_PARAM=1", "--set NOT_A_PARAM=1: unknown parameter NOT_A_PARAM"},
      {"FA_ATT_MODE=two", "--set FA_ATT_MODE=two: value is not a number"},
      {"FA_ATT_MODE=2x", "--set FA_ATT_MODE=2x: value is not a number"},
      {"MPC_XY_P=nan", "--set MPC_XY_P=nan: value is not a number"},
  };
  for (const auto& [text, message] : bad) {
    EXPECT_FALSE(parseOverride(text, kv, why)) << text;
    EXPECT_EQ(why, message);
  }
  EXPECT_FALSE(parseOverride("FA_ATT_MODE=9", kv, why));
  EXPECT_EQ(why.rfind("--set FA_ATT_MODE=9: ", 0), 0u) << why;
  EXPECT_EQ(kv.first, "MPC_XY_P");  // untouched by the refusals

  EXPECT_TRUE(checkParameter("FA_ATT_MODE", 3, why));
  EXPECT_FALSE(checkParameter("FA_ATT_MODE", 1.5, why));  // INT32
  EXPECT_FALSE(checkParameter("NOPE", 0, why));
  EXPECT_EQ(why, "unknown parameter NOPE");
  EXPECT_TRUE(static_cast<bool>(scenarioLoadOptions("/repo").check_parameter));
  EXPECT_EQ(scenarioLoadOptions("/repo").repo_root, "/repo");
}

// The plant is built once, from SIH_* at the start: the loader refuses one in parameter_changes,
// at its name and line (it used to be logged as set while the model flew on unchanged). --seed
// takes the scenario key's range.
TEST(ParameterLayers, PlantParametersCannotChangeInFlight) {
  std::string why;
  EXPECT_TRUE(checkParameterName("SIH_MASS", false, why));
  EXPECT_FALSE(checkParameterName("SIH_MASS", true, why));
  EXPECT_TRUE(checkParameterName("MPC_XY_P", true, why));
  Scenario sc;
  EXPECT_FALSE(
      parseScenario("duration_s: 5\nparameter_changes:\n"
                    "  - {time_s: 1, name: SIH_MASS, value: 20}\n",
                    "s.yaml", "", sc, why, scenarioLoadOptions("")));
  EXPECT_EQ(why.rfind("s.yaml:3: parameter_changes[0].name: SIH_MASS describes the simulated "
                      "vehicle",
                      0),
            0u)
      << why;
  EXPECT_TRUE(
      parseScenario("parameters: {SIH_MASS: 7}\n", "s.yaml", "", sc, why, scenarioLoadOptions("")))
      << why;
  uint64_t seed = 0;
  EXPECT_TRUE(parseSeed("9007199254740992", seed, why));
  EXPECT_EQ(seed, 9007199254740992u);
  for (const char* bad :
       {"-1", "9007199254740993", "18446744073709551616", "1e3", "", " 1", "0x1"}) {
    EXPECT_FALSE(parseSeed(bad, seed, why)) << bad;
    EXPECT_EQ(why, std::string("--seed ") + bad + ": must be a whole number within [0, 2^53]");
  }
}

// What the scenario asks of the vehicle, checked before flight with the file and line: a wall too
// stiff or too damped for the vehicle at the 1 ms step (the documented range allows 1e7 N/m; the
// model refused it later without a line), a failing rotor the airframe does not have.
TEST(SitlSetup, ScenarioChecksAgainstTheVehicleNameTheLine) {
  Scenario sc;
  sc.path = "w.yaml";
  sc.airframe = kHexa;
  ScenarioWall wall;
  wall.normal = {-1, 0, 0};
  wall.stiffness_npm = 1e7;
  wall.line = 9;
  sc.walls = {wall};
  SitlVehicle v;
  std::string why;
  EXPECT_FALSE(v.setUp(sc, nullptr, SetupOptions{}, why));
  EXPECT_EQ(why.rfind("w.yaml:9: walls[0].stiffness_npm: 1e+07 N/m is too stiff for this vehicle "
                      "at the 1 ms step (at most ",
                      0),
            0u)
      << why;
  sc.walls[0].stiffness_npm = 2000;
  sc.walls[0].damping_nspm = 1e6;
  SitlVehicle v2;
  EXPECT_FALSE(v2.setUp(sc, nullptr, SetupOptions{}, why));
  EXPECT_EQ(why.rfind("w.yaml:9: walls[0].damping_nspm: ", 0), 0u) << why;
  sc.walls[0].damping_nspm = 100;
  SitlVehicle v3;
  EXPECT_TRUE(v3.setUp(sc, nullptr, SetupOptions{}, why)) << why;
}

TEST(SitlSetup, EnvironmentOfAScenario) {
  Scenario sc;
  sc.wind.steady_mps = {1, 2, 0};
  sc.wind.turbulence_mps = 1.5;
  sc.wind.turbulence_scale_m = 80;
  sc.wind.gusts = {{5, 2, {0, 3, 0}}};
  ScenarioWall wall;
  wall.point = {3, 0, 0};
  wall.normal = {-2, 0, 0};
  sc.walls = {wall};
  ScenarioForce f;
  f.start_s = 1;
  f.duration_s = 0.5;
  f.force_n = {0, 5, 0};
  sc.external_forces = {f};
  sc.failures = {{2, 7.5, 0.25, 3}};
  sc.sensor_noise = {0.01, 0.02, 180.0, 90.0};

  fullact::sim::EnvironmentDesc env = environmentOf(sc, 42);
  EXPECT_EQ(env.seed, 42u);
  EXPECT_EQ(env.wind.steady, Vec3d(1, 2, 0));
  EXPECT_EQ(env.wind.turbulence.sigma, Vec3d(1.5, 1.5, 1.5));
  EXPECT_EQ(env.wind.turbulence.length, Vec3d(80, 80, 80));
  ASSERT_EQ(env.wind.gusts.size(), 1u);
  EXPECT_EQ(env.wind.gusts[0].peak, Vec3d(0, 3, 0));
  ASSERT_EQ(env.walls.size(), 1u);
  EXPECT_EQ(env.walls[0].normal, Vec3d(-1, 0, 0));
  EXPECT_EQ(env.walls[0].stiffness, wall.stiffness_npm);
  ASSERT_EQ(env.wrenches.size(), 1u);
  EXPECT_EQ(env.wrenches[0].start, 1.0);
  EXPECT_EQ(env.wrenches[0].end, 1.5);
  EXPECT_EQ(env.wrenches[0].force, Vec3d(0, 5, 0));
  EXPECT_EQ(env.wrenches[0].force_axes, fullact::sim::Axes::Ned);  // the scenario's `ned`: both
  EXPECT_EQ(env.wrenches[0].torque_axes, fullact::sim::Axes::Ned);
  ASSERT_EQ(env.failures.size(), 1u);
  EXPECT_EQ(env.failures[0].rotor, 2);
  EXPECT_EQ(env.failures[0].efficiency, 0.25);
  EXPECT_DOUBLE_EQ(env.noise.attitude, 3.14159265358979323846);
  EXPECT_DOUBLE_EQ(env.noise.rate, 3.14159265358979323846 / 2);
  EXPECT_EQ(env.noise.velocity, 0.02);

  // No turbulence: the model's default scale lengths stay.
  Scenario calm;
  env = environmentOf(calm, 1);
  EXPECT_EQ(env.wind.turbulence.sigma, Vec3d::Zero());

  // `body`: force and torque both in the body's axes (the model turns them with the vehicle).
  sc.external_forces[0].body_frame = true;
  env = environmentOf(sc, 1);
  EXPECT_EQ(env.wrenches[0].force_axes, fullact::sim::Axes::Body);
  EXPECT_EQ(env.wrenches[0].torque_axes, fullact::sim::Axes::Body);
}

TEST(SitlSetup, VehicleIsPlacedLaunchedAndStepped) {
  Scenario sc;
  sc.airframe = kHexa;
  sc.seed = 5;
  sc.initial_position = {1, 2, -3};
  sc.initial_velocity = {0, 0, 0};
  sc.initial_yaw_deg = 90;
  SitlVehicle v;
  std::string why;
  SetupOptions opt;
  opt.seed = 11;
  ASSERT_TRUE(v.setUp(sc, nullptr, opt, why)) << why;
  EXPECT_EQ(v.seed(), 11u);
  EXPECT_EQ(v.airframe(), kHexa);
  EXPECT_TRUE(v.controller().initialized());
  EXPECT_EQ(v.controller().state(), fullact::FlightState::Disarmed);
  EXPECT_EQ(v.simulator().rotorCount(), 6);
  EXPECT_EQ(v.simulator().state().position, Vec3d(1, 2, -3));
  const Vec3d nose = v.simulator().state().attitude * Vec3d::UnitX();
  EXPECT_NEAR(nose.y(), 1.0, 1e-12);  // heading East
  EXPECT_EQ(v.time(), 0.0);

  ASSERT_TRUE(v.launch(true, why)) << why;
  EXPECT_EQ(v.controller().state(), fullact::FlightState::Flying);
  const double u_hover = v.parameters().getFloat(ParamId::MPC_THR_HOVER);
  const auto& rotor = v.simulator().vehicle().rotors[0];
  EXPECT_DOUBLE_EQ(v.simulator().rotorSpeed(0), rotor.w_max * std::sqrt(u_hover));

  const fullact::FlightControllerOutput& out = v.control();
  EXPECT_EQ(out.count, 6);
  v.advance();
  EXPECT_DOUBLE_EQ(v.time(), SitlVehicle::kDt);
  EXPECT_EQ(v.timeUs(), 1000u);

  // On the ground: takeoff instead.
  SitlVehicle ground;
  sc.initial_position = {0, 0, 0};
  ASSERT_TRUE(ground.setUp(sc, nullptr, SetupOptions{}, why)) << why;
  EXPECT_EQ(ground.seed(), 5u);
  ASSERT_TRUE(ground.launch(false, why)) << why;
  EXPECT_EQ(ground.controller().state(), fullact::FlightState::Takeoff);
  EXPECT_FALSE(ground.launch(false, why));  // already armed
  EXPECT_EQ(why.rfind("arm: ", 0), 0u) << why;
}

TEST(SitlSetup, RefusalsNameTheStage) {
  Scenario sc;
  sc.airframe = kHexa;
  std::string why;
  {
    Scenario failing = sc;
    failing.path = "s.yaml";
    failing.failures = {{7, 1.0, 0.0, 2}};  // the hexarotor has rotors 0..5
    SitlVehicle v;
    EXPECT_FALSE(v.setUp(failing, nullptr, SetupOptions{}, why));
    EXPECT_EQ(why, "s.yaml:2: failures[0].rotor: rotor 7, but the airframe has 6 rotors (0 to 5)");
  }
  {
    SitlVehicle v;
    SetupOptions opt;
    opt.overrides = {{"CA_ROTOR_COUNT", 0}};
    EXPECT_FALSE(v.setUp(sc, nullptr, opt, why));
    EXPECT_EQ(why.rfind("vehicle model: CA_ROTOR_COUNT", 0), 0u) << why;
  }
}

// What the loop does with a sequencer step (shared by every front end): changes set in order,
// a refused one named by file and line, a reached waypoint in the summary, the landing started.
TEST(SitlSetup, SequencerStepsAreCarriedOut) {
  Scenario sc;
  sc.path = "s.yaml";
  sc.airframe = kHexa;
  sc.initial_position = {0, 0, -2};
  sc.land_at_end = true;
  ScenarioWaypoint w;
  w.position = {0, 0, -2};
  w.acceptance_m = 0.5;
  sc.waypoints = {w};
  ScenarioParamChange good;
  good.time_s = 0;
  good.name = "MPC_XY_P";
  good.value = 1.5;
  ScenarioParamChange bad = good;
  bad.time_s = 1;
  bad.name = "FA_ATT_MODE";
  bad.value = 9;
  bad.line = 12;
  sc.parameter_changes = {good, bad};

  SitlVehicle v;
  std::string why;
  ASSERT_TRUE(v.setUp(sc, nullptr, SetupOptions{}, why)) << why;
  ASSERT_TRUE(v.launch(true, why)) << why;
  Sequencer seq(sc);
  RunWriter writer;
  ASSERT_TRUE(writer.open("", {}, v.parameters(), why)) << why;  // no files
  Summary summary;
  summary.setWaypointCount(1);

  const Vec3d here = v.simulator().state().position;
  SequencerStep step = seq.update(0.0, here, true);  // change due, waypoint activated and reached
  ASSERT_TRUE(applySequencerStep(step, seq, sc.path, 0.0, v, writer, summary, why)) << why;
  EXPECT_FLOAT_EQ(v.parameters().getFloat(ParamId::MPC_XY_P), 1.5f);
  ASSERT_TRUE(summary.waypointReachedS()[0].has_value());
  EXPECT_EQ(*summary.waypointReachedS()[0], 0.0);

  step = seq.update(0.5, here, true);  // done: land
  ASSERT_TRUE(step.land);
  ASSERT_TRUE(applySequencerStep(step, seq, sc.path, 0.5, v, writer, summary, why)) << why;
  EXPECT_EQ(v.controller().state(), fullact::FlightState::Landing);

  step = seq.update(1.0, here, false);
  EXPECT_FALSE(applySequencerStep(step, seq, sc.path, 1.0, v, writer, summary, why));
  EXPECT_EQ(why.rfind("s.yaml:12: FA_ATT_MODE: ", 0), 0u) << why;
  EXPECT_EQ(v.parameters().getInt(ParamId::FA_ATT_MODE), 0);
}
