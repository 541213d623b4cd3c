#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>

#include "fullact/flight_controller/FlightController.hpp"
#include "rigid_body.hpp"

using namespace fullact;
using fullact::test::RigidBody;

namespace {

constexpr uint64_t kStepUs = 1000;  // the board calls at the 1 kHz rate loop

struct Sim {
  explicit Sim(const char* airframe = "paper_hexa.params") : fc(params) {
    EXPECT_TRUE(test::loadAirframe(params, airframe)) << airframe;
    body.fromParameters(params);
  }
  bool init() { return fc.init().ok; }
  // Runs for `seconds`; calls check(out) after each step if given.
  template <typename F>
  void run(double seconds, F&& check) {
    const int n = static_cast<int>(seconds * 1e6 / static_cast<double>(kStepUs));
    for (int k = 0; k < n; ++k) {
      const FlightControllerOutput& out = fc.update(t_us, body.state());
      check(out);
      body.step(fc.effectiveness(), out, static_cast<double>(kStepUs) * 1e-6);
      t_us += kStepUs;
    }
  }
  void run(double seconds) {
    run(seconds, [](const FlightControllerOutput&) {});
  }
  // Arm, take off, and wait until Flying (at most 20 s).
  bool takeoff() {
    if (!fc.arm().ok) return false;
    run(0.5);
    if (!fc.takeoff().ok) return false;
    for (int k = 0; k < 200 && fc.state() != FlightState::Flying; ++k) run(0.1);
    return fc.state() == FlightState::Flying;
  }
  Eigen::Vector3d error(const Vec3& target) const { return body.position - target.cast<double>(); }

  ParameterStore params;
  FlightController fc;
  RigidBody body;
  uint64_t t_us{1000000};
};

// Every rotor's command range from the parameters: [CA_ROTORn_MIN, 1], or [-1, 1] for a rotor whose
// CA_R_REV bit is set; the unused entries must stay 0.
class RotorRanges {
 public:
  explicit RotorRanges(const ParameterStore& p) {
    float count = 0.f, rev = 0.f;
    EXPECT_TRUE(p.getByName("CA_ROTOR_COUNT", &count));
    EXPECT_TRUE(p.getByName("CA_R_REV", &rev));
    count_ = static_cast<int>(count);
    for (int i = 0; i < count_; ++i) {
      const std::string name = "CA_ROTOR" + std::to_string(i) + "_MIN";
      EXPECT_TRUE(p.getByName(name.c_str(), &lo_[static_cast<size_t>(i)])) << name;
      if ((static_cast<int>(rev) >> i) & 1) {
        lo_[static_cast<size_t>(i)] = -1.f;
      }
    }
  }
  // Counts the commands of `out` outside their range.
  void check(const FlightControllerOutput& out) {
    ++checked_;
    if (out.count != count_) {
      ++violations_;
    }
    for (int i = 0; i < kMaxRotors; ++i) {
      const float u = out.u[static_cast<size_t>(i)];
      const bool ok = i < count_ ? (u >= lo_[static_cast<size_t>(i)] && u <= 1.f) : u == 0.f;
      violations_ += ok ? 0 : 1;
    }
  }
  int violations() const { return violations_; }
  int checked() const { return checked_; }

 private:
  int count_{0};
  std::array<float, kMaxRotors> lo_{};
  int violations_{0};
  int checked_{0};
};

// Minimum-tilt's character, checked at every attitude update against the desired thrust F_des
// (paper section 3): when the lateral limit takes the horizontal demand, level; otherwise it tilts
// toward the demand's horizontal direction, by less than full-tilt's chi (the angle of F_des from
// the vertical), just so much that the rest, |F_des| sin(mu) with mu = chi - lambda, is what the
// lateral limit gives at that attitude's normal thrust |F_des| cos(mu), in the body direction of
// the demand. Worst values seen.
struct MinimumTiltWatch {
  explicit MinimumTiltWatch(const LateralThrustLimit& limit) : limit_(limit) {}
  void check(const FlightControllerOutput& o) {
    const Vec3& f = o.thrust_ned;
    const float f_norm = f.norm();
    const float f_hor = std::hypot(f.x(), f.y());
    const float chi = std::atan2(f_hor, -f.z());
    const Tilt t = o.attitude_sp.tilt();
    over_full_tilt = std::fmax(over_full_tilt, t.angle - chi);
    if (o.attitude_sp.flags & kAttMinTiltLateralOnly) {
      ++level;
      level_tilt = std::fmax(level_tilt, t.angle);
      return;
    }
    if (t.angle < deg2rad(0.5f)) {
      return;  // (direction ill-defined)
    }
    ++tilted;
    const float heading = std::atan2(f.y(), f.x());
    direction_error = std::fmax(direction_error, std::fabs(wrapPi(t.direction - heading)));
    const float mu = chi - t.angle;
    const float limit = limit_.maxLateral(heading - o.yaw_sp, f_norm * std::cos(mu));
    lateral_error = std::fmax(lateral_error, std::fabs(f_norm * std::sin(mu) - limit) / limit);
  }
  int level{0};
  int tilted{0};
  float level_tilt{0.f};
  float over_full_tilt{-1.f};
  float direction_error{0.f};
  float lateral_error{0.f};

