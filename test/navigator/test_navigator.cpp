// Navigator: the mission store (all or nothing, item by item, cleared), the mission's progress
// (PX4's reached rule, hold times, the next waypoint only when flown through, a takeoff first when
// started on the ground, resume and restart), Takeoff, Land, Hold with reposition, and Return's
// phases.
#include <gtest/gtest.h>

#include <vector>

#include "fullact/navigator/Navigator.hpp"

using namespace fullact;

namespace {

MissionItem waypoint(float x, float y, float z, float hold = 0.f, float yaw = kNaN,
                     float radius = kNaN) {
  MissionItem m;
  m.command = NavCommand::Waypoint;
  m.position = Vec3(x, y, z);
  m.hold_time = hold;
  m.yaw = yaw;
  m.acceptance_radius = radius;
  return m;
}

MissionItem item(NavCommand c, const Vec3& p) {
  MissionItem m;
  m.command = c;
  m.position = p;
  return m;
}

struct Nav {
  Navigator nav;
  NavigatorInput in;
  Nav() {
    in.time_us = 1'000'000;
    in.home.valid = true;
    in.home.position = Vec3(0.f, 0.f, 0.f);
    in.landed = false;
  }
  const PositionSetpointTriplet& step(NavState mode, const Vec3& p, float yaw = 0.f,
                                      uint64_t dt_us = 20'000) {
    in.time_us += dt_us;
    in.nav_state = mode;
    in.position = p;
    in.yaw = yaw;
    return nav.update(in);
  }
};

}  // namespace

TEST(Mission, SetReadBackAndClear) {
  Mission m;
  EXPECT_FALSE(m.valid());
  const std::vector<MissionItem> items = {item(NavCommand::Takeoff, Vec3(kNaN, kNaN, -5.f)),
                                          waypoint(1.f, 2.f, -5.f, 3.f, 0.5f, 0.4f),
                                          item(NavCommand::Land, Vec3(kNaN, kNaN, kNaN))};
  const uint32_t g0 = m.generation();
  ASSERT_TRUE(m.set(items.data(), items.size()));
  EXPECT_EQ(m.count(), 3u);
  EXPECT_NE(m.generation(), g0);
  MissionItem back;
  ASSERT_TRUE(m.item(1, &back));
  EXPECT_TRUE(back.position.isApprox(Vec3(1.f, 2.f, -5.f)));
  EXPECT_FLOAT_EQ(back.hold_time, 3.f);
  EXPECT_FLOAT_EQ(back.yaw, 0.5f);
  EXPECT_FLOAT_EQ(back.acceptance_radius, 0.4f);
  EXPECT_FALSE(m.item(3, &back));
  EXPECT_FALSE(m.item(0, nullptr));
  const uint32_t g1 = m.generation();
  m.clear();
  EXPECT_EQ(m.count(), 0u);
  EXPECT_NE(m.generation(), g1);
}

TEST(Mission, RefusedMissionChangesNothing) {
  Mission m;
  const std::vector<MissionItem> good = {waypoint(1.f, 1.f, -2.f), waypoint(2.f, 1.f, -2.f)};
  ASSERT_TRUE(m.set(good.data(), good.size()));
  const uint32_t g = m.generation();
  struct Bad {
    std::vector<MissionItem> items;
    const char* why;
  };
  MissionItem unknown = waypoint(0.f, 0.f, -1.f);
  unknown.command = static_cast<NavCommand>(178);  // DO_CHANGE_SPEED
  MissionItem hold = waypoint(0.f, 0.f, -1.f, -1.f);
  MissionItem infinite_yaw = waypoint(0.f, 0.f, -1.f, 0.f, INFINITY);
  const Bad bad[] = {
      {{waypoint(kNaN, 0.f, -1.f)}, "mission item refused: a waypoint needs a finite position"},
      {{waypoint(0.f, 0.f, 2e5f)}, "mission item refused: a waypoint needs a finite position"},
      {{waypoint(0.f, 0.f, -1.f), item(NavCommand::Takeoff, Vec3(0.f, 0.f, -3.f))},
       "mission refused: a takeoff must be the first item"},
      {{item(NavCommand::Land, Vec3(kNaN, kNaN, 0.f)), waypoint(0.f, 0.f, -1.f)},
       "mission refused: a landing must be the last item"},
      {{item(NavCommand::Land, Vec3(1.f, kNaN, 0.f))},
       "mission item refused: a landing needs finite x and y, or both NaN"},
      {{item(NavCommand::Takeoff, Vec3(0.f, 0.f, kNaN))},
       "mission item refused: a takeoff needs a finite altitude (z)"},
      {{unknown}, "mission item refused: command not supported"},
      {{hold}, "mission item refused: hold time must be finite and >= 0"},
      {{infinite_yaw}, "mission item refused: yaw must be finite or NaN"},
      {std::vector<MissionItem>(Mission::kMaxItems + 1, waypoint(0.f, 0.f, -1.f)),
       "mission refused: more than 64 items"},
  };
  for (const Bad& b : bad) {
    const Result r = m.set(b.items.data(), b.items.size());
    EXPECT_FALSE(r) << b.why;
    EXPECT_STREQ(r.message, b.why);
    EXPECT_EQ(m.count(), 2u);
    EXPECT_EQ(m.generation(), g);
  }
  EXPECT_FALSE(m.set(nullptr, 2));
  const std::vector<MissionItem> full(Mission::kMaxItems, waypoint(0.f, 0.f, -1.f));
  EXPECT_TRUE(m.set(full.data(), full.size()));
}

