// Flight tasks: the stick shaping by hand, Position mode's smoothed stick velocity (its limits,
// braking to a held position where the limits say), the throttle's climb rate and altitude hold,
// the yaw stick, Altitude and Stabilized modes' mapping, the auto task's targets (trajectory, stop
// point, takeoff, landing and its slowdown, yaw rate), and the mode manager's choice of task.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>

#include "fullact/flight_tasks/FlightModeManager.hpp"

using namespace fullact;

namespace {

constexpr float kDt = 0.02f;

ManualControlSetpoint sticks(float roll, float pitch, float throttle, float yaw = 0.f) {
  ManualControlSetpoint m;
  m.roll = roll;
  m.pitch = pitch;
  m.throttle = throttle;
  m.yaw = yaw;
  return m;
}

FlightTaskState at(const Vec3& p, const Vec3& v = Vec3::Zero(), float yaw = 0.f) {
  return FlightTaskState{p, v, yaw};
}

}  // namespace

TEST(FlightTasks, StickExpoByHand) {
  EXPECT_FLOAT_EQ(stickExpo(0.05f, 0.6f, 0.1f), 0.f);  // dead zone
  EXPECT_FLOAT_EQ(stickExpo(1.f, 0.6f, 0.1f), 1.f);
  EXPECT_FLOAT_EQ(stickExpo(-1.f, 0.6f, 0.1f), -1.f);
  // 0.55: (0.55 - 0.1) / 0.9 = 0.5, then 0.4 * 0.5 + 0.6 * 0.125 = 0.275.
  EXPECT_NEAR(stickExpo(0.55f, 0.6f, 0.1f), 0.275f, 1e-6f);
  EXPECT_NEAR(stickExpo(-0.55f, 0.6f, 0.1f), -0.275f, 1e-6f);
  EXPECT_FLOAT_EQ(stickExpo(2.f, 0.f, 0.f), 1.f);  // beyond the range: clamped
  EXPECT_FLOAT_EQ(stickExpo(kNaN, 0.f, 0.f), 0.f);
  EXPECT_FLOAT_EQ(stickExpo(0.5f, 0.f, 0.f), 0.5f);  // linear without expo or dead zone
}

// Position mode, full pitch stick at yaw 90 deg (East): the smoothed velocity reaches
// MPC_VEL_MANUAL (never beyond) within MPC_ACC_HOR_MAX and MPC_JERK_MAX; released, it brakes within
// the same limits and holds the point where braking ends: stoppingDistance() from the release.
TEST(FlightTasks, ManualPositionStickVelocityAndBraking) {
  FlightTaskManualPosition task;
  ManualTaskParams p;
  ASSERT_TRUE(task.setParams(p));
  const float yaw = kPi / 2.f;
  FlightTaskState s = at(Vec3(0.f, 0.f, -5.f), Vec3::Zero(), yaw);
  task.activate(s);
  task.setSticks(sticks(0.f, 1.f, 0.f));
  TrajectorySetpoint sp;
  Vec3 last_a = Vec3::Zero();
  for (int k = 0; k < 300; ++k) {  // 6 s: 10 m/s at 5 m/s^2 takes 2.6 s
    sp = task.update(kDt, s);
    EXPECT_TRUE(std::isnan(sp.position.x()));  // sticks deflected: no position held
    EXPECT_LE(sp.velocity.head<2>().norm(), p.vel_manual * 1.0001f);
    const Vec3 a(sp.acceleration.x(), sp.acceleration.y(), 0.f);
    EXPECT_LE(a.norm(), p.acc_hor_max * 1.0001f);
    EXPECT_LE((a - last_a).norm() / kDt, p.jerk_max * 1.0001f);
    last_a = a;
    s.position.head<2>() += sp.velocity.head<2>() * kDt;  // a vehicle that follows exactly
  }
  EXPECT_NEAR(sp.velocity.y(), p.vel_manual, 1e-4f);  // East
  EXPECT_NEAR(sp.velocity.x(), 0.f, 1e-4f);
  EXPECT_NEAR(sp.position.z(), -5.f, 1e-5f);  // throttle centred: altitude held
  s.velocity = sp.velocity;
  const float released_at = s.position.y();
  task.setSticks(sticks(0.f, 0.f, 0.f));
  for (int k = 0; k < 300; ++k) {
    sp = task.update(kDt, s);
    ASSERT_TRUE(std::isfinite(sp.position.y()));  // braking along the trajectory's position
    const Vec3 a(sp.acceleration.x(), sp.acceleration.y(), 0.f);
    EXPECT_LE(a.norm(), p.acc_hor_max * 1.0001f);
    EXPECT_LE((a - last_a).norm() / kDt, p.jerk_max * 1.0001f);
    last_a = a;
    s.position.head<2>() = sp.position.head<2>();
  }
  EXPECT_NEAR(sp.velocity.norm(), 0.f, 1e-5f);
  EXPECT_NEAR(sp.position.y() - released_at,
              stoppingDistance(p.vel_manual, p.acc_hor_max, p.jerk_max), 0.01f);
  EXPECT_NEAR(sp.position.x(), 0.f, 1e-4f);
}

