// Closed-loop flights in the flight modes through the same runner as fullact_sitl: the paper's
// waypoints in mission mode against the jerk-limited plan and the step version, Position mode with
// sticks, an offboard circle, and the failsafes and refusals a scenario can provoke.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "SitlRunner.hpp"
#include "flights.hpp"
#include "fullact/motion_planning/PositionSmoothing.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "param_file.hpp"

using namespace fullact::sitl;
using fullact::NavState;

namespace {

using test::Flight;
using test::fly;
Scenario parse(const std::string& yaml) { return test::inlineScenario(yaml); }
Scenario shipped(const std::string& name) { return test::shippedScenario(name); }
const ScenarioVariant* variant(const Scenario& sc, const std::string& label) {
  return test::variantOf(sc, label);
}

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kG = 9.80665;

float param(fullact::ParamId id) {
  fullact::ParameterStore store;
  return store.getFloat(id);
}

double hspeed(const LogSample& s) { return std::hypot(s.velocity[0], s.velocity[1]); }

// Roll and pitch (ZYX) of a sample [deg].
std::pair<double, double> rollPitchDeg(const LogSample& s) {
  const auto e = eulerZYX(s.q);
  return {e[0] * kRadToDeg, e[1] * kRadToDeg};
}

// First sample time [s] at or after t0 with nav state `mode`, -1 if none.
double firstInMode(const Flight& f, NavState mode, double t0 = 0.0) {
  for (const auto& s : f.samples) {
    if (s.time_us * 1e-6 >= t0 && s.nav_state == static_cast<int>(mode)) return s.time_us * 1e-6;
  }
  return -1.0;
}

// The time [s] the auto trajectory needs from rest at `from` until it is within the navigator's
// acceptance of `to` (horizontal `radius`, NAV_MC_ALT_RAD vertically).
double planTime(const fullact::Vec3& from, const fullact::Vec3& to, float radius) {
  fullact::ParameterStore store;
  fullact::PositionSmoothing gen;
  EXPECT_TRUE(fullact::configure(gen, store));
  gen.reset(from, fullact::Vec3::Zero(), fullact::Vec3::Zero());
  const float alt_rad = store.getFloat(fullact::ParamId::NAV_MC_ALT_RAD);
  const fullact::Vec3 nan3(fullact::kNaN, fullact::kNaN, fullact::kNaN);
  constexpr float dt = 0.02f;
  for (int k = 1; k < 100000; ++k) {
    const fullact::Vec3 x = gen.update(dt, to, nan3, radius).x;
    if ((x - to).head<2>().norm() < radius && std::fabs(x.z() - to.z()) < alt_rad) {
      return k * static_cast<double>(dt);
    }
  }
  return -1.0;
}

}  // namespace

// ---- the paper's waypoints in mission mode -----------------------------------------------------

class PaperMission : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Scenario sc = shipped("paper_waypoints");
    ASSERT_TRUE(sc.mission) << "the shipped paper scenario flies a mission";
    for (const char* label : {"full_tilt", "min_tilt", "zero_tilt"}) {
      flights()[label] = fly(sc, variant(sc, label));
    }
    Scenario step = sc;
    step.mission = false;
    flights()["full_tilt_step"] = fly(step, variant(sc, "full_tilt"));
  }
  static std::map<std::string, Flight>& flights() {
    static std::map<std::string, Flight> f;
    return f;
  }
};

TEST_F(PaperMission, FullTiltTiltsNoMoreThanTheAccelerationLimitImplies) {
  const double limit =
      std::atan(param(fullact::ParamId::MPC_ACC_HOR) / kG) * kRadToDeg + 3.0;  // 20 deg
  const double mission = flights()["full_tilt"].result.summary.maxTiltDeg();
  const double step = flights()["full_tilt_step"].result.summary.maxTiltDeg();
  EXPECT_LE(mission, limit);
  EXPECT_GT(mission, 5.0);  // it does lean to accelerate
  EXPECT_GT(step, limit);   // the step leans further than the trajectory lets it
  EXPECT_LT(mission, step - 5.0);
}