// The mission's waypoints in order: reached within the horizontal acceptance radius (the item's,
// else NAV_ACC_RAD), NAV_MC_ALT_RAD vertically and MIS_YAW_ERR in heading; held; next only for a
// waypoint flown through.
TEST(Navigator, MissionReachesHoldsAndMovesOn) {
  Nav n;
  const std::vector<MissionItem> items = {waypoint(10.f, 0.f, -5.f, 0.f),              // through
                                          waypoint(10.f, 10.f, -5.f, 2.f, 1.f, 0.5f),  // hold 2 s
                                          waypoint(0.f, 10.f, -5.f)};
  ASSERT_TRUE(n.nav.setMission(items.data(), items.size()));
  const PositionSetpointTriplet* t = &n.step(NavState::AutoMission, Vec3(0.f, 0.f, -5.f));
  EXPECT_EQ(t->current.type, SetpointType::Position);
  EXPECT_TRUE(t->current.position.isApprox(items[0].position));
  EXPECT_FLOAT_EQ(t->current.acceptance_radius, n.nav.params().acceptance_radius);
  ASSERT_TRUE(t->next.valid);  // no hold: the next point gives the corner speed
  EXPECT_TRUE(t->next.position.isApprox(items[1].position));
  EXPECT_EQ(n.nav.missionCurrent(), 0);
  EXPECT_EQ(n.nav.missionReached(), -1);
  // Within NAV_ACC_RAD (10 m) horizontally, but 1 m low: not yet.
  t = &n.step(NavState::AutoMission, Vec3(5.f, 0.f, -4.f));
  EXPECT_EQ(n.nav.missionCurrent(), 0);
  t = &n.step(NavState::AutoMission, Vec3(5.f, 0.f, -4.5f));
  EXPECT_EQ(n.nav.missionCurrent(), 1);
  EXPECT_EQ(n.nav.missionReached(), 0);
  EXPECT_TRUE(t->current.position.isApprox(items[1].position));
  EXPECT_FALSE(t->next.valid);  // it holds there: it stops
  EXPECT_TRUE(t->previous.position.isApprox(items[0].position));
  const uint32_t id = t->id;
  // The item's radius 0.5 m and its heading 1 rad (MIS_YAW_ERR 12 deg).
  n.step(NavState::AutoMission, Vec3(10.f, 10.6f, -5.f), 1.f);
  EXPECT_EQ(n.nav.missionReached(), 0);
  n.step(NavState::AutoMission, Vec3(10.f, 10.4f, -5.f), 1.f + deg2rad(13.f));
  EXPECT_EQ(n.nav.missionReached(), 0);
  n.step(NavState::AutoMission, Vec3(10.f, 10.4f, -5.f), 1.f + deg2rad(11.f));
  EXPECT_EQ(n.nav.missionReached(), 1);
  // Held 2 s (then on to the last point).
  for (int k = 0; k < 99; ++k) n.step(NavState::AutoMission, Vec3(10.f, 10.f, -5.f), 1.f);
  EXPECT_EQ(n.nav.missionCurrent(), 1);
  EXPECT_EQ(n.nav.triplet().id, id);
  n.step(NavState::AutoMission, Vec3(10.f, 10.f, -5.f), 1.f);
  EXPECT_EQ(n.nav.missionCurrent(), 2);
  EXPECT_NE(n.nav.triplet().id, id);
  // The last one: then it holds there.
  t = &n.step(NavState::AutoMission, Vec3(0.f, 10.f, -5.f));
  EXPECT_TRUE(n.nav.missionFinished());
  EXPECT_EQ(t->current.type, SetpointType::Loiter);
  EXPECT_TRUE(t->current.position.isApprox(items[2].position));
  EXPECT_EQ(n.nav.missionReached(), 2);
}