TEST(FlightTasks, ManualPositionThrottleAndYaw) {
  FlightTaskManualPosition task;
  ManualTaskParams p;
  ASSERT_TRUE(task.setParams(p));
  FlightTaskState s = at(Vec3(0.f, 0.f, -5.f), Vec3::Zero(), 0.3f);
  task.activate(s);
  task.setSticks(sticks(0.f, 0.f, 1.f, 0.55f));
  TrajectorySetpoint sp;
  for (int k = 0; k < 150; ++k) {
    sp = task.update(kDt, s);
    s.position.z() += sp.velocity.z() * kDt;
  }
  EXPECT_NEAR(sp.velocity.z(), -p.vel_up, 1e-4f);  // full throttle: MPC_Z_VEL_MAX_UP up
  EXPECT_TRUE(std::isnan(sp.position.z()));
  // Yaw stick 0.55: 0.275 of MPC_MAN_Y_MAX, integrated over 150 steps of 20 ms.
  EXPECT_NEAR(sp.yawspeed, 0.275f * p.yaw_rate_max, 1e-5f);
  EXPECT_NEAR(sp.yaw, wrapPi(0.3f + 150 * kDt * 0.275f * p.yaw_rate_max), 1e-3f);
  const float yaw_released = sp.yaw;
  task.setSticks(sticks(0.f, 0.f, -1.f));  // full down
  for (int k = 0; k < 150; ++k) {
    sp = task.update(kDt, s);
    s.position.z() += sp.velocity.z() * kDt;
  }
  EXPECT_NEAR(sp.velocity.z(), p.vel_down, 1e-4f);
  EXPECT_FLOAT_EQ(sp.yaw, yaw_released);  // yaw centred: held
  EXPECT_FLOAT_EQ(sp.yawspeed, 0.f);
  task.setSticks(sticks(0.f, 0.f, 0.f));  // centred: brakes and holds the altitude
  for (int k = 0; k < 150; ++k) sp = task.update(kDt, s);
  EXPECT_TRUE(std::isfinite(sp.position.z()));
  EXPECT_NEAR(sp.velocity.z(), 0.f, 1e-5f);
}

TEST(FlightTasks, AltitudeAndStabilizedMapSticksToAcceleration) {
  ManualTaskParams p;
  FlightTaskManualAltitude alt;
  ASSERT_TRUE(alt.setParams(p));
  FlightTaskState s = at(Vec3(0.f, 0.f, -3.f), Vec3::Zero(), kPi / 2.f);
  alt.activate(s);
  alt.setSticks(sticks(0.f, 1.f, 0.f));  // full forward at yaw 90 deg: East
  TrajectorySetpoint sp = alt.update(kDt, s);
  const float a_full = kGravity * std::tan(p.tilt_max);  // 6.867 m/s^2 at 35 deg
  EXPECT_NEAR(sp.acceleration.y(), a_full, 1e-4f);
  EXPECT_NEAR(sp.acceleration.x(), 0.f, 1e-4f);
  EXPECT_TRUE(std::isnan(sp.position.x()) && std::isnan(sp.velocity.x()));
  EXPECT_NEAR(sp.position.z(), -3.f, 1e-5f);  // altitude held
  alt.setSticks(sticks(1.f, 1.f, 0.f));       // a diagonal is limited to the full deflection
  sp = alt.update(kDt, s);
  EXPECT_NEAR(sp.acceleration.head<2>().norm(), a_full, 1e-4f);

  FlightTaskManualStabilized stab;
  ASSERT_TRUE(stab.setParams(p));
  stab.activate(s);
  EXPECT_FLOAT_EQ(FlightTaskManualStabilized::thrustOfThrottle(-1.f, p), p.thr_min);
  EXPECT_FLOAT_EQ(FlightTaskManualStabilized::thrustOfThrottle(0.f, p), p.hover_thrust);
  EXPECT_FLOAT_EQ(FlightTaskManualStabilized::thrustOfThrottle(1.f, p), p.thr_max);
  EXPECT_FLOAT_EQ(FlightTaskManualStabilized::thrustOfThrottle(0.5f, p), 0.75f);
  stab.setSticks(sticks(0.f, 0.f, 0.5f));
  sp = stab.update(kDt, s);
  // Thrust 0.75 at hover 0.5: a_z = g (1 - 0.75 / 0.5) = -g / 2 (up).
  EXPECT_NEAR(sp.acceleration.z(), -0.5f * kGravity, 1e-4f);
  EXPECT_TRUE(std::isnan(sp.velocity.z()) && std::isnan(sp.position.z()));
}