TEST_F(PaperMission, MinimumTiltLessThanFullTiltZeroTiltLevel) {
  const Summary& full = flights()["full_tilt"].result.summary;
  const Summary& min = flights()["min_tilt"].result.summary;
  const Summary& zero = flights()["zero_tilt"].result.summary;
  EXPECT_LT(min.maxTiltDeg(), full.maxTiltDeg());
  EXPECT_LT(zero.maxAbsRollDeg(), 1.0);
  EXPECT_LT(zero.maxAbsPitchDeg(), 1.0);
}

TEST_F(PaperMission, ArrivesWithinTenPercentOfTheJerkLimitedPlan) {
  const Scenario sc = shipped("paper_waypoints");
  ASSERT_EQ(sc.waypoints.size(), 2u);
  auto point = [&sc](size_t i) {
    const auto& p = sc.waypoints[i].position;
    return fullact::Vec3(static_cast<float>(p[0]), static_cast<float>(p[1]),
                         static_cast<float>(p[2]));
  };
  const auto r = static_cast<float>(sc.waypoints[0].acceptance_m);
  const double plan1 = planTime(fullact::Vec3::Zero(), point(0), r);
  const double plan2 = planTime(point(0), point(1), r);
  ASSERT_GT(plan1, 0.0);
  ASSERT_GT(plan2, 0.0);
  for (const char* label : {"full_tilt", "min_tilt", "zero_tilt"}) {
    SCOPED_TRACE(label);
    const auto& reached = flights()[label].result.summary.waypointReachedS();
    ASSERT_EQ(reached.size(), 2u);
    ASSERT_TRUE(reached[0].has_value() && reached[1].has_value());
    EXPECT_NEAR(*reached[0], plan1, 0.1 * plan1);
    // The second leg starts when the hold at the first ends.
    const double leg2 = *reached[1] - *reached[0] - sc.waypoints[0].hold_s;
    EXPECT_NEAR(leg2, plan2, 0.1 * plan2);
  }
}

// ---- Position mode with sticks ------------------------------------------------------------------

namespace {

std::string hovering(const std::string& params, const std::string& rest) {
  return "airframe: ../../airframes/paper_hexa.params\n"
         "initial: {position: [0, 0, -5], in_air: true}\n"
         "parameters: {" +
         params + "}\n" + rest;
}

}  // namespace

TEST(PositionMode, StickStepGivesTheManualSpeedWithinTheLimitsAndStops) {
  const float v_man = param(fullact::ParamId::MPC_VEL_MANUAL);
  const float a_max = param(fullact::ParamId::MPC_ACC_HOR_MAX);
  const float j_max = param(fullact::ParamId::MPC_JERK_MAX);
  const Flight f = fly(parse(hovering("FA_ATT_MODE: 0",
                                      "duration_s: 16\n"
                                      "mode_changes: [{time_s: 0.5, mode: posctl}]\n"
                                      "sticks:\n"
                                      "  - {time_s: 0}\n"
                                      "  - {time_s: 1, pitch: 1}\n"
                                      "  - {time_s: 8}\n")));
  ASSERT_TRUE(f.result.notes.empty()) << f.result.notes.front();
  double v_end = 0.0, a_peak = 0.0, x_centre = 0.0, x_stop = -1e9;
  for (size_t i = 1; i < f.samples.size(); ++i) {
    const LogSample& s = f.samples[i];
    const double t = s.time_us * 1e-6;
    EXPECT_EQ(s.nav_state,
              t < 0.5 ? static_cast<int>(NavState::AutoLoiter) : static_cast<int>(NavState::Posctl))
        << "t = " << t;
    // Horizontal acceleration over 0.1 s (the logged truth, every 10 ms).
    if (i >= 10) {
      const LogSample& p = f.samples[i - 10];
      const double dt = (s.time_us - p.time_us) * 1e-6;
      a_peak = std::max(
          a_peak, std::hypot(s.velocity[0] - p.velocity[0], s.velocity[1] - p.velocity[1]) / dt);
    }
    if (t >= 6.0 && t < 8.0) v_end = std::max(v_end, std::fabs(s.velocity[0]));
    if (t <= 8.0) x_centre = s.position[0];
    if (t > 8.0) x_stop = std::max(x_stop, s.position[0]);
  }
  EXPECT_NEAR(v_end, v_man, 0.05 * v_man);
  EXPECT_LE(a_peak, 1.05 * a_max);
  // Braking from v_man with a_max and j_max: the acceleration ramps up and down in a_max / j_max
  // each, so the time is v / a + a / j and the speed falls symmetric about its middle.
  const double t_brake = v_man / a_max + a_max / j_max;
  const double d_brake = 0.5 * v_man * t_brake;
  // Allowed on top: 0.1 s at full speed (the 50 Hz sticks and position loop, the cascade's lag).
  EXPECT_LE(x_stop - x_centre, d_brake + 0.1 * v_man) << "limits' distance " << d_brake;
  EXPECT_GT(x_stop - x_centre, 0.8 * d_brake);
  // Then it holds still where the braking trajectory ended.
  const LogSample& last = f.samples.back();
  const LogSample& before = f.samples[f.samples.size() - 201];  // 2 s earlier
  EXPECT_LT(hspeed(last), 0.05);
  EXPECT_NEAR(last.position[0], before.position[0], 0.05);
  EXPECT_NEAR(last.position[0], x_centre + d_brake, 0.1 * v_man);
  EXPECT_NEAR(last.position[2], -5.0, 0.2);  // altitude held throughout
}