TEST(Navigator, MissionResumesAfterAnotherModeAndRestartsWhenNew) {
  Nav n;
  const std::vector<MissionItem> items = {waypoint(10.f, 0.f, -5.f), waypoint(20.f, 0.f, -5.f),
                                          waypoint(30.f, 0.f, -5.f)};
  ASSERT_TRUE(n.nav.setMission(items.data(), items.size()));
  n.step(NavState::AutoMission, Vec3(0.f, 0.f, -5.f));
  n.step(NavState::AutoMission, Vec3(10.f, 0.f, -5.f));
  ASSERT_EQ(n.nav.missionCurrent(), 1);
  n.step(NavState::AutoLoiter, Vec3(12.f, 0.f, -5.f));
  EXPECT_EQ(n.nav.triplet().current.type, SetpointType::Loiter);
  EXPECT_FALSE(isFinite(n.nav.triplet().current.position));  // stop where braking ends
  n.step(NavState::AutoMission, Vec3(12.f, 0.f, -5.f));
  EXPECT_EQ(n.nav.missionCurrent(), 1);  // resumed
  EXPECT_TRUE(n.nav.triplet().current.position.isApprox(items[1].position));
  ASSERT_TRUE(n.nav.setMission(items.data(), items.size()));  // a new upload
  n.step(NavState::AutoMission, Vec3(12.f, 0.f, -5.f));
  n.step(NavState::AutoMission, Vec3(12.f, 0.f, -5.f));
  EXPECT_EQ(n.nav.missionCurrent(), 0);
  EXPECT_TRUE(n.nav.triplet().current.position.isApprox(items[0].position));
}

// Started on the ground, a mission first takes off vertically to MIS_TAKEOFF_ALT above home, or
// to its takeoff item's altitude; a landing item lands, and once landed it is ready to fly again.
TEST(Navigator, MissionFromTheGroundTakesOffAndLands) {
  Nav n;
  n.in.landed = true;
  const std::vector<MissionItem> items = {waypoint(5.f, 0.f, -3.f, 1.f),
                                          item(NavCommand::Land, Vec3(kNaN, kNaN, kNaN))};
  ASSERT_TRUE(n.nav.setMission(items.data(), items.size()));
  const PositionSetpointTriplet* t = &n.step(NavState::AutoMission, Vec3(1.f, 1.f, 0.f), 0.3f);
  EXPECT_EQ(t->current.type, SetpointType::Takeoff);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(1.f, 1.f, -n.nav.params().takeoff_altitude)));
  EXPECT_FLOAT_EQ(t->current.yaw, 0.3f);
  n.in.landed = false;
  n.step(NavState::AutoMission, Vec3(1.f, 1.f, -1.f));
  EXPECT_EQ(n.nav.triplet().current.type, SetpointType::Takeoff);
  t = &n.step(NavState::AutoMission, Vec3(1.f, 1.f, -2.46f));  // within 5 cm
  EXPECT_EQ(t->current.type, SetpointType::Position);
  EXPECT_EQ(n.nav.missionCurrent(), 0);
  n.step(NavState::AutoMission, Vec3(5.f, 0.f, -3.f));
  for (int k = 0; k < 51; ++k) n.step(NavState::AutoMission, Vec3(5.f, 0.f, -3.f));
  t = &n.nav.triplet();
  EXPECT_EQ(t->current.type, SetpointType::Land);
  EXPECT_FALSE(std::isfinite(t->current.position.x()));  // here
  EXPECT_FLOAT_EQ(t->current.position.z(), 0.f);         // the ground: home's altitude
  EXPECT_EQ(n.nav.missionCurrent(), 1);
  n.in.landed = true;  // landed and disarmed: back to the first item, with a takeoff
  t = &n.step(NavState::AutoMission, Vec3(5.f, 0.f, 0.f));
  EXPECT_EQ(n.nav.missionCurrent(), 0);
  EXPECT_EQ(t->current.type, SetpointType::Takeoff);

  // A takeoff item gives the altitude.
  Nav m;
  m.in.landed = true;
  const std::vector<MissionItem> with_takeoff = {item(NavCommand::Takeoff, Vec3(9.f, 9.f, -7.f)),
                                                 waypoint(5.f, 0.f, -7.f)};
  ASSERT_TRUE(m.nav.setMission(with_takeoff.data(), with_takeoff.size()));
  t = &m.step(NavState::AutoMission, Vec3(1.f, 1.f, 0.f));
  EXPECT_EQ(t->current.type, SetpointType::Takeoff);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(1.f, 1.f, -7.f)));  // where it is, up to z
  m.in.landed = false;
  t = &m.step(NavState::AutoMission, Vec3(1.f, 1.f, -6.96f));
  EXPECT_EQ(t->current.type, SetpointType::Position);
  EXPECT_EQ(m.nav.missionCurrent(), 1);
  EXPECT_EQ(m.nav.missionReached(), 0);
}

