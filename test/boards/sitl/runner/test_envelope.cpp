// Flight envelope protection, flown closed loop on the shipped airframes through the runner: the
// feasibility guard against fly-aways on attitudes the airframe cannot hold, the anti-windup that
// never parks short, the bounded push against a wall, and the paper's behaviour with FA_GUARD 0
// (docs/strategies.md, "Feasibility guard"; docs/control.md, "Anti-windup", "Bounded push").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "SitlRunner.hpp"
#include "flights.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/control_allocation/ActuatorEffectivenessRotors.hpp"
#include "param_file.hpp"

using namespace fullact::sitl;
using fullact::sitl::test::Flight;
using fullact::sitl::test::fly;

namespace {

Scenario scenario(const std::string& yaml) { return test::inlineScenario(yaml); }

}  // namespace

namespace {

constexpr double kRadToDeg = 57.29577951308232;

double hspeed(const LogSample& s) { return std::hypot(s.velocity[0], s.velocity[1]); }
double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}
double seconds(const LogSample& s) { return static_cast<double>(s.time_us) * 1e-6; }

void expectAllReached(const Flight& f) {
  const auto& wp = f.result.summary.waypointReachedS();
  for (size_t i = 0; i < wp.size(); ++i) {
    EXPECT_TRUE(wp[i].has_value()) << "waypoint " << i << " never reached";
  }
}

// Hold the origin for 5 s, then a 2 m step north, on the paper hexarotor in calm air.
const char* kHoldThenStep = R"(
name: hold_then_step
airframe: ../../airframes/paper_hexa.params
duration_s: 20
initial: {position: [0, 0, -3], in_air: true}
waypoints:
  acceptance_m: 0.3
  hold_s: 5
  points:
    - [0, 0, -3, 0, ROLL, 0]
    - [2, 0, -3, 0, ROLL, 0]
)";

std::string holdThenStep(double roll_deg) {
  std::string s = kHoldThenStep;
  for (size_t at; (at = s.find("ROLL")) != std::string::npos;) {
    s.replace(at, 4, std::to_string(roll_deg));
  }
  return s;
}

struct EnvelopeCase {
  const char* name;
  std::vector<std::pair<std::string, double>> parameters;
  double roll_deg;  // of the waypoints' attitude (full-pose)
};

const EnvelopeCase kBeyondHover[] = {
    {"fixed-tilt 25 deg", {{"FA_ATT_MODE", 3}, {"FA_TILT_ANG", 25}}, 0},
    {"fixed-attitude roll 22 deg", {{"FA_ATT_MODE", 4}, {"FA_ROLL", 22}}, 0},
    {"full-pose roll 35 deg", {{"FA_ATT_MODE", 5}}, 35},
};

}  // namespace

// The paper hexarotor holds about 15 deg of lean at hover; each attitude here is beyond that. With
// the guard the vehicle holds its point within 1 m, steps 2 m without overshooting it by 1 m, never
// exceeds MPC_XY_VEL_MAX and reaches both waypoints.
TEST(FeasibilityGuard, AttitudesBeyondTheHoverEnvelopeDoNotFlyAway) {
  for (const EnvelopeCase& c : kBeyondHover) {
    SCOPED_TRACE(c.name);
    const Flight f = fly(scenario(holdThenStep(c.roll_deg)), c.parameters);
    double hold_err = 0, overshoot = 0, cross = 0, vmax = 0;
    for (const LogSample& s : f.samples) {
      vmax = std::max(vmax, hspeed(s));
      if (seconds(s) < 5.0) {
        hold_err = std::max(hold_err, dist(s.position, {0, 0, -3}));
      } else {
        overshoot = std::max(overshoot, s.position[0] - 2.0);
        cross = std::max(cross, std::hypot(s.position[1], s.position[2] + 3.0));
      }
    }
    EXPECT_LT(hold_err, 1.0);
    EXPECT_LT(overshoot, 1.0);
    EXPECT_LT(cross, 1.0);
    EXPECT_LE(vmax, 12.0);  // MPC_XY_VEL_MAX
    expectAllReached(f);
    EXPECT_GT(f.result.summary.guardFraction(), 0.5);  // it was the guard that held it
    EXPECT_LT(dist(f.samples.back().position, {2, 0, -3}), 0.3);
  }
}