 private:
  const LateralThrustLimit& limit_;
};

TrajectorySetpoint positionSetpoint(const Vec3& p, float yaw = 0.f) {
  TrajectorySetpoint sp;
  sp.position = p;
  sp.yaw = yaw;
  return sp;
}

}  // namespace

TEST(FlightController, RefusesWithoutGeometry) {
  ParameterStore p;  // CA_ROTOR_COUNT = 0
  FlightController fc(p);
  EXPECT_FALSE(fc.init().ok);
  EXPECT_FALSE(fc.arm().ok);
  const FlightControllerOutput& out = fc.update(1000, VehicleState{});
  EXPECT_TRUE(out.flags & kFcNotInitialized);
  for (float u : out.u) EXPECT_EQ(u, 0.f);
}

TEST(FlightController, DisarmedZeroArmedIdle) {
  Sim s;
  ASSERT_TRUE(s.init());
  EXPECT_EQ(s.fc.state(), FlightState::Disarmed);
  const FlightControllerOutput out0 = s.fc.update(1000, s.body.state());
  EXPECT_EQ(out0.count, 6);
  for (float u : out0.u) EXPECT_EQ(u, 0.f);
  EXPECT_FALSE(s.fc.takeoff().ok);  // must arm first
  ASSERT_TRUE(s.fc.arm().ok);
  EXPECT_FALSE(s.fc.arm().ok);
  const FlightControllerOutput out1 = s.fc.update(2000, s.body.state());
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(out1.u[static_cast<size_t>(i)], 0.0225f);
  for (int i = 6; i < kMaxRotors; ++i) EXPECT_EQ(out1.u[static_cast<size_t>(i)], 0.f);
  EXPECT_FALSE(s.fc.land().ok);
  s.fc.disarm();
  const FlightControllerOutput out2 = s.fc.update(3000, s.body.state());
  for (float u : out2.u) EXPECT_EQ(u, 0.f);
  EXPECT_FALSE(out2.flags & kFcUnderactuated);
}

// Loop rates: 1 kHz calls run position at FA_POS_LOOP_HZ, attitude at FA_ATT_LOOP_HZ, rate every
// call.
TEST(FlightController, MultiRateScheduling) {
  for (float pos_hz : {50.f, 60.f, 100.f}) {
    Sim s;
    ASSERT_TRUE(s.params.setFloat(ParamId::FA_POS_LOOP_HZ, pos_hz).ok);
    ASSERT_TRUE(s.params.setFloat(ParamId::FA_ATT_LOOP_HZ, 250.f).ok);
    ASSERT_TRUE(s.init());
    ASSERT_TRUE(s.takeoff());
    int pos = 0, att = 0, rate = 0;
    s.run(2.0, [&](const FlightControllerOutput& o) {
      pos += (o.flags & kFcRanPosition) ? 1 : 0;
      att += (o.flags & kFcRanAttitude) ? 1 : 0;
      rate += (o.flags & kFcRanRate) ? 1 : 0;
    });
    EXPECT_NEAR(pos, 2.0 * pos_hz, 1.0) << pos_hz;
    EXPECT_NEAR(att, 500, 1);
    EXPECT_EQ(rate, 2000);
  }
}