TEST(Navigator, TakeoffClimbsAboveHomeThenHolds) {
  Nav n;
  n.in.landed = true;
  n.in.home.position = Vec3(0.f, 0.f, -1.f);  // home on a 1 m platform
  const PositionSetpointTriplet* t = &n.step(NavState::AutoTakeoff, Vec3(0.f, 0.f, -1.f), 0.7f);
  EXPECT_EQ(t->current.type, SetpointType::Takeoff);
  EXPECT_FLOAT_EQ(t->current.position.z(), -1.f - n.nav.params().takeoff_altitude);
  EXPECT_FALSE(n.nav.takeoffComplete());
  n.in.landed = false;
  t = &n.step(NavState::AutoTakeoff, Vec3(0.f, 0.f, -3.46f));
  EXPECT_TRUE(n.nav.takeoffComplete());
  EXPECT_EQ(t->current.type, SetpointType::Loiter);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(0.f, 0.f, -3.5f)));
  const uint32_t id = t->id;
  // Hold after a takeoff keeps the takeoff's point.
  t = &n.step(NavState::AutoLoiter, Vec3(0.f, 0.f, -3.5f));
  EXPECT_EQ(t->id, id);
  // A commanded altitude (NAV_TAKEOFF param7); already higher: complete at once.
  VehicleCommand cmd;
  cmd.command = VehicleCommandId::NavTakeoff;
  cmd.param7 = 10.f;
  n.nav.handleCommand(cmd);
  t = &n.step(NavState::AutoTakeoff, Vec3(0.f, 0.f, -3.5f));
  EXPECT_FLOAT_EQ(t->current.position.z(), -11.f);
  n.step(NavState::AutoLoiter, Vec3(0.f, 0.f, -3.5f));
  t = &n.step(NavState::AutoTakeoff, Vec3(0.f, 0.f, -8.f));
  EXPECT_TRUE(n.nav.takeoffComplete());
  EXPECT_EQ(t->current.type, SetpointType::Loiter);
}

