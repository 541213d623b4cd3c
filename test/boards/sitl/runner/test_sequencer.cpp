// The scenario sequencer (boards/sitl/runner/Sequencer): waypoint acceptance, hold and timeout,
// timed parameter changes, the landing at the end, and the waypoint setpoint, on hand-made time
// lines.
#include <gtest/gtest.h>

#include <cmath>

#include "Sequencer.hpp"

using namespace fullact::sitl;
using fullact::sim::Vec3d;

namespace {

ScenarioWaypoint point(double x, double y, double z, double yaw_deg, double acceptance, double hold,
                       double timeout = 0.0) {
  ScenarioWaypoint w;
  w.position = {x, y, z};
  w.yaw_deg = yaw_deg;
  w.acceptance_m = acceptance;
  w.hold_s = hold;
  w.timeout_s = timeout;
  return w;
}

ScenarioParamChange change(double t, const char* name, double value) {
  ScenarioParamChange c;
  c.time_s = t;
  c.name = name;
  c.value = value;
  return c;
}

}  // namespace

TEST(Sequencer, WaypointsWaitForFlightThenAcceptHoldAndMoveOn) {
  Sequencer seq;
  seq.setWaypoints({point(1, 0, -2, 0, 0.5, 2.0), point(1, 3, -2, 90, 0.5, 0.0)});
  const Vec3d far(0, 0, 0);
  const Vec3d at_first(1.0, 0.4, -2.0);  // 0.4 m from the first point

  // Not following setpoints yet (takeoff): nothing activates, the first point is the target.
  SequencerStep s = seq.update(0.0, at_first, false);
  EXPECT_EQ(s.activated, nullptr);
  EXPECT_EQ(s.reached, -1);
  EXPECT_EQ(seq.targetIndex(), 0);
  EXPECT_EQ(seq.index(), 0u);

  s = seq.update(1.0, far, true);
  ASSERT_EQ(s.activated, &seq.waypoints()[0]);  // sent once, at the first update in flight
  EXPECT_EQ(s.reached, -1);
  s = seq.update(1.5, far, true);
  EXPECT_EQ(s.activated, nullptr);

  s = seq.update(3.0, at_first, true);  // within 0.5 m: reached at 3.0 s
  EXPECT_EQ(s.reached, 0);
  s = seq.update(4.999, at_first, true);  // held 1.999 s of 2
  EXPECT_EQ(s.reached, -1);               // reported once
  EXPECT_EQ(seq.index(), 0u);
  s = seq.update(5.0, far, true);  // 2 s after reaching: held, even though it drifted away
  EXPECT_EQ(seq.index(), 1u);
  EXPECT_EQ(s.activated, nullptr);  // the next one activates at the next update
  s = seq.update(5.001, far, true);
  ASSERT_EQ(s.activated, &seq.waypoints()[1]);

  // Exactly on the acceptance radius is not inside it.
  s = seq.update(6.0, Vec3d(1.0, 2.5, -2.0), true);
  EXPECT_EQ(s.reached, -1);
  s = seq.update(6.5, Vec3d(1.0, 2.51, -2.0), true);
  EXPECT_EQ(s.reached, 1);  // hold 0: done at once
  EXPECT_TRUE(seq.done());
  EXPECT_EQ(seq.targetIndex(), 1);  // the last setpoint stays in force
  EXPECT_EQ(seq.target(), &seq.waypoints()[1]);
  s = seq.update(7.0, far, true);
  EXPECT_FALSE(s.land);  // land_at_end not set
}

TEST(Sequencer, TimeoutMovesOnFromAPointNeverReached) {
  Sequencer seq;
  seq.setWaypoints({point(5, 0, -2, 0, 0.3, 1.0, 4.0), point(0, 0, -2, 0, 0.3, 0.0)});
  const Vec3d wall(3, 0, -2);  // held back 2 m short
  ASSERT_NE(seq.update(2.0, wall, true).activated, nullptr);
  seq.update(5.999, wall, true);
  EXPECT_EQ(seq.index(), 0u);
  const SequencerStep s = seq.update(6.0, wall, true);  // 4 s after activation
  EXPECT_EQ(s.reached, -1);
  EXPECT_EQ(seq.index(), 1u);
  EXPECT_NE(seq.update(6.001, wall, true).activated, nullptr);
}