TEST(FlightController, TakeoffHoverAndLand) {
  Sim s;
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  s.run(8.0);
  const Vec3 target(0.f, 0.f, -2.5f);  // MIS_TAKEOFF_ALT above the arming point
  EXPECT_LT(s.error(target).norm(), 0.05);
  EXPECT_LT(s.body.velocity.norm(), 0.05);
  // Hovering thrust equals the hover thrust of the airframe file.
  EXPECT_NEAR(-s.fc.output().thrust_ned.z(), 0.5316f, 0.01f);
  ASSERT_TRUE(s.fc.land().ok);
  bool saw_landing = false;
  for (int k = 0; k < 300 && s.fc.state() != FlightState::Disarmed; ++k) {
    saw_landing |= s.fc.state() == FlightState::Landing;
    s.run(0.1);
  }
  EXPECT_TRUE(saw_landing);
  EXPECT_EQ(s.fc.state(), FlightState::Disarmed);
  EXPECT_NEAR(s.body.position.z(), 0.0, 1e-9);
  for (float u : s.fc.output().u) EXPECT_EQ(u, 0.f);
}

// Hover and a position step converge with each attitude strategy, every rotor command within its
// CA_ROTORn limits all along; the strategies show their character on the way: zero-tilt stays
// level, full-tilt leans, minimum-tilt is level while the lateral limit takes the demand and
// otherwise leans less than full-tilt would (MinimumTiltWatch; the paper's numbers in
// MinimumTiltTiltsOnlyForWhatLateralThrustCannotGive).
class StrategyTest : public ::testing::TestWithParam<int> {};

TEST_P(StrategyTest, HoverAndStepConverge) {
  const int mode = GetParam();
  Sim s;
  ParamId att_mode{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att_mode));
  ASSERT_TRUE(s.params.setInt(att_mode, mode).ok);
  ASSERT_TRUE(s.params.setByName("FA_TILT_ANG", 3.f).ok);
  ASSERT_TRUE(s.params.setByName("FA_TILT_DIR", 45.f).ok);
  ASSERT_TRUE(s.params.setByName("FA_ROLL", 2.f).ok);
  ASSERT_TRUE(s.params.setByName("FA_PITCH", -2.f).ok);
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  s.run(6.0);
  const Vec3 hover(0.f, 0.f, -2.5f);
  EXPECT_LT(s.error(hover).norm(), 0.05) << "mode " << mode;

  const Vec3 target(2.f, 1.f, -3.f);
  TrajectorySetpoint sp = positionSetpoint(target, 0.3f);
  if (mode == 5) sp.attitude = quatFromEuler(deg2rad(3.f), 0.f, 0.3f);  // full pose
  s.fc.setSetpoint(sp);
  float max_tilt = 0.f;
  RotorRanges ranges(s.params);
  int invalid = 0;
  MinimumTiltWatch min_tilt(s.fc.lateralLimit());
  s.run(25.0, [&](const FlightControllerOutput& o) {
    ranges.check(o);
    invalid += (o.flags & kFcSetpointInvalid) ? 1 : 0;
    max_tilt = std::fmax(max_tilt, o.attitude_sp.tilt().angle);
    if (mode == 1 && (o.flags & kFcRanAttitude)) {
      min_tilt.check(o);
    }
  });
  EXPECT_EQ(ranges.violations(), 0) << "rotor commands outside CA_ROTORn_MIN..1, mode " << mode;
  EXPECT_EQ(ranges.checked(), 25000);
  EXPECT_EQ(invalid, 0) << "mode " << mode;
  EXPECT_LT(s.error(target).norm(), 0.05) << "mode " << mode;
  EXPECT_LT(s.body.velocity.norm(), 0.05) << "mode " << mode;
  const Vec3 e = eulerFromQuat(s.body.attitude.cast<float>());
  EXPECT_NEAR(wrapPi(e.z() - 0.3f), 0.f, deg2rad(1.f)) << "mode " << mode;
  EXPECT_EQ(static_cast<int>(s.fc.output().attitude_sp.strategy), mode);
  const float tilt_now = tiltOf(s.body.attitude.cast<float>()).angle;
  switch (mode) {
    case 0:  // full-tilt leans into the step
      EXPECT_GT(max_tilt, deg2rad(5.f));
      EXPECT_LT(tilt_now, deg2rad(0.5f));
      break;
    case 1:  // minimum-tilt: both regimes occur on the step (the tilted one for the first 0.1-0.25
             // s)
      EXPECT_GT(min_tilt.level, 100);
      EXPECT_GE(min_tilt.tilted, 10);
      EXPECT_LT(min_tilt.level_tilt, deg2rad(0.01f));
      EXPECT_LT(min_tilt.over_full_tilt, 1e-4f);
      EXPECT_LT(min_tilt.direction_error, deg2rad(0.5f));
      EXPECT_LT(min_tilt.lateral_error, 0.01f);
      break;
    case 2:  // zero-tilt stays level throughout
      EXPECT_LT(max_tilt, deg2rad(0.01f));
      EXPECT_LT(tilt_now, deg2rad(0.2f));
      break;
    case 3:  // fixed-tilt holds its tilt
      EXPECT_NEAR(tilt_now, deg2rad(3.f), deg2rad(0.2f));
      break;
    case 4:
      EXPECT_NEAR(e.x(), deg2rad(2.f), deg2rad(0.2f));
      EXPECT_NEAR(e.y(), deg2rad(-2.f), deg2rad(0.2f));
      break;
    case 5: EXPECT_NEAR(e.x(), deg2rad(3.f), deg2rad(0.2f)); break;
    default: break;
  }
}