TEST(FlightTasks, AutoFliesTheTrajectoryAndTurnsTheHeading) {
  FlightTaskAuto task;
  AutoTaskParams p;
  ASSERT_TRUE(task.setParams(p));
  FlightTaskState s = at(Vec3(0.f, 0.f, -5.f));
  task.activate(s);
  PositionSetpointTriplet t;
  t.id = 1;
  t.current = PositionSetpoint{true, SetpointType::Position, Vec3(20.f, 0.f, -5.f), 1.f, 2.f};
  task.setTriplet(t);
  TrajectorySetpoint sp;
  float last_yaw = 0.f;
  const float max_step = p.yaw_rate_max * kDt;
  for (int k = 0; k < 1000; ++k) {
    sp = task.update(kDt, s);
    EXPECT_LE(std::fabs(wrapPi(sp.yaw - last_yaw)), max_step * 1.0001f);
    last_yaw = sp.yaw;
    s.position = sp.position;
  }
  EXPECT_TRUE(sp.position.isApprox(Vec3(20.f, 0.f, -5.f)));
  EXPECT_TRUE(sp.velocity.isZero());
  EXPECT_FLOAT_EQ(sp.yaw, 1.f);
  EXPECT_NEAR(sp.yawspeed, 0.f, 1e-4f);
  // Loiter without a point: stop where braking ends.
  task.activate(at(Vec3(0.f, 0.f, -5.f), Vec3(3.f, 0.f, 0.f)));
  t.id = 2;
  t.current = PositionSetpoint{true, SetpointType::Loiter, Vec3(kNaN, kNaN, kNaN), kNaN, 2.f};
  task.setTriplet(t);
  for (int k = 0; k < 500; ++k) sp = task.update(kDt, s);
  EXPECT_NEAR(sp.position.x(), stoppingDistance(3.f, p.trajectory.acc_xy, p.trajectory.jerk),
              1e-3f);
}

TEST(FlightTasks, AutoTakeoffAndLanding) {
  FlightTaskAuto task;
  AutoTaskParams p;
  ASSERT_TRUE(task.setParams(p));
  FlightTaskState s = at(Vec3(1.f, 2.f, 0.f), Vec3::Zero(), 0.4f);
  task.activate(s);
  PositionSetpointTriplet t;
  t.id = 1;
  t.current = PositionSetpoint{true, SetpointType::Takeoff, Vec3(1.f, 2.f, -4.f), 0.4f, 1.f};
  task.setTriplet(t);
  TrajectorySetpoint sp = task.update(kDt, s);
  EXPECT_FLOAT_EQ(sp.position.x(), 1.f);  // the smooth takeoff: x/y held, climb by velocity
  EXPECT_TRUE(std::isnan(sp.position.z()));
  EXPECT_GT(sp.velocity.z(), 0.f);  // the ramp starts from where the thrust is at its minimum
  EXPECT_FLOAT_EQ(sp.yaw, 0.4f);

  // The landing slowdown: MPC_Z_V_AUTO_DN above MPC_LAND_ALT1, MPC_LAND_SPEED below ALT2.
  EXPECT_FLOAT_EQ(task.landSpeed(20.f), 1.5f);
  EXPECT_FLOAT_EQ(task.landSpeed(7.5f), 0.7f + 0.8f * 0.5f);
  EXPECT_FLOAT_EQ(task.landSpeed(3.f), 0.7f);
  EXPECT_FLOAT_EQ(task.landSpeed(kNaN), 0.7f);
  // Land at a point 3 m away: first there at constant altitude, then down.
  s = at(Vec3(0.f, 0.f, -8.f));
  task.activate(s);
  t.id = 2;
  t.current = PositionSetpoint{true, SetpointType::Land, Vec3(3.f, 0.f, 0.f), kNaN, 1.f};
  task.setTriplet(t);
  bool descending = false;
  for (int k = 0; k < 500 && !descending; ++k) {
    sp = task.update(kDt, s);
    descending = std::isnan(sp.position.z());
    if (!descending) {
      EXPECT_NEAR(sp.position.z(), -8.f, 1e-4f);
    }
    s.position.head<2>() = sp.position.head<2>();
  }
  ASSERT_TRUE(descending);
  EXPECT_NEAR(sp.position.x(), 3.f, 1e-3f);
  EXPECT_FLOAT_EQ(sp.velocity.z(), task.landSpeed(8.f));
}

