// Commander: every command from every state (allowed or refused with a reason), and the setpoint
// each state flies.
#include <gtest/gtest.h>

#include <string>

#include "fullact/commander/Commander.hpp"

using namespace fullact;

namespace {

VehicleState at(const Vec3& p, float yaw = 0.f) {
  VehicleState s;
  s.position = p;
  s.attitude = quatFromYaw(yaw);
  return s;
}

// A commander driven into `target` through allowed transitions.
Commander inState(FlightState target) {
  Commander c;
  if (target == FlightState::Disarmed) return c;
  EXPECT_TRUE(c.arm());
  if (target == FlightState::Takeoff) {
    EXPECT_TRUE(c.takeoff());
  }
  if (target == FlightState::Flying) {
    EXPECT_TRUE(c.startInAir(at(Vec3(0.f, 0.f, -2.f))));
  }
  if (target == FlightState::Landing) {
    EXPECT_TRUE(c.startInAir(at(Vec3(0.f, 0.f, -2.f))));
    EXPECT_TRUE(c.land());
  }
  EXPECT_EQ(c.state(), target);
  return c;
}

constexpr FlightState kStates[] = {FlightState::Disarmed, FlightState::Armed, FlightState::Takeoff,
                                   FlightState::Flying, FlightState::Landing};

}  // namespace

TEST(Commander, EveryCommandFromEveryState) {
  struct Row {
    const char* command;
    FlightState from;
    bool allowed;
    FlightState to;
  };
  const Row table[] = {
      {"arm", FlightState::Disarmed, true, FlightState::Armed},
      {"arm", FlightState::Armed, false, FlightState::Armed},
      {"arm", FlightState::Takeoff, false, FlightState::Takeoff},
      {"arm", FlightState::Flying, false, FlightState::Flying},
      {"arm", FlightState::Landing, false, FlightState::Landing},
      {"takeoff", FlightState::Disarmed, false, FlightState::Disarmed},
      {"takeoff", FlightState::Armed, true, FlightState::Takeoff},
      {"takeoff", FlightState::Takeoff, false, FlightState::Takeoff},
      {"takeoff", FlightState::Flying, false, FlightState::Flying},
      {"takeoff", FlightState::Landing, false, FlightState::Landing},
      {"land", FlightState::Disarmed, false, FlightState::Disarmed},
      {"land", FlightState::Armed, false, FlightState::Armed},
      {"land", FlightState::Takeoff, true, FlightState::Landing},
      {"land", FlightState::Flying, true, FlightState::Landing},
      {"land", FlightState::Landing, false, FlightState::Landing},
      {"start_in_air", FlightState::Disarmed, false, FlightState::Disarmed},
      {"start_in_air", FlightState::Armed, true, FlightState::Flying},
      {"start_in_air", FlightState::Takeoff, false, FlightState::Takeoff},
      {"start_in_air", FlightState::Flying, false, FlightState::Flying},
      {"start_in_air", FlightState::Landing, false, FlightState::Landing},
  };
  for (const Row& row : table) {
    Commander c = inState(row.from);
    const std::string cmd = row.command;
    Result r = Result::success();
    if (cmd == "arm") r = c.arm();
    if (cmd == "takeoff") r = c.takeoff();
    if (cmd == "land") r = c.land();
    if (cmd == "start_in_air") r = c.startInAir(at(Vec3(1.f, 2.f, -3.f)));
    EXPECT_EQ(r.ok, row.allowed) << cmd << " from " << toString(row.from);
    EXPECT_EQ(c.state(), row.to) << cmd << " from " << toString(row.from);
    if (!r) {
      EXPECT_NE(std::string(r.message).find("refused"), std::string::npos) << r.message;
    }
  }
  for (FlightState s : kStates) {  // disarm is always allowed
    Commander c = inState(s);
    c.disarm();
    EXPECT_EQ(c.state(), FlightState::Disarmed) << toString(s);
  }
}

TEST(Commander, StartInAirRefusesANonFiniteState) {
  Commander c;
  ASSERT_TRUE(c.arm());
  VehicleState s = at(Vec3(0.f, 0.f, -1.f));
  s.velocity.x() = kNaN;
  EXPECT_FALSE(c.startInAir(s));
  s = at(Vec3(0.f, 0.f, -1.f));
  s.attitude = Quat(2.f, 0.f, 0.f, 0.f);  // not a unit quaternion
  EXPECT_FALSE(c.startInAir(s));
  EXPECT_EQ(c.state(), FlightState::Armed);
}