INSTANTIATE_TEST_SUITE_P(AllAttitudeStrategies, StrategyTest, ::testing::Range(0, 6));

// Minimum-tilt (paper section 3) holding position against a steady wind force, with the paper's
// constant lateral limit FA_LAT_MAX = 0.12 (16.44 N, within what the airframe has in every
// direction):
// - 8 N of wind fits the limit: zero tilt, the lateral thrust does it all;
// - 30 N does not: the tilt is lambda = chi - mu with chi = atan(30 / 72.83) = 22.39 deg (the tilt
//   full-tilt flies in the same wind) and mu = asin(16.44 / |F|), |F| = sqrt(30^2 + 72.83^2) =
//   78.77 N: mu = 12.05 deg, lambda = 10.34 deg, leaning the same way as full-tilt.
TEST(FlightController, MinimumTiltTiltsOnlyForWhatLateralThrustCannotGive) {
  const double weight = 7.427 * static_cast<double>(kGravity);
  struct Hold {
    float tilt_sp;
    float tilt;  // of the vehicle
    float direction;
    uint16_t flags;
    int violations;
  };
  auto hold = [&](int mode, double wind_n) {
    Sim s;
    ParamId att_mode{};
    EXPECT_TRUE(findParam("FA_ATT_MODE", &att_mode));
    EXPECT_TRUE(s.params.setInt(att_mode, mode).ok);
    EXPECT_TRUE(s.params.setFloat(ParamId::FA_LAT_MAX, 0.12f).ok);
    EXPECT_TRUE(s.init());
    EXPECT_TRUE(s.takeoff());
    const Vec3 target(0.f, 0.f, -2.5f);
    s.fc.setSetpoint(positionSetpoint(target));
    s.body.wind_force = Eigen::Vector3d(0.0, wind_n, 0.0);  // from the west: thrust must lean west
    RotorRanges ranges(s.params);
    s.run(20.0, [&](const FlightControllerOutput& o) { ranges.check(o); });
    EXPECT_LT(s.error(target).norm(), 0.05) << mode << " " << wind_n;
    const Tilt t = s.fc.output().attitude_sp.tilt();
    return Hold{t.angle, tiltOf(s.body.attitude.cast<float>()).angle, t.direction,
                s.fc.output().attitude_sp.flags, ranges.violations()};
  };

  const Hold light = hold(1, 8.0);
  EXPECT_LT(light.tilt_sp, deg2rad(0.01f));
  EXPECT_LT(light.tilt, deg2rad(0.05f));
  EXPECT_TRUE(light.flags & kAttMinTiltLateralOnly);
  EXPECT_EQ(light.violations, 0);

  const Hold strong = hold(1, 30.0);
  const Hold full = hold(0, 30.0);
  const double f_norm = std::hypot(30.0, weight);
  const double chi = std::atan2(30.0, weight);
  const double mu = std::asin(0.12 * 6.0 * 26.365 * std::cos(deg2rad(30.0)) / f_norm);
  EXPECT_NEAR(chi, deg2rad(22.39), deg2rad(0.01));
  EXPECT_NEAR(chi - mu, deg2rad(10.34), deg2rad(0.01));
  EXPECT_FALSE(strong.flags & kAttMinTiltLateralOnly);
  EXPECT_NEAR(strong.tilt_sp, chi - mu, deg2rad(0.2));
  EXPECT_NEAR(strong.tilt, chi - mu, deg2rad(0.3));
  EXPECT_NEAR(full.tilt_sp, chi, deg2rad(0.2));
  EXPECT_LT(strong.tilt_sp, full.tilt_sp - deg2rad(10.f));
  EXPECT_NEAR(strong.direction, deg2rad(-90.f), deg2rad(1.f));  // leaning west, as full-tilt
  EXPECT_NEAR(wrapPi(strong.direction - full.direction), 0.f, deg2rad(1.f));
  EXPECT_EQ(strong.violations, 0);
  EXPECT_EQ(full.violations, 0);
}