TEST(FlightTasks, ModeManagerRunsTheTaskOfTheNavigationState) {
  EXPECT_EQ(taskFor(NavState::Manual), FlightTaskIndex::ManualStabilized);
  EXPECT_EQ(taskFor(NavState::Stabilized), FlightTaskIndex::ManualStabilized);
  EXPECT_EQ(taskFor(NavState::Altctl), FlightTaskIndex::ManualAltitude);
  EXPECT_EQ(taskFor(NavState::Posctl), FlightTaskIndex::ManualPosition);
  for (NavState s : {NavState::AutoMission, NavState::AutoLoiter, NavState::AutoRtl,
                     NavState::AutoTakeoff, NavState::AutoLand}) {
    EXPECT_EQ(taskFor(s), FlightTaskIndex::Auto);
  }
  EXPECT_EQ(taskFor(NavState::Offboard), FlightTaskIndex::Offboard);
  EXPECT_EQ(taskFor(NavState::Acro), FlightTaskIndex::None);

  FlightModeManager m;
  ASSERT_TRUE(m.setParams(FlightTasksParams{}));
  const FlightTaskState s = at(Vec3(0.f, 0.f, -3.f), Vec3::Zero(), 0.2f);
  PositionSetpointTriplet none;
  // Offboard: the setpoint as it is; without yaw and yaw rate, the heading it took over.
  TrajectorySetpoint off;
  off.velocity = Vec3(1.f, 0.f, 0.f);
  m.setOffboardSetpoint(off);
  TrajectorySetpoint sp = m.update(kDt, NavState::Offboard, none, s);
  EXPECT_EQ(m.activeTask(), FlightTaskIndex::Offboard);
  EXPECT_FLOAT_EQ(sp.velocity.x(), 1.f);
  EXPECT_FLOAT_EQ(sp.yaw, 0.2f);
  // Hold with a raw setpoint flies it as it is.
  TrajectorySetpoint raw;
  raw.position = Vec3(5.f, 5.f, -5.f);
  m.setRawSetpoint(raw);
  sp = m.update(kDt, NavState::AutoLoiter, none, s);
  EXPECT_EQ(m.activeTask(), FlightTaskIndex::Raw);
  EXPECT_TRUE(sp.position.isApprox(raw.position));
  m.clearRawSetpoint();
  sp = m.update(kDt, NavState::AutoLoiter, none, s);
  EXPECT_EQ(m.activeTask(), FlightTaskIndex::Auto);
  EXPECT_TRUE(sp.position.isApprox(s.position));  // no target: stops (it is at rest) where it is

  // What asks to leave the ground.
  m.setManualControl(sticks(0.f, 0.f, 0.25f));
  EXPECT_FALSE(m.takeoffRequested(NavState::Posctl, none, s));
  m.setManualControl(sticks(0.f, 0.f, 0.35f));
  EXPECT_TRUE(m.takeoffRequested(NavState::Posctl, none, s));
  EXPECT_TRUE(m.takeoffRequested(NavState::Manual, none, s));
  EXPECT_FALSE(m.takeoffRequested(NavState::AutoLoiter, none, s));
  PositionSetpointTriplet takeoff;
  takeoff.current = PositionSetpoint{true, SetpointType::Takeoff, Vec3(0.f, 0.f, -3.f), 0.f, 1.f};
  EXPECT_TRUE(m.takeoffRequested(NavState::AutoMission, takeoff, s));
  TrajectorySetpoint up;
  up.position = Vec3(0.f, 0.f, -3.1f);  // 0.1 m above: not yet
  m.setOffboardSetpoint(up);
  EXPECT_FALSE(m.takeoffRequested(NavState::Offboard, none, s));
  up.position.z() = -3.3f;
  m.setOffboardSetpoint(up);
  EXPECT_TRUE(m.takeoffRequested(NavState::Offboard, none, s));
  up = TrajectorySetpoint{};
  up.velocity = Vec3(kNaN, kNaN, -0.5f);
  m.setOffboardSetpoint(up);
  EXPECT_TRUE(m.takeoffRequested(NavState::Offboard, none, s));
}