// The same flights with FA_GUARD 0 keep the prescribed attitude: the vehicle flies away, which is
// why the guard exists.
TEST(FeasibilityGuard, WithoutItTheSameAttitudesFlyAway) {
  for (const EnvelopeCase& c : kBeyondHover) {
    SCOPED_TRACE(c.name);
    auto params = c.parameters;
    params.push_back({"FA_GUARD", 0});
    const Flight f = fly(scenario(holdThenStep(c.roll_deg)), params);
    EXPECT_GT(dist(f.samples.back().position, {2, 0, -3}), 20.0);
    EXPECT_EQ(f.result.summary.guardFraction(), 0.0);
  }
}

namespace {

// Zero-tilt on the paper hexarotor in a side wind that rises and falls over 40 s (1 - cos), its
// peak drag (SIH_KDV 2.5 N/(m/s) times the peak) beyond or within the lateral authority.
std::string sideWind(double peak_mps) {
  return R"(
name: side_wind
airframe: ../../airframes/paper_hexa.params
duration_s: 40
initial: {position: [0, 0, -3], in_air: true}
parameters: {FA_ATT_MODE: 2, SIH_KDV: 2.5}
wind:
  gusts:
    - {start_s: 0, duration_s: 40, peak_mps: [0, )" +
         std::to_string(peak_mps) + R"(, 0]}
waypoints:
  points:
    - [0, 0, -3, 0]
)";
}

}  // namespace

// 25 N of drag at the peak, beyond the 18.5-22.3 N the airframe pushes sideways: the guard tilts
// zero-tilt by the least angle the table allows (minimum-tilt's angle for the same thrust, within
// 2 deg) and the vehicle holds its point within 1 m.
TEST(FeasibilityGuard, ZeroTiltTiltsByTheLeastAngleInAWindBeyondItsAuthority) {
  const Flight f = fly(scenario(sideWind(10.0)));
  fullact::ParameterStore store;
  ASSERT_TRUE(fullact::board::loadParamFile(
                  store, std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params")
                  .ok);
  fullact::ActuatorEffectivenessRotors airframe;
  ASSERT_TRUE(airframe.load(store));
  fullact::AttitudeSetpointParams min_tilt;
  min_tilt.strategy = fullact::AttitudeStrategy::MinimumTilt;
  double hold_err = 0, worst_tilt_gap = 0;
  int compared = 0;
  for (const LogSample& s : f.samples) {
    hold_err = std::max(hold_err, dist(s.position, {0, 0, -3}));
    // Near the peak, steady: the tilt the guard holds against minimum-tilt's for the thrust flown.
    if (seconds(s) > 18.0 && seconds(s) < 22.0) {
      fullact::AttitudeSetpointInput in;
      in.thrust_ned = fullact::Vec3(static_cast<float>(s.f_des[0]), static_cast<float>(s.f_des[1]),
                                    static_cast<float>(s.f_des[2]));
      in.yaw = static_cast<float>(s.yaw_sp);
      const fullact::Quat q =
          fullact::AttitudeSetpointGenerator::target(min_tilt, in, &airframe.lateralLimit());
      worst_tilt_gap =
          std::max(worst_tilt_gap, std::fabs(s.tilt - fullact::tiltOf(q).angle) * kRadToDeg);
      ++compared;
    }
  }
  EXPECT_LT(hold_err, 1.0);
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst_tilt_gap, 2.0);
  EXPECT_GT(f.result.summary.maxTiltDeg(), 3.0);  // it did have to tilt
}

// 12.5 N at the peak is within the authority: zero-tilt stays level within 1 deg, as without guard.
TEST(FeasibilityGuard, ZeroTiltStaysLevelInAWindWithinItsAuthority) {
  const Flight f = fly(scenario(sideWind(5.0)));
  EXPECT_LT(f.result.summary.maxTiltDeg(), 1.0);
  EXPECT_EQ(f.result.summary.guardFraction(), 0.0);
  double hold_err = 0;
  for (const LogSample& s : f.samples) {
    hold_err = std::max(hold_err, dist(s.position, {0, 0, -3}));
  }
  EXPECT_LT(hold_err, 1.0);
}

namespace {

// The paper's two waypoints from the origin, 3 s hold, final distance asserted against 0.3 m.
std::string paperWaypoints(const std::string& airframe, const std::string& extra) {
  return R"(
name: paper_waypoints_degraded
airframe: ../../airframes/)" +
         airframe + R"(
duration_s: 30
initial: {position: [0, 0, 0], in_air: true}
)" + extra +
         R"(