TEST(PositionMode, ZeroTiltMovesSidewaysLevel) {
  const Flight f = fly(parse(hovering("FA_ATT_MODE: 2, MPC_VEL_MANUAL: 3",
                                      "duration_s: 12\n"
                                      "mode_changes: [{time_s: 0.5, mode: posctl}]\n"
                                      "sticks:\n"
                                      "  - {time_s: 0}\n"
                                      "  - {time_s: 1, roll: 1}\n"
                                      "  - {time_s: 8}\n")));
  double v_max = 0.0, rp_max = 0.0;
  for (const auto& s : f.samples) {
    v_max = std::max(v_max, s.velocity[1]);
    const auto [roll, pitch] = rollPitchDeg(s);
    rp_max = std::max({rp_max, std::fabs(roll), std::fabs(pitch)});
  }
  EXPECT_NEAR(v_max, 3.0, 0.15);  // east, sideways (heading north)
  EXPECT_LT(rp_max, 1.0);
}

// ---- Offboard -----------------------------------------------------------------------------------

namespace {

// A circle of radius r [m] at angular rate w [rad/s] (one lap in 2 pi / w s) about (0, 0, -5), as
// an offboard time line at 50 Hz with velocity and acceleration feed-forward, from t0 to t1, then
// the stream lost.
std::string circle(double r, double w, double t0, double t1) {
  std::ostringstream o;
  o << "offboard:\n  rate_hz: 50\n  setpoints:\n";
  o << "    - {time_s: 0, position: [" << r << ", 0, -5]}\n";
  for (double t = t0; t < t1; t += 0.02) {
    const double a = w * (t - t0);
    o << "    - {time_s: " << t << ", position: [" << r * std::cos(a) << ", " << r * std::sin(a)
      << ", -5], velocity: [" << -r * w * std::sin(a) << ", " << r * w * std::cos(a)
      << ", 0], acceleration: [" << -r * w * w * std::cos(a) << ", " << -r * w * w * std::sin(a)
      << ", 0]}\n";
  }
  o << "    - {time_s: " << t1 << ", lost: true}\n";
  return o.str();
}

}  // namespace