// Switching FA_ATT_MODE and FA_THR_MODE in flight: taken up at the next update, the attitude
// setpoint never steps faster than FA_SW_RATE, and the vehicle keeps its position.
TEST(FlightController, StrategySwitchInFlightIsBumpless) {
  Sim s;
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  TrajectorySetpoint sp;  // constant sideways acceleration demand: full-tilt leans, zero-tilt not
  sp.position = Vec3(0.f, 0.f, -2.5f);
  s.body.wind_force = Eigen::Vector3d(8.0, 0.0, 0.0);  // needs a lateral force to hold position
  s.fc.setSetpoint(sp);
  s.run(10.0);
  const float tilt_before = s.fc.output().attitude_sp.tilt().angle;
  EXPECT_GT(tilt_before, deg2rad(3.f));
  ParamId att_mode{}, thr_mode{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att_mode));
  ASSERT_TRUE(findParam("FA_THR_MODE", &thr_mode));
  ASSERT_TRUE(s.params.setInt(att_mode, 2).ok);  // zero-tilt
  ASSERT_TRUE(s.params.setInt(thr_mode, 2).ok);
  Quat last = s.fc.output().attitude_sp.q;
  float max_step = 0.f;
  s.run(10.0, [&](const FlightControllerOutput& o) {
    if (o.flags & kFcRanAttitude) {
      max_step = std::fmax(max_step, angleBetween(last, o.attitude_sp.q));
      last = o.attitude_sp.q;
    }
  });
  EXPECT_EQ(s.fc.output().attitude_sp.strategy, AttitudeStrategy::ZeroTilt);
  EXPECT_LT(s.fc.output().attitude_sp.tilt().angle, deg2rad(0.01f));
  // 30 deg/s at 250 Hz.
  EXPECT_LE(max_step, deg2rad(30.f) / 250.f * 1.05f);
  EXPECT_LT(s.error(Vec3(0.f, 0.f, -2.5f)).norm(), 0.05);
}

TEST(FlightController, RefusedParameterKeepsOldValue) {
  Sim s;
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  s.run(5.0);
  // Each value is within its own bounds, but together the hover thrust lies below the minimum: the
  // set is refused as a whole (every module keeps the values in force, none flies a mix), with the
  // parameter named; a gain changed in the same push waits too.
  const float thr_min = s.fc.positionControl().thrustMin();
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_THR_MIN, 0.45f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_THR_HOVER, 0.4f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MC_ROLL_P, 5.f).ok);
  EXPECT_FALSE(FlightController::checkParameters(s.params));
  s.run(0.01);
  EXPECT_TRUE(s.fc.output().flags & kFcParamRejected);
  EXPECT_NE(std::string(s.fc.output().param_message).find("MPC_THR_HOVER"), std::string::npos);
  EXPECT_FLOAT_EQ(s.fc.positionControl().hoverThrust(), 0.5316f);
  EXPECT_FLOAT_EQ(s.fc.positionControl().thrustMin(), thr_min);
  EXPECT_FLOAT_EQ(s.fc.config().attitude.gain.x(), 6.5f);
  s.run(3.0);
  EXPECT_LT(s.error(Vec3(0.f, 0.f, -2.5f)).norm(), 0.05);
  // A consistent set is accepted and clears the flag.
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_THR_MIN, 0.1f).ok);
  EXPECT_TRUE(FlightController::checkParameters(s.params));
  s.run(0.01);
  EXPECT_FALSE(s.fc.output().flags & kFcParamRejected);
  EXPECT_FLOAT_EQ(s.fc.positionControl().hoverThrust(), 0.4f);
  EXPECT_FLOAT_EQ(s.fc.positionControl().thrustMin(), 0.1f);
  EXPECT_FLOAT_EQ(s.fc.config().attitude.gain.x(), 5.f);
}