TEST(FlightTasks, ParametersAreCheckedAndRead) {
  FlightModeManager m;
  FlightTasksParams p;
  p.manual.thr_min = 0.6f;  // above the hover thrust
  EXPECT_STREQ(m.setParams(p).message,
               "MPC_MANTHR_MIN: manual thrust needs MPC_MANTHR_MIN < MPC_THR_HOVER < MPC_THR_MAX");
  p = FlightTasksParams{};
  p.autos.land_alt2 = 12.f;  // above ALT1
  EXPECT_FALSE(m.setParams(p));
  p = FlightTasksParams{};
  p.manual.hold_dz = 1.f;
  EXPECT_FALSE(m.setParams(p));
  p = FlightTasksParams{};
  p.autos.trajectory.jerk = 0.f;
  EXPECT_FALSE(m.setParams(p));
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_VEL_MANUAL, 15.f));
  ASSERT_TRUE(store.setFloat(ParamId::MPC_XY_VEL_MAX, 8.f));  // bounds MPC_VEL_MANUAL
  ASSERT_TRUE(store.setFloat(ParamId::MPC_MAN_Y_MAX, 90.f));
  ASSERT_TRUE(store.setFloat(ParamId::MPC_YAWRAUTO_MAX, 30.f));
  ASSERT_TRUE(configure(m, store));
  EXPECT_FLOAT_EQ(m.params().manual.vel_manual, 8.f);
  EXPECT_FLOAT_EQ(m.params().manual.yaw_rate_max, deg2rad(90.f));
  EXPECT_FLOAT_EQ(m.params().autos.yaw_rate_max, deg2rad(30.f));
  EXPECT_FLOAT_EQ(m.params().autos.takeoff.braking_acc, store.getFloat(ParamId::MPC_ACC_UP_MAX));
}

namespace {

bool sameSetpoint(const TrajectorySetpoint& a, const TrajectorySetpoint& b) {
  auto same = [](float x, float y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (int i = 0; i < 3; ++i) {
    if (!same(a.position(i), b.position(i)) || !same(a.velocity(i), b.velocity(i)) ||
        !same(a.acceleration(i), b.acceleration(i))) {
      return false;
    }
  }
  return same(a.yaw, b.yaw) && same(a.yawspeed, b.yawspeed);
}

}  // namespace

// The manager keeps the three manual tasks in one storage. Through random mode changes (the manual
// modes, Hold and Offboard between them), random sticks and parameters pushed in between, each
// update equals, bit for bit, that of a task of its own that was given every parameter push and
// every stick input and was activated when the manager's was; params() stays the pushed set.
TEST(FlightTasks, ManualTasksInOneStorageActLikeTasksOfTheirOwn) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  const NavState modes[] = {NavState::Stabilized, NavState::Altctl,     NavState::Posctl,
                            NavState::Manual,     NavState::AutoLoiter, NavState::Offboard};
  FlightModeManager m;
  FlightTaskManualStabilized stabilized;
  FlightTaskManualAltitude altitude;
  FlightTaskManualPosition position;
  FlightTasksParams p;
  PositionSetpointTriplet none;
  FlightTaskState s = at(Vec3(0.f, 0.f, -5.f), Vec3::Zero(), 0.3f);
  NavState mode = NavState::Posctl;
  FlightTaskIndex active = FlightTaskIndex::None;
  for (int k = 0; k < 6000; ++k) {
    if (k % 97 == 0) {  // a new parameter set
      p.manual.vel_manual = 6.f + 4.f * U(rng);
      p.manual.tilt_max = deg2rad(30.f + 10.f * U(rng));
      p.manual.yaw_rate_max = deg2rad(100.f + 50.f * U(rng));
      p.manual.vel_up = 2.f + U(rng);
      ASSERT_TRUE(m.setParams(p));
      for (FlightTaskManualBase* t :
           std::initializer_list<FlightTaskManualBase*>{&stabilized, &altitude, &position}) {
        ASSERT_TRUE(t->setParams(p.manual));
      }
    }
    if (k % 13 == 0) {
      const ManualControlSetpoint st = sticks(U(rng), U(rng), U(rng), U(rng));
      m.setManualControl(st);
      stabilized.setSticks(st);
      altitude.setSticks(st);
      position.setSticks(st);
    }
    if (k % 151 == 0) {
      mode = modes[static_cast<size_t>(rng() % 6)];
    }
    const TrajectorySetpoint got = m.update(kDt, mode, none, s);
    const FlightTaskIndex task = taskFor(mode);
    const bool start = task != active;
    active = task;
    TrajectorySetpoint want = got;
    switch (task) {
      case FlightTaskIndex::ManualStabilized:
        if (start) stabilized.activate(s);
        want = stabilized.update(kDt, s);
        break;
      case FlightTaskIndex::ManualAltitude:
        if (start) altitude.activate(s);
        want = altitude.update(kDt, s);
        break;
      case FlightTaskIndex::ManualPosition:
        if (start) position.activate(s);
        want = position.update(kDt, s);
        break;
      default: break;  // (the other tasks are not in the shared storage)
    }
    ASSERT_TRUE(sameSetpoint(got, want)) << "step " << k << " mode " << static_cast<int>(mode);
    ASSERT_EQ(m.params().manual.vel_manual, p.manual.vel_manual);
    ASSERT_EQ(m.params().manual.tilt_max, p.manual.tilt_max);
    // The vehicle follows roughly (only its state matters, not its realism).
    if (std::isfinite(got.velocity.x())) s.velocity = got.velocity;
    s.position += kDt * Vec3(std::isfinite(s.velocity.x()) ? s.velocity.x() : 0.f,
                             std::isfinite(s.velocity.y()) ? s.velocity.y() : 0.f, 0.f);
    s.yaw = std::isfinite(got.yaw) ? got.yaw : s.yaw;
  }
}

