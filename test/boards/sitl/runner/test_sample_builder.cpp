// One log tick (boards/sitl/runner/SampleBuilder): every LogSample field from a hand-made plant
// truth and controller output.
#include <gtest/gtest.h>

#include <cmath>

#include "SampleBuilder.hpp"

using namespace fullact::sitl;
using fullact::FlightControllerOutput;
using fullact::FlightState;
using fullact::sim::Quatd;
using fullact::sim::Vec3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

PlantTruth rolled(double roll) {
  PlantTruth t;
  t.state.position = Vec3d(1, 2, -3);
  t.state.velocity = Vec3d(0.5, -0.25, 0.125);
  t.state.attitude = Quatd(Eigen::AngleAxisd(roll, Vec3d::UnitX()));
  t.state.rates = Vec3d(0.01, 0.02, 0.03);
  t.wind = Vec3d(4, 0, 0);
  t.contact_force = Vec3d(-12, 1, 0);
  return t;
}

FlightControllerOutput output() {
  FlightControllerOutput out;
  out.count = 6;
  for (int i = 0; i < 6; ++i) {
    out.u[static_cast<size_t>(i)] = 0.1f * static_cast<float>(i + 1);
  }
  out.attitude_sp.q = fullact::quatFromEuler(0.05f, -0.1f, 1.0f);
  out.attitude_sp.strategy = fullact::AttitudeStrategy::ZeroTilt;
  out.thrust_sp.strategy = fullact::ThrustStrategy::KeepDirection;
  out.thrust_sp.thrust_body = fullact::Vec3(0.1f, -0.2f, -0.5f);
  out.thrust_sp.lateral = 0.25f;
  out.thrust_sp.flags = fullact::kThrLateralBounded;
  out.torque_sp = fullact::Vec3(0.01f, 0.02f, -0.03f);
  out.thrust_ned = fullact::Vec3(0.2f, 0.0f, -0.6f);
  return out;
}

}  // namespace

TEST(SampleBuilder, TruthAndSetpointsGoToTheirFields) {
  ScenarioWaypoint w;
  w.position = {2, 6, -3};
  w.yaw_deg = 30;
  const LogSample s = buildLogSample(1'234'000, rolled(0.1), FlightState::Flying, output(), &w, 1);
  EXPECT_EQ(s.time_us, 1'234'000u);
  EXPECT_TRUE(s.flying);
  EXPECT_EQ(s.position, (std::array<double, 3>{1, 2, -3}));
  EXPECT_EQ(s.velocity, (std::array<double, 3>{0.5, -0.25, 0.125}));
  EXPECT_EQ(s.rates, (std::array<double, 3>{0.01, 0.02, 0.03}));
  EXPECT_NEAR(s.q[0], std::cos(0.05), 1e-15);  // (w, x, y, z)
  EXPECT_NEAR(s.q[1], std::sin(0.05), 1e-15);
  EXPECT_EQ(s.wind, (std::array<double, 3>{4, 0, 0}));
  EXPECT_EQ(s.contact_force, (std::array<double, 3>{-12, 1, 0}));

  // Rolled right by 0.1 rad: the body z axis leans toward East.
  EXPECT_NEAR(s.tilt, 0.1, 1e-12);
  EXPECT_NEAR(s.tilt_dir, kPi / 2, 1e-12);

  EXPECT_NEAR(s.roll_sp, 0.05, 1e-6);
  EXPECT_NEAR(s.pitch_sp, -0.1, 1e-6);
  EXPECT_NEAR(s.yaw_sp, 1.0, 1e-6);
  const fullact::Quat q_sp = fullact::quatFromEuler(0.05f, -0.1f, 1.0f);
  EXPECT_EQ(s.q_sp[0], q_sp.w());
  EXPECT_EQ(s.q_sp[3], q_sp.z());
  EXPECT_NEAR(s.tilt_sp, std::acos(std::cos(0.05) * std::cos(0.1)), 1e-6);
  EXPECT_EQ(s.thrust_sp_body[1], -0.2f);
  EXPECT_EQ(s.torque_sp[2], -0.03f);
  EXPECT_EQ(s.f_des[2], -0.6f);
  EXPECT_EQ(s.lat_thrust, 0.25f);
  EXPECT_TRUE(s.lat_bounded);
  EXPECT_EQ(s.att_strategy, 2);
  EXPECT_EQ(s.thr_strategy, 2);
  EXPECT_FALSE(s.saturated);

  EXPECT_EQ(s.motor_count, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(s.motors[static_cast<size_t>(i)], 0.1f * static_cast<float>(i + 1)) << i;
  }
  for (int i = 6; i < LogSample::kMaxMotors; ++i) {
    EXPECT_TRUE(std::isnan(s.motors[static_cast<size_t>(i)])) << i;  // unused outputs
  }

  EXPECT_EQ(s.pos_sp, w.position);
  EXPECT_NEAR(s.pos_sp_yaw, kPi / 6, 1e-15);
  EXPECT_EQ(s.waypoint_index, 1);
}

TEST(SampleBuilder, LevelNoTargetAndGroundStates) {
  const LogSample level =
      buildLogSample(0, rolled(0.0), FlightState::Armed, FlightControllerOutput{}, nullptr, -1);
  EXPECT_EQ(level.tilt, 0.0);
  EXPECT_EQ(level.tilt_dir, 0.0);  // no lean, no direction
  EXPECT_FALSE(level.flying);
  EXPECT_TRUE(std::isnan(level.pos_sp[0]));
  EXPECT_TRUE(std::isnan(level.pos_sp_yaw));
  EXPECT_EQ(level.waypoint_index, -1);
  EXPECT_EQ(level.motor_count, 0);
  EXPECT_TRUE(std::isnan(level.motors[0]));

  const FlightState states[] = {FlightState::Disarmed, FlightState::Armed, FlightState::Takeoff,
                                FlightState::Flying, FlightState::Landing};
  const bool flying[] = {false, false, true, true, true};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(buildLogSample(0, rolled(0.0), states[i], output(), nullptr, -1).flying, flying[i])
        << fullact::toString(states[i]);
  }
}

TEST(SampleBuilder, AnySaturatedAxisMarksTheSample) {
  for (size_t axis = 0; axis < 6; ++axis) {
    for (bool positive : {true, false}) {
      FlightControllerOutput out = output();
      (positive ? out.saturation_positive : out.saturation_negative)[axis] = true;
      EXPECT_TRUE(buildLogSample(0, rolled(0.0), FlightState::Flying, out, nullptr, -1).saturated)
          << axis << " " << positive;
    }
  }
}

TEST(SampleBuilder, TruthOfASimulatorIsItsStateAndWind) {
  fullact::sim::EnvironmentDesc env;
  env.wind.steady = Vec3d(3, -1, 0);
  fullact::sim::Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(fullact::sim::paperHexarotor(), env, 1e-3, why)) << why;
  fullact::sim::State x;
  x.position = Vec3d(1, 2, -5);
  x.velocity = Vec3d(0, 1, 0);
  sim.setState(x);
  const PlantTruth t = truthOf(sim);
  EXPECT_EQ(t.state.position, x.position);
  EXPECT_EQ(t.state.velocity, x.velocity);
  EXPECT_EQ(t.wind, env.wind.steady);  // no turbulence, no gusts
  EXPECT_EQ(t.contact_force, Vec3d::Zero());
}