waypoints:
  acceptance_m: 0.3
  hold_s: 3
  points:
    - [2, 2, -4, 0]
    - [2, 6, -3, 30]
)";
}

}  // namespace

// The tilted quad is underactuated and flies full-tilt: what the allocation cannot give sideways
// while the attitude catches up is not saturation, so the integrator does its job and the vehicle
// arrives (it parked 2.1 m short when every shortfall counted).
TEST(AntiWindup, TheTiltedQuadReachesBothPaperWaypoints) {
  const Flight f = fly(scenario(paperWaypoints("quad_tilt.params", "")));
  expectAllReached(f);
  EXPECT_LT(dist(f.samples.back().position, {2, 6, -3}), 0.3);
}

// One rotor at half thrust (undetected): the lateral table overestimates what is left, so the
// strategies must keep asking until the vehicle gets there, tilting as they need.
TEST(AntiWindup, APaperHexaWithARotorAtHalfThrustReachesEveryWaypoint) {
  for (int mode : {0, 1, 2}) {
    SCOPED_TRACE("FA_ATT_MODE " + std::to_string(mode));
    const Flight f =
        fly(scenario(paperWaypoints("paper_hexa.params",
                                    "failures: [{rotor: 0, time_s: 0, efficiency: 0.5}]")),
            {{"FA_ATT_MODE", mode}});
    expectAllReached(f);
    EXPECT_LT(dist(f.samples.back().position, {2, 6, -3}), 0.3);
  }
}

namespace {

// Minimum-tilt toward a wall at x = 3 m with its setpoint `beyond` metres behind the surface for
// 15 s, then back to 1.5 m.
std::string wallPush(double beyond) {
  return R"(
name: wall_push
airframe: ../../airframes/paper_hexa.params
duration_s: 30
initial: {position: [0, 0, -2], in_air: true}
parameters: {FA_ATT_MODE: 1}
walls: [{point: [3, 0, 0], normal: [-1, 0, 0], stiffness_npm: 2000, damping_nspm: 100, friction: 0.3}]
waypoints:
  acceptance_m: 0.15
  hold_s: 3
  points:
    - [2.0, 0, -2, 0]
    - {at: [)" +
         std::to_string(3.0 + beyond) +
         R"(, 0, -2, 0], timeout_s: 15}
    - {at: [1.5, 0, -2, 0], hold_s: 5}
)";
}

}  // namespace

// Pressing on the wall makes no progress, so the push is held to what minimum-tilt gives level:
// the tilt stays under 30 deg, the vehicle never inverts, the contact force settles, and it leaves
// within 3 s of being told to. Without the bound it leaned into the wall until the contact's moment
// exceeded its pitch authority and it turned over.
TEST(BoundedPush, MinimumTiltPushingOnAWallNeverFlips) {
  for (double beyond : {1.0, 3.0}) {
    for (int method : {1, 2}) {
      SCOPED_TRACE("beyond " + std::to_string(beyond) + " m, FA_THR_MODE " +
                   std::to_string(method));
      const Flight f = fly(scenario(wallPush(beyond)), {{"FA_THR_MODE", method}});
      double max_tilt = 0, late_min = 1e9, late_max = 0, leave_start = -1, left_at = -1;
      for (const LogSample& s : f.samples) {
        const double t = seconds(s);
        max_tilt = std::max(max_tilt, s.tilt * kRadToDeg);
        const double contact = std::hypot(s.contact_force[0], s.contact_force[1]);
        if (s.waypoint_index == 1 && t > 15.0) {  // the push's last seconds
          late_min = std::min(late_min, contact);
          late_max = std::max(late_max, contact);
        }
        if (s.waypoint_index == 2 && leave_start < 0) {
          leave_start = t;
        }
        if (leave_start >= 0 && left_at < 0 && contact == 0.0 && s.position[0] < 2.3) {
          left_at = t;
        }
      }
      EXPECT_LT(max_tilt, 30.0);
      EXPECT_GT(late_min, 5.0);             // still pushing ...
      EXPECT_LT(late_max - late_min, 5.0);  // ... with a settled force
      ASSERT_GT(leave_start, 0.0);
      ASSERT_GT(left_at, 0.0);
      EXPECT_LT(left_at - leave_start, 3.0);
      EXPECT_GT(f.result.summary.pushLimitedFraction(), 0.2);
    }
  }
}
