// Commander: the PX4 custom-mode encoding both ways, the mode-transition table (every mode to every
// mode, disarmed, armed on the ground and in the air, with the requirements met or not), arming,
// vehicle commands, the link-loss failsafes and their timers, auto-disarm after landing.
#include <gtest/gtest.h>

#include <string>

#include "fullact/commander/Commander.hpp"

using namespace fullact;

namespace {

constexpr uint64_t kT0 = 10'000'000;  // [us] a time well after start

VehicleState at(const Vec3& p, float yaw = 0.f) {
  VehicleState s;
  s.position = p;
  s.attitude = quatFromYaw(yaw);
  return s;
}

ManualControlSetpoint sticks(uint64_t t, float throttle = 0.f) {
  ManualControlSetpoint m;
  m.timestamp_us = t;
  m.throttle = throttle;
  return m;
}

bool manualMode(NavState s) {
  return s == NavState::Manual || s == NavState::Stabilized || s == NavState::Altctl ||
         s == NavState::Posctl;
}

// The reason a mode is refused when its requirement is missing (the table the test holds the
// commander to).
const char* refusal(NavState s) {
  if (manualMode(s)) return "mode refused: no manual control input";
  if (s == NavState::AutoMission) return "mode refused: no mission";
  if (s == NavState::AutoRtl) return "mode refused: no home position";
  if (s == NavState::Offboard) return "mode refused: no offboard setpoint stream above 2 Hz";
  if (s == NavState::Acro) return "mode refused: Acro is not implemented";
  return "";
}

enum class Arming { NeverArmed, DisarmedAfterFlight, ArmedOnGround, InAir };

// A commander at kT0 with every requirement met: fresh sticks, an offboard stream at 10 Hz, a
// mission; in the arming state asked for.
Commander ready(Arming arming) {
  Commander c;
  c.update(kT0, at(Vec3(1.f, 2.f, -0.f)));
  c.manualControlReceived(sticks(kT0));
  c.offboardSetpointReceived(kT0 - 100'000);
  c.offboardSetpointReceived(kT0);
  c.setMissionValid(true);
  if (arming != Arming::NeverArmed) {
    EXPECT_TRUE(c.arm());
  }
  if (arming == Arming::DisarmedAfterFlight) {
    EXPECT_TRUE(c.disarm(false));
  }
  if (arming == Arming::InAir) {
    c.takeoffStarted();
  }
  return c;
}

// Makes `mode`'s requirement unmet without a commander update (so no failsafe acts): stale sticks,
// a stale stream, no mission. (Home, once set, stays.)
void removeRequirement(Commander& c, NavState mode) {
  if (manualMode(mode)) c.manualControlReceived(sticks(kT0 - 5'000'000));
  if (mode == NavState::Offboard) {
    c.offboardSetpointReceived(kT0 - 5'000'000);
    c.offboardSetpointReceived(kT0 - 4'900'000);
  }
  if (mode == NavState::AutoMission) c.setMissionValid(false);
}

}  // namespace

TEST(Commander, Px4CustomModeEncodingBothWays) {
  // custom_mode = main << 16 | sub << 24, by hand for each state.
  struct Row {
    NavState s;
    uint32_t custom;
  };
  const Row rows[] = {
      {NavState::Manual, 0x00010000u},     {NavState::Altctl, 0x00020000u},
      {NavState::Posctl, 0x00030000u},     {NavState::AutoTakeoff, 0x02040000u},
      {NavState::AutoLoiter, 0x03040000u}, {NavState::AutoMission, 0x04040000u},
      {NavState::AutoRtl, 0x05040000u},    {NavState::AutoLand, 0x06040000u},
      {NavState::Acro, 0x00050000u},       {NavState::Offboard, 0x00060000u},
      {NavState::Stabilized, 0x00070000u},
  };
  static_assert(sizeof(rows) / sizeof(rows[0]) == sizeof(kNavStates) / sizeof(kNavStates[0]),
                "every state once");
  for (const Row& r : rows) {
    EXPECT_EQ(px4CustomMode(r.s), r.custom) << toString(r.s);
    NavState back = NavState::Manual;
    ASSERT_TRUE(navStateFromPx4CustomMode(r.custom, &back)) << toString(r.s);
    EXPECT_EQ(back, r.s);
    // The same through DO_SET_MODE's main and sub mode.
    const VehicleCommand cmd = vehicle_command::setMode(r.s);
    EXPECT_FLOAT_EQ(cmd.param1, 1.f);
    EXPECT_FLOAT_EQ(cmd.param2, static_cast<float>((r.custom >> 16) & 0xff));
    EXPECT_FLOAT_EQ(cmd.param3, static_cast<float>(r.custom >> 24));
  }
  NavState s = NavState::Manual;
  ASSERT_TRUE(navStateFromPx4Mode(4, 0, &s));  // AUTO without a sub mode: the mission (PX4)
  EXPECT_EQ(s, NavState::AutoMission);
  for (uint8_t main : {0, 8, 9, 200}) {
    EXPECT_FALSE(navStateFromPx4Mode(main, 0, &s)) << int(main);
  }
  for (uint8_t sub : {1, 7, 8, 9, 10}) {  // READY, unused, follow target, precision land, VTOL
    EXPECT_FALSE(navStateFromPx4Mode(4, sub, &s)) << int(sub);
  }
  EXPECT_FALSE(navStateFromPx4Mode(3, 1, &s));  // POSCTL orbit
  EXPECT_STREQ(toString(NavState::AutoLoiter), "auto_loiter");
  EXPECT_STREQ(toString(NavState::Stabilized), "stab");
}

// Every mode to every mode, in every arming state, with the target mode's requirement met and not:
// accepted exactly when met (whatever the mode before and the arming state), refused with its
// reason otherwise, and a refusal changes nothing.
TEST(Commander, ModeTransitionTableIsTheRequirements) {
  int checked = 0;
  for (Arming arming :
       {Arming::NeverArmed, Arming::DisarmedAfterFlight, Arming::ArmedOnGround, Arming::InAir}) {
    for (NavState from : kNavStates) {
      if (from == NavState::Acro) continue;                                     // cannot be entered
      if (from == NavState::AutoRtl && arming == Arming::NeverArmed) continue;  // needs home
      for (NavState to : kNavStates) {
        for (bool met : {true, false}) {
          Commander c = ready(arming);
          ASSERT_TRUE(c.setMode(from)) << toString(from);
          const bool armed = c.armed();
          const bool landed = c.landed();
          if (!met) removeRequirement(c, to);
          // Removing the mission leaves the mission mode for Hold (tested below).
          const NavState before = c.navState();
          const bool home = arming != Arming::NeverArmed;
          bool available = to != NavState::Acro;
          if (!met && (manualMode(to) || to == NavState::Offboard || to == NavState::AutoMission)) {
            available = false;
          }
          if (to == NavState::AutoRtl && !home) available = false;
          const Result r = c.setMode(to);
          SCOPED_TRACE(std::string(toString(from)) + " -> " + toString(to) +
                       (met ? " met" : " unmet") + " arming " +
                       std::to_string(static_cast<int>(arming)));
          EXPECT_EQ(r.ok, available);
          if (available) {
            EXPECT_EQ(c.navState(), to);
            EXPECT_EQ(c.status().user_nav_state, to);
          } else {
            EXPECT_STREQ(r.message, refusal(to));
            EXPECT_EQ(c.navState(), before);
          }
          EXPECT_EQ(c.armed(), armed);  // a mode change never arms, disarms, lands or takes off
          EXPECT_EQ(c.landed(), landed);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, (3 * 10 + 9) * 11 * 2);
}

TEST(Commander, LosingTheMissionInMissionModeHolds) {
  Commander c = ready(Arming::InAir);
  ASSERT_TRUE(c.setMode(NavState::AutoMission));
  c.setMissionValid(false);
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  EXPECT_FALSE(c.setMode(NavState::AutoMission));
}

TEST(Commander, ArmingRules) {
  {  // not twice
    Commander c = ready(Arming::ArmedOnGround);
    const Result r = c.arm();
    EXPECT_FALSE(r);
    EXPECT_STREQ(r.message, "arm refused: already armed");
  }
  for (NavState m : {NavState::AutoRtl, NavState::AutoLand}) {  // PX4: these prevent arming
    Commander c = ready(Arming::DisarmedAfterFlight);
    ASSERT_TRUE(c.setMode(m));
    const Result r = c.arm();
    EXPECT_FALSE(r) << toString(m);
    EXPECT_STREQ(r.message, "arm refused: Return and Land do not allow arming");
    EXPECT_TRUE(c.arm(true)) << "forced";
  }
  {  // a mode whose requirement went away
    Commander c = ready(Arming::NeverArmed);
    ASSERT_TRUE(c.setMode(NavState::Posctl));
    c.manualControlReceived(sticks(kT0 - 2'000'000));
    EXPECT_STREQ(c.arm().message, "arm refused: the mode's requirements are not met");
  }
  {  // throttle up: Position and Altitude above 65 %, Manual above 20 %
    Commander c = ready(Arming::NeverArmed);
    ASSERT_TRUE(c.setMode(NavState::Posctl));
    c.manualControlReceived(sticks(kT0, 0.35f));
    EXPECT_STREQ(c.arm().message, "arm refused: throttle stick above 65 %");
    c.manualControlReceived(sticks(kT0, 0.25f));
    EXPECT_TRUE(c.arm());
    EXPECT_TRUE(c.disarm(false));
    ASSERT_TRUE(c.setMode(NavState::Manual));
    EXPECT_STREQ(c.arm().message, "arm refused: throttle stick above 20 %");
    c.manualControlReceived(sticks(kT0, -1.f));
    EXPECT_TRUE(c.arm());
  }
  {  // home where it arms; before any state is known, at the first update
    Commander c;
    c.manualControlReceived(sticks(0));
    ASSERT_TRUE(c.arm());
    EXPECT_FALSE(c.home().valid);
    c.update(1000, at(Vec3(3.f, -4.f, -1.f), 0.5f));
    ASSERT_TRUE(c.home().valid);
    EXPECT_TRUE(c.home().position.isApprox(Vec3(3.f, -4.f, -1.f)));
    EXPECT_NEAR(c.home().yaw, 0.5f, 1e-6f);
    c.update(2000, at(Vec3(9.f, 9.f, -9.f)));  // moving does not move home
    EXPECT_TRUE(c.home().position.isApprox(Vec3(3.f, -4.f, -1.f)));
  }
}

TEST(Commander, VehicleCommands) {
  {
    Commander c = ready(Arming::NeverArmed);
    EXPECT_STREQ(c.handleCommand(vehicle_command::takeoff()).message, "takeoff refused: not armed");
    ASSERT_TRUE(c.handleCommand(vehicle_command::arm()));
    EXPECT_TRUE(c.armed());
    for (const VehicleCommand& cmd : {vehicle_command::land(), vehicle_command::returnToLaunch(),
                                      vehicle_command::reposition(Vec3(1.f, 1.f, -2.f))}) {
      EXPECT_FALSE(c.handleCommand(cmd));  // on the ground
    }
    EXPECT_STREQ(c.handleCommand(vehicle_command::land()).message, "land refused: not in the air");
    ASSERT_TRUE(c.handleCommand(vehicle_command::takeoff(5.f)));
    EXPECT_EQ(c.navState(), NavState::AutoTakeoff);
    EXPECT_TRUE(c.inAir());  // the takeoff has begun
    EXPECT_EQ(c.flightState(SetpointType::Takeoff), FlightState::Takeoff);
    c.takeoffComplete();
    EXPECT_EQ(c.navState(), NavState::AutoLoiter);
    EXPECT_EQ(c.flightState(SetpointType::Loiter), FlightState::Flying);
    // In the air: disarming needs the force value.
    EXPECT_STREQ(c.handleCommand(vehicle_command::disarm()).message,
                 "disarm refused: in the air (force it with param2 21196)");
    EXPECT_STREQ(c.handleCommand(vehicle_command::reposition(Vec3(kNaN, 1.f, -2.f))).message,
                 "reposition refused: x and y must be finite");
    ASSERT_TRUE(c.handleCommand(vehicle_command::reposition(Vec3(4.f, 1.f, kNaN), 1.f)));
    EXPECT_EQ(c.navState(), NavState::AutoLoiter);
    ASSERT_TRUE(c.handleCommand(vehicle_command::returnToLaunch()));
    EXPECT_EQ(c.navState(), NavState::AutoRtl);
    EXPECT_EQ(c.flightState(SetpointType::Land), FlightState::Landing);  // RTL's last phase
    ASSERT_TRUE(c.handleCommand(vehicle_command::land()));
    EXPECT_EQ(c.navState(), NavState::AutoLand);
    EXPECT_EQ(c.flightState(SetpointType::Land), FlightState::Landing);
    ASSERT_TRUE(c.handleCommand(vehicle_command::setMode(NavState::Posctl)));
    EXPECT_EQ(c.navState(), NavState::Posctl);
    ASSERT_TRUE(c.handleCommand(vehicle_command::disarm(true)));
    EXPECT_FALSE(c.armed());
    EXPECT_EQ(c.flightState(SetpointType::Idle), FlightState::Disarmed);
  }
  Commander c = ready(Arming::ArmedOnGround);
  EXPECT_EQ(c.flightState(SetpointType::Idle), FlightState::Armed);
  VehicleCommand bad = vehicle_command::setMode(NavState::Posctl);
  bad.param1 = 0.f;  // no custom mode flag
  EXPECT_STREQ(c.handleCommand(bad).message,
               "mode refused: only PX4 custom modes (base mode bit 1)");
  bad = vehicle_command::setMode(NavState::Posctl);
  bad.param2 = 12.f;
  EXPECT_STREQ(c.handleCommand(bad).message, "mode refused: unknown PX4 main mode");
  bad.param2 = kNaN;
  EXPECT_FALSE(c.handleCommand(bad));
  VehicleCommand arm = vehicle_command::arm();
  arm.param1 = 0.5f;
  EXPECT_FALSE(c.handleCommand(arm));
  VehicleCommand unknown;
  unknown.command = static_cast<VehicleCommandId>(999);
  EXPECT_STREQ(c.handleCommand(unknown).message, "command refused: not supported");
  EXPECT_TRUE(c.handleCommand(vehicle_command::disarm()));  // on the ground: no force needed
}

TEST(Commander, StartInAir) {
  Commander c;
  EXPECT_FALSE(c.startInAir(at(Vec3(0.f, 0.f, -2.f))));  // not armed
  ASSERT_TRUE(c.arm());
  VehicleState s = at(Vec3(0.f, 0.f, -1.f));
  s.velocity.x() = kNaN;
  EXPECT_FALSE(c.startInAir(s));
  s = at(Vec3(0.f, 0.f, -1.f));
  s.attitude = Quat(2.f, 0.f, 0.f, 0.f);  // not a unit quaternion
  EXPECT_FALSE(c.startInAir(s));
  EXPECT_TRUE(c.landed());
  ASSERT_TRUE(c.startInAir(at(Vec3(1.f, 2.f, -3.f), 0.25f)));
  EXPECT_TRUE(c.inAir());
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  EXPECT_TRUE(c.home().position.isApprox(Vec3(1.f, 2.f, -3.f)));
  EXPECT_FALSE(c.startInAir(at(Vec3(1.f, 2.f, -3.f))));  // already in the air
}

// Manual control lost in Position mode: Hold after COM_RC_LOSS_T, Land after a further
// COM_FAIL_ACT_T; the selected mode stays Position; a mode the requirements allow takes over.
TEST(Commander, ManualControlLossHoldsThenLands) {
  Commander c = ready(Arming::InAir);
  ASSERT_TRUE(c.setMode(NavState::Posctl));
  const CommanderParams& p = c.params();
  const auto us = [](float s) { return static_cast<uint64_t>(s * 1e6f); };
  const VehicleState s = at(Vec3(0.f, 0.f, -5.f));
  c.update(kT0 + us(p.rc_loss_timeout) - 1000, s);  // just within
  EXPECT_EQ(c.navState(), NavState::Posctl);
  EXPECT_EQ(c.status().failsafe, FailsafeReason::None);
  c.update(kT0 + us(p.rc_loss_timeout) + 1000, s);
  const uint64_t lost = kT0 + us(p.rc_loss_timeout) + 1000;
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  EXPECT_EQ(c.status().user_nav_state, NavState::Posctl);
  EXPECT_EQ(c.status().failsafe, FailsafeReason::ManualControlLost);
  c.update(lost + us(p.failsafe_delay) - 1000, s);
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  c.update(lost + us(p.failsafe_delay) + 1000, s);
  EXPECT_EQ(c.navState(), NavState::AutoLand);
  // Back to Position needs the sticks back; Hold needs nothing and ends the failsafe.
  EXPECT_FALSE(c.setMode(NavState::Posctl));
  EXPECT_EQ(c.navState(), NavState::AutoLand);
  ASSERT_TRUE(c.setMode(NavState::AutoLoiter));
  EXPECT_EQ(c.status().failsafe, FailsafeReason::None);
  // In an auto mode the sticks do not matter.
  c.update(lost + 60'000'000, s);
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  EXPECT_EQ(c.status().failsafe, FailsafeReason::None);
}

TEST(Commander, ManualControlLossOnTheGroundDisarms) {
  Commander c = ready(Arming::ArmedOnGround);
  ASSERT_TRUE(c.setMode(NavState::Altctl));
  c.update(kT0 + 2'000'000, at(Vec3::Zero()));
  EXPECT_FALSE(c.armed());
  EXPECT_EQ(c.status().failsafe, FailsafeReason::None);
}

// Offboard: entered only while the stream is faster than 2 Hz; lost after COM_OF_LOSS_T: Hold,
// then Land after COM_FAIL_ACT_T.
TEST(Commander, OffboardNeedsAStreamAndFailsSafe) {
  Commander c;
  c.update(kT0, at(Vec3::Zero()));
  ASSERT_TRUE(c.arm());
  c.takeoffStarted();
  c.offboardSetpointReceived(kT0);
  EXPECT_FALSE(c.setMode(NavState::Offboard));  // one setpoint is not a stream
  c.offboardSetpointReceived(kT0 + 600'000);    // 1.7 Hz
  c.update(kT0 + 600'000, at(Vec3::Zero()));
  EXPECT_STREQ(c.setMode(NavState::Offboard).message,
               "mode refused: no offboard setpoint stream above 2 Hz");
  c.offboardSetpointReceived(kT0 + 1'000'000);  // 2.5 Hz
  c.update(kT0 + 1'000'000, at(Vec3::Zero()));
  EXPECT_TRUE(c.setMode(NavState::Offboard));
  c.update(kT0 + 1'400'000, at(Vec3::Zero()));  // a gap shorter than COM_OF_LOSS_T: nothing
  EXPECT_EQ(c.navState(), NavState::Offboard);
  const uint64_t lost =
      kT0 + 1'000'000 + static_cast<uint64_t>(c.params().offboard_loss_timeout * 1e6f);
  c.update(lost + 1000, at(Vec3::Zero()));
  EXPECT_EQ(c.navState(), NavState::AutoLoiter);
  EXPECT_EQ(c.status().failsafe, FailsafeReason::OffboardLost);
  c.update(lost + 1000 + static_cast<uint64_t>(c.params().failsafe_delay * 1e6f) + 1000,
           at(Vec3::Zero()));
  EXPECT_EQ(c.navState(), NavState::AutoLand);
}

TEST(Commander, FailsafeDelayZeroLandsAtOnce) {
  Commander c;
  CommanderParams p;
  p.failsafe_delay = 0.f;
  ASSERT_TRUE(c.setParams(p));
  c.update(kT0, at(Vec3::Zero()));
  c.manualControlReceived(sticks(kT0));
  ASSERT_TRUE(c.arm());
  c.takeoffStarted();
  ASSERT_TRUE(c.setMode(NavState::Posctl));
  c.update(kT0 + 600'000, at(Vec3::Zero()));  // lost: Hold with no delay ...
  c.update(kT0 + 601'000, at(Vec3::Zero()));  // ... so Land at the next update
  EXPECT_EQ(c.navState(), NavState::AutoLand);
}

TEST(Commander, LandsAndDisarmsOnlyWhereItCanLand) {
  Commander c = ready(Arming::InAir);
  const float trigger = c.params().land_detector.trigger_time;
  // Hold does not land by itself: the detector does not run.
  for (int k = 0; k < 1000; ++k) {
    ASSERT_FALSE(c.checkLanded(0.02f, Vec3::Zero(), -0.1f, FlightState::Flying));
  }
  EXPECT_TRUE(c.armed());
  ASSERT_TRUE(c.setMode(NavState::AutoLand));
  int steps = 0;
  while (!c.checkLanded(0.02f, Vec3::Zero(), -0.1f, FlightState::Landing) && steps < 1000) ++steps;
  EXPECT_NEAR(0.02f * static_cast<float>(steps + 1), trigger, 0.021f);
  EXPECT_FALSE(c.armed());
  EXPECT_TRUE(c.landed());
  // Position mode lands by its sticks: the detector runs there too.
  c = ready(Arming::InAir);
  ASSERT_TRUE(c.setMode(NavState::Posctl));
  steps = 0;
  while (!c.checkLanded(0.02f, Vec3::Zero(), -0.1f, FlightState::Flying) && steps < 1000) ++steps;
  EXPECT_FALSE(c.armed());
}

TEST(Commander, RefusesBadParametersAsAWhole) {
  Commander c;
  CommanderParams p;
  p.rc_loss_timeout = -1.f;
  EXPECT_FALSE(c.setParams(p));
  p = CommanderParams{};
  p.failsafe_delay = kNaN;
  EXPECT_FALSE(c.setParams(p));
  p = CommanderParams{};
  p.land_detector.hover_thrust = 2.f;
  EXPECT_FALSE(c.setParams(p));
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::COM_OF_LOSS_T, 2.5f));
  ASSERT_TRUE(store.setFloat(ParamId::COM_FAIL_ACT_T, 3.f));
  ASSERT_TRUE(configure(c, store));
  EXPECT_FLOAT_EQ(c.params().offboard_loss_timeout, 2.5f);
  EXPECT_FLOAT_EQ(c.params().failsafe_delay, 3.f);
  EXPECT_FLOAT_EQ(c.params().rc_loss_timeout, store.getFloat(ParamId::COM_RC_LOSS_T));
}