// The auto task's parameters read back as they were set (held by its trajectory, its takeoff and
// itself), and a triplet is read when update() runs (the task keeps a reference, no copy).
TEST(FlightTasks, AutoTaskParametersReadBackAndTheTripletIsReadAtUpdate) {
  FlightTaskAuto task;
  AutoTaskParams p;
  p.trajectory.cruise_xy = 7.f;
  p.trajectory.jerk = 6.f;
  p.yaw_rate_max = deg2rad(45.f);
  p.land_speed = 0.5f;
  p.land_alt1 = 8.f;
  p.land_alt2 = 3.f;
  p.takeoff.speed = 2.f;
  p.takeoff.altitude = 4.f;
  ASSERT_TRUE(task.setParams(p));
  const AutoTaskParams q = task.params();
  EXPECT_EQ(q.trajectory.cruise_xy, 7.f);
  EXPECT_EQ(q.trajectory.jerk, 6.f);
  EXPECT_EQ(q.trajectory.v_down, p.trajectory.v_down);
  EXPECT_EQ(q.yaw_rate_max, deg2rad(45.f));
  EXPECT_EQ(q.land_speed, 0.5f);
  EXPECT_EQ(q.land_alt1, 8.f);
  EXPECT_EQ(q.land_alt2, 3.f);
  EXPECT_EQ(q.takeoff.speed, 2.f);
  EXPECT_EQ(q.takeoff.altitude, 4.f);
  AutoTaskParams bad = p;
  bad.land_alt2 = 9.f;  // above ALT1: refused, the previous set kept
  EXPECT_FALSE(task.setParams(bad));
  EXPECT_EQ(task.params().land_alt2, 3.f);
  // Landing speed by hand from the set: ALT2 and below the land speed, ALT1 and above v_down.
  EXPECT_FLOAT_EQ(task.landSpeed(2.f), 0.5f);
  EXPECT_FLOAT_EQ(task.landSpeed(9.f), p.trajectory.v_down);
  EXPECT_FLOAT_EQ(task.landSpeed(5.5f), 0.5f + (p.trajectory.v_down - 0.5f) * 0.5f);

  // Without a triplet: no target, the task stops where it is (at rest).
  const FlightTaskState s = at(Vec3(1.f, 2.f, -5.f));
  task.activate(s);
  TrajectorySetpoint sp = task.update(kDt, s);
  EXPECT_TRUE(sp.position.isApprox(s.position));
  PositionSetpointTriplet t;
  task.setTriplet(t);
  t.id = 1;  // changed after setTriplet: the update sees the new target
  t.current = PositionSetpoint{true, SetpointType::Position, Vec3(10.f, 2.f, -5.f), 0.f, 1.f};
  for (int k = 0; k < 50; ++k) sp = task.update(kDt, s);
  EXPECT_GT(sp.velocity.x(), 0.1f);
}