TEST(FlightController, GainChangeTakesEffectAtNextUpdate) {
  Sim s;
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_TILTMAX_AIR, 25.f).ok);
  s.run(0.001);
  EXPECT_FLOAT_EQ(s.fc.positionControl().tiltLimit(), deg2rad(25.f));
}

// An underactuated airframe (flat hexarotor) reports it and flies full-tilt whatever FA_ATT_MODE.
TEST(FlightController, UnderactuatedFallsBackToFullTilt) {
  Sim s("hexa_x.params");
  ParamId att_mode{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att_mode));
  ASSERT_TRUE(s.params.setInt(att_mode, 2).ok);
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  const Vec3 target(1.f, -1.f, -2.5f);
  s.fc.setSetpoint(positionSetpoint(target));
  s.run(20.0);
  EXPECT_TRUE(s.fc.output().flags & kFcUnderactuated);
  EXPECT_EQ(s.fc.output().attitude_sp.strategy, AttitudeStrategy::FullTilt);
  EXPECT_LT(s.error(target).norm(), 0.05);
}

// Bad setpoints fall back to a failsafe hold with a flag; a NaN attitude holds the last commands.
TEST(FlightController, InvalidSetpointAndState) {
  Sim s;
  ASSERT_TRUE(s.init());
  ASSERT_TRUE(s.takeoff());
  s.run(3.0);
  TrajectorySetpoint bad;
  bad.position = Vec3(1.f, kNaN, -2.f);  // x without y
  s.fc.setSetpoint(bad);
  bool flagged = false;
  s.run(3.0,
        [&](const FlightControllerOutput& o) { flagged |= (o.flags & kFcSetpointInvalid) != 0; });
  EXPECT_TRUE(flagged);
  EXPECT_LT(s.body.velocity.norm(), 0.05);
  VehicleState st = s.body.state();
  const FlightControllerOutput before = s.fc.update(s.t_us, st);
  st.attitude = Quat(kNaN, 0.f, 0.f, 0.f);
  const FlightControllerOutput& after = s.fc.update(s.t_us + 1000, st);
  EXPECT_TRUE(after.flags & kFcStateInvalid);
  EXPECT_EQ(after.u, before.u);
}

TEST(FlightController, LateralLimitFromParameter) {
  Sim s;
  ASSERT_TRUE(s.params.setFloat(ParamId::FA_LAT_MAX, 0.1f).ok);
  ASSERT_TRUE(s.init());
  EXPECT_FALSE(s.fc.lateralLimit().isTable());
  EXPECT_FLOAT_EQ(s.fc.lateralLimit().constant(), 0.1f);
  ASSERT_TRUE(s.params.setFloat(ParamId::FA_LAT_MAX, -1.f).ok);
  s.fc.update(1000, s.body.state());
  EXPECT_TRUE(s.fc.lateralLimit().isTable());
  // Paper hexarotor: 0.254-0.294 of the weight at hover (docs/design.md, "Reference figures") =
  // 0.135-0.156 normalized.
  const float at_hover = s.fc.lateralLimit().minOverDirections(0.5316f);
  EXPECT_GT(at_hover, 0.12f);
  EXPECT_LT(at_hover, 0.17f);
}

// Simulations that start in the air: straight to Flying, holding the given position.
TEST(FlightController, StartInAir) {
  Sim s;
  ASSERT_TRUE(s.init());
  s.body.position = Eigen::Vector3d(1.0, 2.0, -10.0);
  VehicleState st = s.body.state();
  EXPECT_FALSE(s.fc.startInAir(st).ok);  // not armed
  ASSERT_TRUE(s.fc.arm().ok);
  st.position.x() = kNaN;
  EXPECT_FALSE(s.fc.startInAir(st).ok);
  ASSERT_TRUE(s.fc.startInAir(s.body.state()).ok);
  EXPECT_EQ(s.fc.state(), FlightState::Flying);
  s.run(5.0);
  EXPECT_LT(s.error(Vec3(1.f, 2.f, -10.f)).norm(), 0.05);
}