TEST(Navigator, HoldAndRepositionAndLand) {
  Nav n;
  VehicleCommand go;
  go.command = VehicleCommandId::DoReposition;
  go.param4 = 1.f;
  go.param5 = 4.f;
  go.param6 = -3.f;  // z NaN: keep the altitude
  n.nav.handleCommand(go);
  const PositionSetpointTriplet* t = &n.step(NavState::AutoLoiter, Vec3(0.f, 0.f, -6.f));
  EXPECT_EQ(t->current.type, SetpointType::Loiter);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(4.f, -3.f, -6.f)));
  EXPECT_FLOAT_EQ(t->current.yaw, 1.f);
  // A new target while holding re-targets.
  go.param5 = 8.f;
  go.param7 = -2.f;
  n.nav.handleCommand(go);
  t = &n.step(NavState::AutoLoiter, Vec3(1.f, 0.f, -6.f));
  EXPECT_TRUE(t->current.position.isApprox(Vec3(8.f, -3.f, -2.f)));
  // Land where it is, or at a commanded point; the ground is home's altitude.
  t = &n.step(NavState::AutoLand, Vec3(1.f, 0.f, -6.f));
  EXPECT_EQ(t->current.type, SetpointType::Land);
  EXPECT_FALSE(std::isfinite(t->current.position.x()));
  EXPECT_FLOAT_EQ(t->current.position.z(), 0.f);
  VehicleCommand land;
  land.command = VehicleCommandId::NavLand;
  land.param5 = 2.f;
  land.param6 = 3.f;
  n.nav.handleCommand(land);
  n.step(NavState::AutoLoiter, Vec3(1.f, 0.f, -6.f));
  t = &n.step(NavState::AutoLand, Vec3(1.f, 0.f, -6.f));
  EXPECT_TRUE(t->current.position.isApprox(Vec3(2.f, 3.f, 0.f)));
  // Manual and offboard modes have no targets.
  t = &n.step(NavState::Posctl, Vec3(1.f, 0.f, -6.f));
  EXPECT_FALSE(t->current.valid);
}

// Return: climb to RTL_RETURN_ALT above home (keeping a higher altitude), fly above home, land.
TEST(Navigator, ReturnClimbsFliesHomeAndLands) {
  Nav n;
  NavigatorParams p;
  p.return_altitude = 8.f;
  ASSERT_TRUE(n.nav.setParams(p));
  n.in.home.position = Vec3(1.f, 1.f, 0.f);
  const PositionSetpointTriplet* t = &n.step(NavState::AutoRtl, Vec3(30.f, 0.f, -3.f));
  EXPECT_EQ(n.nav.rtlPhase(), Navigator::RtlPhase::Climb);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(30.f, 0.f, -8.f)));  // straight up
  n.step(NavState::AutoRtl, Vec3(30.f, 0.f, -7.f));  // within NAV_MC_ALT_RAD (0.8 m)? no, 1 m
  EXPECT_EQ(n.nav.rtlPhase(), Navigator::RtlPhase::Climb);
  t = &n.step(NavState::AutoRtl, Vec3(30.f, 0.f, -7.3f));
  EXPECT_EQ(n.nav.rtlPhase(), Navigator::RtlPhase::Return);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(1.f, 1.f, -8.f)));
  n.step(NavState::AutoRtl, Vec3(12.f, 1.f, -8.f));  // 11 m out: NAV_ACC_RAD is 10 m
  EXPECT_EQ(n.nav.rtlPhase(), Navigator::RtlPhase::Return);
  t = &n.step(NavState::AutoRtl, Vec3(10.f, 1.f, -8.f));
  EXPECT_EQ(n.nav.rtlPhase(), Navigator::RtlPhase::Land);
  EXPECT_EQ(t->current.type, SetpointType::Land);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(1.f, 1.f, 0.f)));
  // Higher than the return altitude: returns at its own.
  Nav h;
  ASSERT_TRUE(h.nav.setParams(p));
  t = &h.step(NavState::AutoRtl, Vec3(30.f, 0.f, -20.f));
  EXPECT_EQ(h.nav.rtlPhase(), Navigator::RtlPhase::Return);
  EXPECT_TRUE(t->current.position.isApprox(Vec3(0.f, 0.f, -20.f)));
}

TEST(Navigator, ParametersAreCheckedAndRead) {
  Navigator n;
  NavigatorParams p;
  p.acceptance_radius = 0.f;
  EXPECT_FALSE(n.setParams(p));
  p = NavigatorParams{};
  p.return_altitude = -1.f;
  EXPECT_FALSE(n.setParams(p));
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::NAV_ACC_RAD, 2.f));
  ASSERT_TRUE(store.setFloat(ParamId::MIS_YAW_ERR, 20.f));
  ASSERT_TRUE(store.setFloat(ParamId::RTL_RETURN_ALT, 15.f));
  ASSERT_TRUE(configure(n, store));
  EXPECT_FLOAT_EQ(n.params().acceptance_radius, 2.f);
  EXPECT_FLOAT_EQ(n.params().yaw_error, deg2rad(20.f));
  EXPECT_FLOAT_EQ(n.params().return_altitude, 15.f);
  EXPECT_FLOAT_EQ(n.params().takeoff_altitude, store.getFloat(ParamId::MIS_TAKEOFF_ALT));
}