TEST(Offboard, FollowsACircleThenStreamLossHoldsThenLands) {
  // 1 rad/s on 1.5 m: 1.5 m/s and 1.5 m/s^2 centripetal. (A 1 Hz circle asks 39.5 m/s^2 per metre
  // of radius, more than the tilt limit gives for any radius the 0.3 m tolerance can resolve.)
  const double r = 1.5, w = 1.0, t0 = 4.0, t1 = 4.0 + 2.0 * 3.14159265358979 * 2.0;  // two laps
  const float loss_t = param(fullact::ParamId::COM_OF_LOSS_T);
  const float fail_t = param(fullact::ParamId::COM_FAIL_ACT_T);
  const Flight f = fly(parse(hovering("FA_ATT_MODE: 0",
                                      "duration_s: 45\n"
                                      "mode_changes: [{time_s: 1, mode: "
                                      "offboard}]\n" +
                                          circle(r, w, t0, t1))));
  ASSERT_TRUE(f.result.notes.empty()) << f.result.notes.front();
  double worst = 0.0;
  for (const auto& s : f.samples) {
    const double t = s.time_us * 1e-6;
    // The second lap: the first starts with a jump to 1.5 m/s and lets the integrator settle.
    if (t < t0 + 2.0 * 3.14159265358979 / w || t > t1) continue;
    const double a = w * (t - t0);
    worst = std::max(worst,
                     std::hypot(s.position[0] - r * std::cos(a), s.position[1] - r * std::sin(a)));
  }
  EXPECT_LT(worst, 0.3);
  const double hold = firstInMode(f, NavState::AutoLoiter, 1.5);
  const double land = firstInMode(f, NavState::AutoLand, 1.5);
  EXPECT_NEAR(hold, t1 + loss_t, 0.05);
  EXPECT_NEAR(land, t1 + loss_t + fail_t, 0.05);
  EXPECT_FALSE(f.samples.back().flying);  // landed and disarmed
  EXPECT_GT(f.samples.back().position[2], -0.2);
}

// ---- failsafes and refusals ---------------------------------------------------------------------

TEST(Failsafes, ManualControlLossInPositionModeHoldsThenLands) {
  const float loss_t = param(fullact::ParamId::COM_RC_LOSS_T);
  const float fail_t = param(fullact::ParamId::COM_FAIL_ACT_T);
  const Flight f = fly(parse(hovering("FA_ATT_MODE: 1",
                                      "duration_s: 25\n"
                                      "mode_changes: [{time_s: 0.5, mode: posctl}]\n"
                                      "sticks:\n"
                                      "  - {time_s: 0}\n"
                                      "  - {time_s: 1, pitch: 0.5}\n"
                                      "  - {time_s: 3, lost: true}\n")));
  const double hold = firstInMode(f, NavState::AutoLoiter, 1.0);
  const double land = firstInMode(f, NavState::AutoLand, 1.0);
  EXPECT_NEAR(hold, 3.0 + loss_t, 0.05);
  EXPECT_NEAR(land, 3.0 + loss_t + fail_t, 0.05);
  // Hold stops it: no more than the braking distance past where the link was lost.
  double x_lost = 0.0, x_max = 0.0;
  for (const auto& s : f.samples) {
    if (s.time_us <= 3'000'000) x_lost = s.position[0];
    x_max = std::max(x_max, s.position[0]);
  }
  EXPECT_LT(x_max - x_lost, 10.0);
  EXPECT_FALSE(f.samples.back().flying);
}

TEST(Refusals, ModesWithoutWhatTheyNeedAreRefusedWithAReason) {
  const Flight f = fly(parse(hovering("FA_ATT_MODE: 0",
                                      "duration_s: 3\n"
                                      "mode_changes:\n"
                                      "  - {time_s: 0.5, mode: offboard}\n"
                                      "  - {time_s: 1.0, mode: mission}\n"
                                      "  - {time_s: 1.5, mode: posctl}\n"
                                      "  - {time_s: 2.0, mode: acro}\n")));
  ASSERT_EQ(f.result.notes.size(), 4u);
  EXPECT_NE(f.result.notes[0].find("offboard"), std::string::npos) << f.result.notes[0];
  EXPECT_NE(f.result.notes[1].find("mission"), std::string::npos) << f.result.notes[1];
  EXPECT_NE(f.result.notes[2].find("manual"), std::string::npos) << f.result.notes[2];
  for (const auto& s : f.samples) {
    EXPECT_EQ(s.nav_state, static_cast<int>(NavState::AutoLoiter));  // never left Hold
  }
  EXPECT_LT(std::hypot(f.samples.back().position[0], f.samples.back().position[1]), 0.05);
}