TEST(Commander, FlyingHoldsUntilASetpointArrivesThenFliesIt) {
  Commander c = inState(FlightState::Armed);
  ASSERT_TRUE(c.startInAir(at(Vec3(1.f, 2.f, -3.f), 0.5f)));
  TrajectorySetpoint sp = c.update(0.02f, at(Vec3(5.f, 5.f, -5.f)), 0.f);
  EXPECT_TRUE(sp.position.isApprox(Vec3(1.f, 2.f, -3.f)));
  EXPECT_FLOAT_EQ(sp.yaw, 0.5f);
  EXPECT_FALSE(c.flyingUserPose());
  TrajectorySetpoint user;
  user.velocity = Vec3(1.f, 0.f, 0.f);
  user.attitude = quatFromEuler(0.1f, 0.f, 0.f);
  c.setSetpoint(user);
  sp = c.update(0.02f, at(Vec3::Zero()), 0.f);
  EXPECT_TRUE(sp.position.hasNaN());
  EXPECT_FLOAT_EQ(sp.velocity.x(), 1.f);
  EXPECT_TRUE(c.flyingUserPose());
}

TEST(Commander, TakeoffClimbsFromWhereItStartsThenFlies) {
  Commander c = inState(FlightState::Takeoff);
  const float alt = c.params().takeoff.altitude;
  TrajectorySetpoint sp = c.update(0.02f, at(Vec3(1.f, 1.f, 0.f), 0.3f), 0.3f);
  EXPECT_LT(sp.velocity.z(), 10.f);
  EXPECT_TRUE(std::isnan(sp.position.z()));
  EXPECT_EQ(c.state(), FlightState::Takeoff);
  sp = c.update(0.02f, at(Vec3(1.f, 1.f, -alt)), 0.f);
  EXPECT_EQ(c.state(), FlightState::Flying);
  EXPECT_TRUE(sp.position.isApprox(Vec3(1.f, 1.f, -alt)));
  EXPECT_FLOAT_EQ(sp.yaw, 0.3f);  // the heading at the start of the takeoff
  EXPECT_TRUE(c.inAir());
}

TEST(Commander, LandingDescendsAtLandSpeedAndDisarmsWhenLanded) {
  Commander c = inState(FlightState::Landing);
  const TrajectorySetpoint sp = c.update(0.02f, at(Vec3(4.f, -1.f, -2.f), 1.f), 1.f);
  EXPECT_FLOAT_EQ(sp.position.x(), 4.f);
  EXPECT_FLOAT_EQ(sp.position.y(), -1.f);
  EXPECT_TRUE(std::isnan(sp.position.z()));
  EXPECT_FLOAT_EQ(sp.velocity.z(), c.params().land_speed);
  EXPECT_FLOAT_EQ(sp.yaw, 1.f);
  const float trigger = c.params().land_detector.trigger_time;
  int steps = 0;
  while (!c.checkLanded(0.02f, Vec3::Zero(), -0.1f) && steps < 1000) ++steps;
  EXPECT_NEAR(0.02f * static_cast<float>(steps + 1), trigger, 0.021f);
  EXPECT_EQ(c.state(), FlightState::Disarmed);
  EXPECT_FALSE(c.checkLanded(0.02f, Vec3::Zero(), -0.1f));  // only while landing
}

TEST(Commander, RefusesBadParametersAsAWhole) {
  Commander c;
  CommanderParams p;
  p.land_speed = 0.f;
  EXPECT_FALSE(c.setParams(p));
  p = CommanderParams{};
  p.takeoff.speed = -1.f;
  EXPECT_FALSE(c.setParams(p));
  p = CommanderParams{};
  p.land_detector.hover_thrust = 2.f;
  EXPECT_FALSE(c.setParams(p));
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_LAND_SPEED, 1.2f));
  ASSERT_TRUE(configure(c, store));
  EXPECT_FLOAT_EQ(c.params().land_speed, 1.2f);
}
