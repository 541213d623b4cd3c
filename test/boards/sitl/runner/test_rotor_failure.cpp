// Rotor failures on the paper hexarotor, flown closed loop through the runner: the failure flight
// (FA_FAIL_MODE 1) with the failure detected, the plain removal (FA_FAIL_MODE 0), and the
// undetected failure (docs/control.md, "Rotor failures", where the figures pinned here are).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "SitlRunner.hpp"
#include "flights.hpp"

using namespace fullact::sitl;
using fullact::sitl::test::Flight;
using fullact::sitl::test::fly;

namespace {

constexpr double kPi = 3.14159265358979323846;

double seconds(const LogSample& s) { return static_cast<double>(s.time_us) * 1e-6; }

double yawOf(const LogSample& s) {
  const auto& q = s.q;
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

// The paper hexarotor holding (0, 0, -3) in minimum-tilt; the rotors in `rotors` die at 5 s; it
// lands at the end (25 s).
Scenario rotorFailure(const std::vector<int>& rotors, bool detected) {
  std::string failures;
  for (int r : rotors) {
    failures += std::string(failures.empty() ? "" : ", ") + "{rotor: " + std::to_string(r) +
                ", time_s: 5, efficiency: 0, detected: " + (detected ? "true" : "false") + "}";
  }
  return test::inlineScenario(R"(
name: rotor_failure
airframe: ../../airframes/paper_hexa.params
duration_s: 30
initial: {position: [0, 0, -3], in_air: true}
parameters: {FA_ATT_MODE: 1}
waypoints:
  acceptance_m: 0.2
  hold_s: 20
  points:
    - [0, 0, -3, 0]
land_at_end: true
failures: [)" + failures + "]\n");
}

// What the tests assert on, from the failure to the landing command (5 to 24 s).
struct Outcome {
  double max_dist{0};      // [m] horizontal, from the held point
  double max_yaw_rate{0};  // [rad/s] |body z rate|
  double yaw_rate_7s{0};   // [rad/s] body z rate at 7 s and at 20 s
  double yaw_rate_20s{0};
  double heading_turn{0};  // [rad] heading change, unwrapped, 7 to 24 s
  bool landed{false};      // on the ground and disarmed at the end
};

Outcome outcome(const Flight& f) {
  Outcome o;
  double prev = 0.0;
  bool have_prev = false;
  for (const LogSample& s : f.samples) {
    const double t = seconds(s);
    if (t <= 5.0 || t >= 24.0) {
      continue;
    }
    o.max_dist = std::max(o.max_dist, std::hypot(s.position[0], s.position[1]));
    o.max_yaw_rate = std::max(o.max_yaw_rate, std::fabs(s.rates[2]));
    if (o.yaw_rate_7s == 0.0 && t >= 7.0) o.yaw_rate_7s = s.rates[2];
    if (o.yaw_rate_20s == 0.0 && t >= 20.0) o.yaw_rate_20s = s.rates[2];
    if (t >= 7.0) {
      const double y = yawOf(s);
      if (have_prev) o.heading_turn += std::remainder(y - prev, 2.0 * kPi);
      prev = y;
      have_prev = true;
    }
  }
  const LogSample& last = f.samples.back();
  o.landed = last.position[2] > -0.05 && std::all_of(last.motors.begin(), last.motors.begin() + 6,
                                                     [](double u) { return u == 0.0; });
  return o;
}

}  // namespace

// Undetected (the scenario default), the allocation keeps commanding the dead rotor: the
// hexarotor holds its point and lands on command, but its heading turns (measured: up to 9.9
// rad/s, 1.68 m). Pinned so a change in either direction is noticed.
TEST(RotorFailure, UndetectedTheHexaHoldsItsPointAndLandsWhileItsHeadingTurns) {
  const Outcome o = outcome(fly(rotorFailure({0}, false)));
  EXPECT_LT(o.max_dist, 2.0);
  EXPECT_GT(o.max_yaw_rate, 3.0);  // the heading is not held
  EXPECT_LT(o.max_yaw_rate, 15.0);
  EXPECT_TRUE(o.landed);
}

// Detected, the controller takes the rotor out after FA_FD_DELAY (0.1 s): commanded until then (at
// its limit, since it gives nothing), never after; the failure flight also stops the opposite
// rotor, which zero torque needs at 0.
TEST(RotorFailure, DetectedTheRotorLeavesTheAllocationAfterTheDelay) {
  for (int rotor : {0, 3}) {
    SCOPED_TRACE("rotor " + std::to_string(rotor));
    const Flight f = fly(rotorFailure({rotor}, true));
    bool commanded_before = false;
    for (const LogSample& s : f.samples) {
      const double t = seconds(s);
      const double u = s.motors[static_cast<size_t>(rotor)];
      if (t > 5.02 && t < 5.09 && u > 0.5) commanded_before = true;
      if (t > 5.102 && t < 24.0) {
        ASSERT_EQ(u, 0.0) << "t = " << t;
        ASSERT_EQ(s.motors[static_cast<size_t>((rotor + 3) % 6)], 0.0) << "t = " << t;
      }
    }
    EXPECT_TRUE(commanded_before);
  }
}

// The failure flight, any single rotor: the zero-torque axis tilted upright, the point held within
// 1 m and the yaw rate under 1 rad/s, then a landing on command. The heading is given up: the spin
// left by the failure transient (about 0.6 rad/s at 7 s) decays only through the airframe's
// rotational drag (SIH_KDW), so the heading turns about 410 deg between 7 and 24 s, to the side
// the stopped rotor's yaw torque would have opposed (rotors 0, 2, 4: negative yaw).
TEST(RotorFailure, DetectedAnySingleRotorHoldsItsPointWithBoundedYawRateAndLands) {
  for (int rotor = 0; rotor < 6; ++rotor) {
    SCOPED_TRACE("rotor " + std::to_string(rotor));
    const Outcome o = outcome(fly(rotorFailure({rotor}, true)));
    EXPECT_LT(o.max_dist, 1.0);
    EXPECT_LT(o.max_yaw_rate, 1.0);
    EXPECT_GT(std::fabs(o.yaw_rate_7s), 0.3);                              // a spin is left...
    EXPECT_LT(std::fabs(o.yaw_rate_20s), 0.5 * std::fabs(o.yaw_rate_7s));  // ...and decays
    const double sign = rotor % 2 == 0 ? -1.0 : 1.0;
    EXPECT_GT(sign * o.heading_turn, 300.0 * kPi / 180.0);
    EXPECT_LT(sign * o.heading_turn, 520.0 * kPi / 180.0);
    EXPECT_TRUE(o.landed);
  }
}

// Two opposite rotors (0 and 3) at once: their torques cancel, so the failure leaves no spin, and
// the four others hover with zero torque along the same tilted axis.
TEST(RotorFailure, DetectedTwoOppositeRotorsHoldTheirPointAndHeadingAndLand) {
  const Outcome o = outcome(fly(rotorFailure({0, 3}, true)));
  EXPECT_LT(o.max_dist, 1.0);
  EXPECT_LT(o.max_yaw_rate, 0.05);
  EXPECT_LT(std::fabs(o.heading_turn), 5.0 * kPi / 180.0);
  EXPECT_TRUE(o.landed);
}

// FA_FAIL_MODE 0 only removes the rotor: left underactuated, the allocation falls back to
// full-tilt along -z_B, where five rotors have no zero-torque thrust with their idle minimum, so it
// spins up and drifts (measured: 25.8 rad/s, 11.4 m), still landing. Kept to show why the failure
// flight exists.
TEST(RotorFailure, DetectedWithoutTheFailureFlightSpinsAndDrifts) {
  const Outcome o = outcome(fly(rotorFailure({0}, true), {{"FA_FAIL_MODE", 0.0}}));
  EXPECT_GT(o.max_dist, 5.0);
  EXPECT_GT(o.max_yaw_rate, 15.0);
  EXPECT_TRUE(o.landed);
}