TEST(Refusals, ScenarioKeysAreChecked) {
  Scenario sc;
  std::string error;
  EXPECT_FALSE(
      parseScenario("mode_changes: [{time_s: 1, mode: sport}]\n", "bad.yaml", "", sc, error));
  EXPECT_NE(error.find("mode_changes[0].mode"), std::string::npos) << error;
  EXPECT_FALSE(parseScenario("sticks: [{time_s: 1, roll: 2}]\n", "bad.yaml", "", sc, error));
  EXPECT_NE(error.find("sticks[0].roll"), std::string::npos) << error;
  EXPECT_FALSE(parseScenario("offboard: {rate_hz: 10}\n", "bad.yaml", "", sc, error));
  EXPECT_NE(error.find("offboard.setpoints"), std::string::npos) << error;
  EXPECT_FALSE(parseScenario("mission: true\nwaypoints: {points: [[0, 0, -1, 0, 5, 5]]}\n",
                             "bad.yaml", "", sc, error));
  EXPECT_NE(error.find("attitude"), std::string::npos) << error;
}

// ---- every strategy in every kind of mode -------------------------------------------------------

TEST(EveryStrategy, FliesPositionModeAndOffboard) {
  for (int mode = 0; mode <= 5; ++mode) {
    SCOPED_TRACE("FA_ATT_MODE " + std::to_string(mode));
    const Flight f = fly(parse(hovering("MPC_VEL_MANUAL: 5, FA_ATT_MODE: " + std::to_string(mode),
                                        "duration_s: 30\n"
                                        "mode_changes:\n"
                                        "  - {time_s: 0.5, mode: posctl}\n"
                                        "  - {time_s: 10, mode: offboard}\n"
                                        "sticks:\n"
                                        "  - {time_s: 0}\n"
                                        "  - {time_s: 1, roll: 1}\n"
                                        "  - {time_s: 5}\n"
                                        "offboard:\n"
                                        "  setpoints: [{time_s: 9, position: [1, 1, -4]}]\n")));
    ASSERT_TRUE(f.result.notes.empty()) << f.result.notes.front();
    double v_east = 0.0;
    for (const auto& s : f.samples) {
      if (s.time_us < 10'000'000) v_east = std::max(v_east, s.velocity[1]);
      if (s.time_us > 9'500'000 && s.time_us < 10'000'000) {
        // Braked from 5 m/s (the strategies that bound the lateral thrust come back to the point
        // where the braking trajectory ended more slowly).
        EXPECT_LT(hspeed(s), 0.3) << "t = " << s.time_us * 1e-6;
        EXPECT_EQ(s.nav_state, static_cast<int>(NavState::Posctl));
      }
    }
    EXPECT_NEAR(v_east, 5.0, 0.25);  // the stick moved it at MPC_VEL_MANUAL
    const LogSample& last = f.samples.back();
    EXPECT_EQ(last.nav_state, static_cast<int>(NavState::Offboard));
    EXPECT_LT(std::hypot(last.position[0] - 1.0, last.position[1] - 1.0), 0.1);
    EXPECT_NEAR(last.position[2], -4.0, 0.1);
  }
}

// A mission from the ground: the takeoff item the scenario's takeoff_alt_m makes, a waypoint, the
// landing item of land_at_end; it ends disarmed on the ground below the waypoint.
TEST(MissionFromTheGround, TakesOffFliesLandsAndDisarms) {
  const Flight f =
      fly(parse("airframe: ../../airframes/paper_hexa.params\n"
                "duration_s: 30\n"
                "takeoff_alt_m: 3\n"
                "land_at_end: true\n"
                "mission: true\n"
                "waypoints: {acceptance_m: 0.3, hold_s: 1, points: [[3, 0, -3, 0]]}\n"));
  const auto& reached = f.result.summary.waypointReachedS();
  ASSERT_EQ(reached.size(), 1u);
  EXPECT_TRUE(reached[0].has_value());
  double z_min = 0.0;
  for (const auto& s : f.samples) z_min = std::min(z_min, s.position[2]);
  EXPECT_NEAR(z_min, -3.0, 0.2);
  const LogSample& last = f.samples.back();
  EXPECT_FALSE(last.flying);
  EXPECT_NEAR(last.position[0], 3.0, 0.2);
  EXPECT_GT(last.position[2], -0.1);
}