// NaN yaw means "not controlled" (PX4): the heading is left where it is, not turned to North.
TEST(FlightController, UncontrolledYawKeepsTheHeading) {
  Sim s;
  ASSERT_TRUE(s.init());
  s.body.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  ASSERT_TRUE(s.takeoff());
  TrajectorySetpoint sp;
  sp.position = Vec3(1.f, 0.5f, -3.f);  // yaw stays NaN
  s.fc.setSetpoint(sp);
  s.run(8.0);
  const double yaw = std::atan2(
      2.0 * (s.body.attitude.w() * s.body.attitude.z() + s.body.attitude.x() * s.body.attitude.y()),
      1.0 - 2.0 * (s.body.attitude.y() * s.body.attitude.y() +
                   s.body.attitude.z() * s.body.attitude.z()));
  EXPECT_NEAR(yaw, 1.0, 0.05);
  EXPECT_LT(s.error(sp.position).norm(), 0.1);
}

namespace {

// A field of every part of the configuration (config() assembles it from the modules).
void expectConfigOf(const FlightControllerConfig& got, const ParameterStore& store) {
  FlightControllerConfig want;
  readParams(store, want);
  EXPECT_EQ(got.controller.lat_max, want.controller.lat_max);
  EXPECT_EQ(got.controller.rate_loop_hz, want.controller.rate_loop_hz);
  EXPECT_EQ(got.position.hover_thrust, want.position.hover_thrust);
  EXPECT_EQ(got.position.vel_p, want.position.vel_p);
  EXPECT_EQ(got.attitude_setpoint.strategy, want.attitude_setpoint.strategy);
  EXPECT_EQ(got.thrust_setpoint.strategy, want.thrust_setpoint.strategy);
  EXPECT_EQ(got.attitude.gain, want.attitude.gain);
  EXPECT_EQ(got.rate.gain_p, want.rate.gain_p);
  EXPECT_EQ(got.allocation.method, want.allocation.method);
  EXPECT_EQ(got.allocation.priority, want.allocation.priority);
  EXPECT_EQ(got.commander.rc_loss_timeout, want.commander.rc_loss_timeout);
  EXPECT_EQ(got.failure_detector.delay, want.failure_detector.delay);
  EXPECT_EQ(got.failure_flight.enabled, want.failure_flight.enabled);
  EXPECT_EQ(got.navigator.acceptance_radius, want.navigator.acceptance_radius);
  EXPECT_EQ(got.tasks.manual.vel_manual, want.tasks.manual.vel_manual);
  EXPECT_EQ(got.tasks.autos.trajectory.cruise_xy, want.tasks.autos.trajectory.cruise_xy);
  EXPECT_EQ(got.tasks.autos.takeoff.speed, want.tasks.autos.takeoff.speed);
  EXPECT_EQ(got.tasks.autos.land_speed, want.tasks.autos.land_speed);
}

}  // namespace

// The parameters in force are kept once, in the modules: config() gives what the store says after
// init() and after a push in flight, and CA_PRIO stays the configured one while a rotor failure has
// the allocation fly the failure flight's priority.
TEST(FlightController, ConfigIsWhatTheModulesWereGiven) {
  Sim s;
  ASSERT_TRUE(s.params.setFloat(ParamId::MC_ROLLRATE_P, 0.2f).ok);
  ASSERT_TRUE(s.params.setInt(ParamId::CA_PRIO, 2).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::FA_LAT_MAX, 0.2f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::COM_RC_LOSS_T, 1.f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::FA_FD_DELAY, 0.3f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::NAV_ACC_RAD, 3.f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_XY_CRUISE, 6.f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_TKO_SPEED, 2.f).ok);
  ASSERT_TRUE(s.init());
  expectConfigOf(s.fc.config(), s.params);
  EXPECT_EQ(s.fc.config().allocation.priority, AllocationPriority::TorqueThrustLateral);
  ASSERT_TRUE(s.takeoff());
  ASSERT_TRUE(s.params.setInt(ParamId::CA_METHOD, 0).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MPC_XY_CRUISE, 4.f).ok);
  ASSERT_TRUE(s.params.setFloat(ParamId::MC_ROLLRATE_P, 0.18f).ok);
  s.run(0.01);
  expectConfigOf(s.fc.config(), s.params);
  EXPECT_FLOAT_EQ(s.fc.config().tasks.autos.trajectory.cruise_xy, 4.f);
  ASSERT_TRUE(s.fc.setFailedRotors(1u << 1).ok);
  s.run(0.01);
  EXPECT_EQ(s.fc.config().allocation.priority, AllocationPriority::TorqueThrustLateral);
  expectConfigOf(s.fc.config(), s.params);
}