TEST(Sequencer, ParameterChangesFallDueInTimeOrderWhetherFlyingOrNot) {
  Sequencer seq;
  seq.setParameterChanges(
      {change(2.0, "B", 2), change(1.0, "A", 1), change(2.0, "C", 3), change(0.0, "Z", 0)});
  ASSERT_EQ(seq.parameterChanges().size(), 4u);
  EXPECT_EQ(seq.parameterChanges()[0].name, "Z");
  EXPECT_EQ(seq.parameterChanges()[1].name, "A");
  EXPECT_EQ(seq.parameterChanges()[2].name, "B");  // equal times keep their order
  EXPECT_EQ(seq.parameterChanges()[3].name, "C");

  SequencerStep s = seq.update(0.0, Vec3d::Zero(), false);
  EXPECT_EQ(s.changes_begin, 0u);
  EXPECT_EQ(s.changes_end, 1u);
  s = seq.update(0.5, Vec3d::Zero(), false);
  EXPECT_EQ(s.changes_begin, s.changes_end);  // none due
  s = seq.update(2.5, Vec3d::Zero(), true);   // A, B and C at once, each once
  EXPECT_EQ(s.changes_begin, 1u);
  EXPECT_EQ(s.changes_end, 4u);
  s = seq.update(9.0, Vec3d::Zero(), true);
  EXPECT_EQ(s.changes_begin, 4u);
  EXPECT_EQ(s.changes_end, 4u);
}

TEST(Sequencer, LandsOnceAfterTheLastWaypointWhenAsked) {
  Scenario sc;
  sc.land_at_end = true;
  sc.waypoints = {point(0, 0, -2, 0, 0.5, 0.0)};
  Sequencer seq(sc);
  const Vec3d there(0, 0, -2);
  EXPECT_FALSE(seq.update(0.0, there, true).land);  // activates and is reached: done
  EXPECT_TRUE(seq.done());
  EXPECT_FALSE(seq.update(0.1, there, false).land);  // not following setpoints: wait
  EXPECT_TRUE(seq.update(0.2, there, true).land);
  EXPECT_FALSE(seq.update(0.3, there, true).land);  // asked once

  // No waypoints: land at the first update in flight.
  Sequencer empty;
  empty.setLandAtEnd(true);
  EXPECT_EQ(empty.target(), nullptr);
  EXPECT_EQ(empty.targetIndex(), -1);
  EXPECT_TRUE(empty.update(0.0, there, true).land);
}

TEST(Sequencer, WaypointSetpointInRadiansWithAttitudeOnlyForTheSixElementForm) {
  ScenarioWaypoint w = point(1, -2, -3, 90, 0.3, 0);
  fullact::TrajectorySetpoint sp = waypointSetpoint(w);
  EXPECT_FLOAT_EQ(sp.position.x(), 1.f);
  EXPECT_FLOAT_EQ(sp.position.y(), -2.f);
  EXPECT_FLOAT_EQ(sp.position.z(), -3.f);
  EXPECT_NEAR(sp.yaw, fullact::kPi / 2.f, 1e-6f);
  EXPECT_FALSE(sp.hasAttitude());
  EXPECT_TRUE(std::isnan(sp.velocity.x()));  // position control only

  w.has_attitude = true;
  w.roll_deg = 10;
  w.pitch_deg = -5;
  sp = waypointSetpoint(w);
  ASSERT_TRUE(sp.hasAttitude());
  const fullact::Vec3 e = fullact::eulerFromQuat(sp.attitude);
  EXPECT_NEAR(e.x(), fullact::deg2rad(10.f), 1e-6f);
  EXPECT_NEAR(e.y(), fullact::deg2rad(-5.f), 1e-6f);
  EXPECT_NEAR(e.z(), fullact::kPi / 2.f, 1e-6f);
}
