// Attitude Setpoint Generator: hand-computed cases, properties over random inputs, switching,
// edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "support/random.hpp"

using namespace fullact;

namespace {

constexpr int kRandomCases = 10000;

AttitudeSetpointParams withStrategy(AttitudeStrategy s) {
  AttitudeSetpointParams p;
  p.strategy = s;
  return p;
}

Quat steadyTarget(AttitudeStrategy s, const Vec3& thrust, float yaw, const LateralThrustLimit* lim,
                  AttitudeSetpointParams p = {}) {
  p.strategy = s;
  AttitudeSetpointInput in;
  in.thrust_ned = thrust;
  in.yaw = yaw;
  return AttitudeSetpointGenerator::target(p, in, lim);
}

float tiltDeg(const Quat& q) { return rad2deg(tiltOf(q).angle); }

void expectOrthonormal(const Quat& q) {
  const Mat3 r = q.toRotationMatrix();
  EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-5f);
  EXPECT_NEAR(r.determinant(), 1.f, 1e-5f);
}

LateralThrustLimit constantLimit(float v) {
  LateralThrustLimit l;
  EXPECT_TRUE(l.setConstant(v).ok);
  return l;
}

}  // namespace

// ---- hand-computed cases (docs/design.md, "Reference figures")
// ------------------------------------------------

TEST(AttitudeSetpointWorked, FullAndMinimumTiltOneOneAcceleration) {
  // Desired acceleration (1, 1, 0) m/s^2: thrust proportional to (1, 1, -g), lateral limit 0.5
  // m/s^2.
  const Vec3 thrust(1.f, 1.f, -kGravity);
  const LateralThrustLimit lim = constantLimit(0.5f);
  EXPECT_NEAR(tiltDeg(steadyTarget(AttitudeStrategy::FullTilt, thrust, 0.f, &lim)), 8.206f, 2e-3f);
  EXPECT_NEAR(tiltDeg(steadyTarget(AttitudeStrategy::MinimumTilt, thrust, 0.f, &lim)), 5.313f,
              2e-3f);
}

TEST(AttitudeSetpointWorked, FullAndMinimumTiltForwardAcceleration) {
  const Vec3 thrust(1.f, 0.f, -kGravity);
  const LateralThrustLimit lim = constantLimit(0.5f);
  EXPECT_NEAR(tiltDeg(steadyTarget(AttitudeStrategy::FullTilt, thrust, 0.f, &lim)), 5.822f, 2e-3f);
  EXPECT_NEAR(tiltDeg(steadyTarget(AttitudeStrategy::MinimumTilt, thrust, 0.f, &lim)), 2.915f,
              2e-3f);
}

// The heading alone (the position loop's) is the ZYX yaw exactly, in the singular branches (pitch
// within 1e-3 rad of +-90 deg, all rotation put in yaw) too.
TEST(EulerAngles, YawFromQuatIsTheEulerYaw) {
  EXPECT_NEAR(yawFromQuat(quatFromEuler(0.1f, 0.2f, 0.7f)), 0.7f, 1e-6f);
  EXPECT_NEAR(yawFromQuat(quatFromEuler(0.f, 0.f, -2.5f)), -2.5f, 1e-6f);
  test::Rng rng(23u);
  int singular = 0;
  for (int i = 0; i < kRandomCases; ++i) {
    Quat q = rng.quat();
    if (i % 2 == 1) {
      // Near the singularity: pitch within 2e-3 rad of +-90 deg.
      const float pitch = (i % 4 == 1 ? 1.f : -1.f) * (kPi / 2.f - rng.uniform(0.f, 2e-3f));
      q = quatFromEuler(rng.uniform(-kPi, kPi), pitch, rng.uniform(-kPi, kPi));
    }
    const Vec3 e = eulerFromQuat(q);
    singular += eulerSingular(e.y()) ? 1 : 0;
    EXPECT_EQ(yawFromQuat(q), e.z()) << "case " << i;
  }
  EXPECT_GT(singular, kRandomCases / 8);  // both kinds of case were met
  EXPECT_LT(singular, kRandomCases / 2);
}

TEST(AttitudeSetpointWorked, FullTiltPointsBodyZAgainstThrust) {
  // Forward thrust at yaw 0 pitches the nose down: negative pitch of atan(0.1 / 0.5).
  const Quat q = steadyTarget(AttitudeStrategy::FullTilt, Vec3(0.1f, 0.f, -0.5f), 0.f, nullptr);
  const Vec3 e = eulerFromQuat(q);
  EXPECT_NEAR(e.x(), 0.f, 1e-6f);
  EXPECT_NEAR(e.y(), -std::atan(0.2f), 1e-6f);
  EXPECT_NEAR(e.z(), 0.f, 1e-6f);
  // East thrust rolls right (positive roll).
  const Vec3 e2 =
      eulerFromQuat(steadyTarget(AttitudeStrategy::FullTilt, Vec3(0.f, 0.1f, -0.5f), 0.f, nullptr));
  EXPECT_NEAR(e2.x(), std::atan(0.2f), 1e-6f);
}

TEST(AttitudeSetpointWorked, ZeroTiltIsYawOnly) {
  const float yaw = deg2rad(30.f);
  const Mat3 r = steadyTarget(AttitudeStrategy::ZeroTilt, Vec3(0.3f, -0.2f, -0.5f), yaw, nullptr)
                     .toRotationMatrix();
  Mat3 expected;
  expected << std::cos(yaw), -std::sin(yaw), 0.f, std::sin(yaw), std::cos(yaw), 0.f, 0.f, 0.f, 1.f;
  EXPECT_LT((r - expected).norm(), 1e-6f);
}

TEST(AttitudeSetpointWorked, FixedTiltLeansThrustTowardDirection) {
  AttitudeSetpointParams p;
  p.tilt_angle = deg2rad(7.5f);
  p.tilt_direction = deg2rad(90.f);  // thrust leans East: a roll to the right at yaw 0
  const Quat q = steadyTarget(AttitudeStrategy::FixedTilt, Vec3(0.f, 0.f, -0.5f), 0.f, nullptr, p);
  const Vec3 e = eulerFromQuat(q);
  EXPECT_NEAR(rad2deg(e.x()), 7.5f, 1e-4f);
  EXPECT_NEAR(rad2deg(e.y()), 0.f, 1e-4f);
  // The same tilt at yaw 90 deg becomes a pitch-down (the nose points East).
  const Vec3 e90 = eulerFromQuat(
      steadyTarget(AttitudeStrategy::FixedTilt, Vec3(0.f, 0.f, -0.5f), deg2rad(90.f), nullptr, p));
  EXPECT_NEAR(rad2deg(e90.x()), 0.f, 1e-4f);
  EXPECT_NEAR(rad2deg(e90.y()), -7.5f, 1e-4f);
  EXPECT_NEAR(rad2deg(e90.z()), 90.f, 1e-4f);
}

TEST(AttitudeSetpointWorked, FixedAttitudeIsPaperEulerMatrix) {
  AttitudeSetpointParams p;
  p.roll = deg2rad(5.f);
  p.pitch = deg2rad(-3.f);
  const float yaw = deg2rad(40.f);
  const Mat3 r =
      steadyTarget(AttitudeStrategy::FixedAttitude, Vec3(0.f, 0.f, -0.5f), yaw, nullptr, p)
          .toRotationMatrix();
  const float cph = std::cos(p.roll), sph = std::sin(p.roll), cth = std::cos(p.pitch),
              sth = std::sin(p.pitch), cps = std::cos(yaw), sps = std::sin(yaw);
  Mat3 expected;  // the paper's fixed-attitude equation, term by term
  expected << cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps,  //
      cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps,          //
      -sth, sph * cth, cph * cth;
  EXPECT_LT((r - expected).norm(), 1e-6f);
}

// ---- PX4 bodyzToAttitude edge cases ------------------------------------------------------------

TEST(AttitudeSetpointEdges, ZeroThrustIsLevelAtYaw) {
  const float yaw = 1.2f;
  for (auto s : {AttitudeStrategy::FullTilt, AttitudeStrategy::MinimumTilt}) {
    uint16_t flags = 0;
    AttitudeSetpointInput in;
    in.thrust_ned = Vec3::Zero();
    in.yaw = yaw;
    const Quat q = AttitudeSetpointGenerator::target(withStrategy(s), in, nullptr, &flags);
    EXPECT_LT(angleBetween(q, quatFromYaw(yaw)), 1e-5f);
    EXPECT_TRUE(flags & kAttZeroThrust);
  }
}

TEST(AttitudeSetpointEdges, ThrustInHorizontalPlaneGivesXAxisDown) {
  const Quat q = steadyTarget(AttitudeStrategy::FullTilt, Vec3(0.f, 1.f, 0.f), 0.3f, nullptr);
  const Mat3 r = q.toRotationMatrix();
  EXPECT_TRUE(isFinite(q));
  EXPECT_LT((r.col(0) - Vec3(0.f, 0.f, 1.f)).norm(), 1e-6f);
  EXPECT_LT((r.col(2) - Vec3(0.f, -1.f, 0.f)).norm(), 1e-6f);
  expectOrthonormal(q);
}

TEST(AttitudeSetpointEdges, InvertedThrustKeepsNoseToFront) {
  const float yaw = 0.7f;
  const Mat3 r = steadyTarget(AttitudeStrategy::FullTilt, Vec3(0.f, 0.f, 0.5f), yaw, nullptr)
                     .toRotationMatrix();
  EXPECT_LT((r.col(2) - Vec3(0.f, 0.f, -1.f)).norm(), 1e-6f);
  EXPECT_LT((r.col(0) - Vec3(std::cos(yaw), std::sin(yaw), 0.f)).norm(), 1e-6f);
}

TEST(AttitudeSetpointEdges, UnderactuatedFallsBackToFullTilt) {
  AttitudeSetpointGenerator gen;
  ASSERT_TRUE(gen.setParams(withStrategy(AttitudeStrategy::ZeroTilt)).ok);
  gen.setFullyActuated(false);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.2f, 0.f, -0.5f);
  in.dt = 0.004f;
  const AttitudeSetpoint out = gen.update(in);
  EXPECT_EQ(out.strategy, AttitudeStrategy::FullTilt);
  EXPECT_TRUE(out.flags & kAttUnderactuated);
  EXPECT_NEAR(out.tilt().angle, std::atan(0.4f), 1e-6f);
}

// ---- properties over random inputs -------------------------------------------------------------

class AttitudeStrategyProperties : public ::testing::TestWithParam<AttitudeStrategy> {};

TEST_P(AttitudeStrategyProperties, OrthonormalAndYawKept) {
  test::Rng rng(1234u + static_cast<uint32_t>(GetParam()));
  const LateralThrustLimit lim = constantLimit(0.15f);
  for (int i = 0; i < kRandomCases; ++i) {
    AttitudeSetpointParams p;
    p.tilt_angle = rng.uniform(0.f, deg2rad(60.f));
    p.tilt_direction = rng.uniform(-kPi, kPi);
    p.roll = rng.uniform(-deg2rad(60.f), deg2rad(60.f));
    p.pitch = rng.uniform(-deg2rad(60.f), deg2rad(60.f));
    const Vec3 thrust = rng.thrustDemand();
    const float yaw = rng.uniform(-kPi, kPi);
    AttitudeSetpointInput in;
    in.thrust_ned = thrust;
    in.yaw = yaw;
    in.q_pose = rng.quat();
    p.strategy = GetParam();
    const Quat q = AttitudeSetpointGenerator::target(p, in, &lim);
    ASSERT_TRUE(isFinite(q));
    expectOrthonormal(q);
    if (GetParam() != AttitudeStrategy::FullPose) {
      // The x axis points toward the requested yaw: ZYX yaw equals the request.
      EXPECT_NEAR(wrapPi(eulerFromQuat(q).z() - yaw), 0.f, 2e-4f) << "case " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllStrategies, AttitudeStrategyProperties,
                         ::testing::Values(AttitudeStrategy::FullTilt,
                                           AttitudeStrategy::MinimumTilt,
                                           AttitudeStrategy::ZeroTilt, AttitudeStrategy::FixedTilt,
                                           AttitudeStrategy::FixedAttitude,
                                           AttitudeStrategy::FullPose),
                         [](const ::testing::TestParamInfo<AttitudeStrategy>& tp) {
                           return std::string(toString(tp.param));
                         });

TEST(AttitudeSetpointProperties, FullTiltTiltIsThrustAngle) {
  test::Rng rng(11u);
  for (int i = 0; i < kRandomCases; ++i) {
    const Vec3 t = rng.thrustDemand(2.f);
    const Quat q = steadyTarget(AttitudeStrategy::FullTilt, t, rng.uniform(-kPi, kPi), nullptr);
    const Tilt tilt = tiltOf(q);
    EXPECT_NEAR(tilt.angle, std::atan2(std::hypot(t.x(), t.y()), -t.z()), 2e-4f);
    // Thrust axis -z_B parallel to the demand.
    EXPECT_LT(((q * Vec3(0.f, 0.f, -1.f)) - t.normalized()).norm(), 1e-5f);
  }
}

TEST(AttitudeSetpointProperties, MinimumTiltSmallerThanFullTiltSameDirection) {
  test::Rng rng(12u);
  for (int i = 0; i < kRandomCases; ++i) {
    const float l_max = rng.uniform(0.f, 0.3f);
    const LateralThrustLimit lim = constantLimit(l_max);
    const Vec3 t = rng.thrustDemand(1.f);
    const float yaw = rng.uniform(-kPi, kPi);
    const Tilt full = tiltOf(steadyTarget(AttitudeStrategy::FullTilt, t, yaw, &lim));
    const Quat q_min = steadyTarget(AttitudeStrategy::MinimumTilt, t, yaw, &lim);
    const Tilt min = tiltOf(q_min);
    EXPECT_LE(min.angle, full.angle + 1e-5f);
    const float f = t.norm(), h = std::hypot(t.x(), t.y());
    const float expected = h <= l_max ? 0.f : std::atan2(h, -t.z()) - std::asin(l_max / f);
    EXPECT_NEAR(min.angle, expected, 3e-4f) << "case " << i;
    if (min.angle > 1e-3f) {
      EXPECT_NEAR(wrapPi(min.direction - full.direction), 0.f, 1e-3f);
    }
    // The lateral part of the demand in the minimum-tilt body frame uses exactly the limit.
    const Vec3 body = q_min.conjugate() * t;
    if (h > l_max) {
      EXPECT_NEAR(std::hypot(body.x(), body.y()), l_max, 2e-4f);
    }
  }
}

TEST(AttitudeSetpointProperties, ZeroFixedTiltFixedAttitudeAsSet) {
  test::Rng rng(13u);
  for (int i = 0; i < kRandomCases; ++i) {
    const Vec3 t = rng.thrustDemand();
    const float yaw = rng.uniform(-kPi, kPi);
    AttitudeSetpointParams p;
    p.tilt_angle = rng.uniform(0.001f, deg2rad(60.f));
    p.tilt_direction = rng.uniform(-kPi, kPi);
    p.roll = rng.uniform(-deg2rad(60.f), deg2rad(60.f));
    p.pitch = rng.uniform(-deg2rad(60.f), deg2rad(60.f));

    const Quat zero = steadyTarget(AttitudeStrategy::ZeroTilt, t, yaw, nullptr, p);
    EXPECT_LT(((zero * Vec3::UnitZ()) - Vec3::UnitZ()).norm(), 1e-6f);

    const Tilt ft = tiltOf(steadyTarget(AttitudeStrategy::FixedTilt, t, yaw, nullptr, p));
    EXPECT_NEAR(ft.angle, p.tilt_angle, 2e-4f);
    EXPECT_NEAR(wrapPi(ft.direction - p.tilt_direction), 0.f, 2e-4f);

    const Vec3 e = eulerFromQuat(steadyTarget(AttitudeStrategy::FixedAttitude, t, yaw, nullptr, p));
    EXPECT_NEAR(e.x(), p.roll, 1e-4f);
    EXPECT_NEAR(e.y(), p.pitch, 1e-4f);
  }
}

// ---- generator: validation, invalid input, capture, bumpless switching ----------------------

TEST(AttitudeSetpointGeneratorTest, RejectsOutOfRangeParamsAndKeepsOld) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointParams good;
  good.strategy = AttitudeStrategy::FixedTilt;
  good.tilt_angle = deg2rad(10.f);
  ASSERT_TRUE(gen.setParams(good).ok);
  AttitudeSetpointParams bad = good;
  bad.tilt_angle = deg2rad(95.f);
  const Result r = gen.setParams(bad);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::string(r.message).find("FA_TILT_ANG"), std::string::npos);
  bad = good;
  bad.strategy = static_cast<AttitudeStrategy>(9);
  EXPECT_FALSE(gen.setParams(bad).ok);
  bad = good;
  bad.switch_rate = std::nanf("");
  EXPECT_FALSE(gen.setParams(bad).ok);
  bad = good;
  bad.roll = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(gen.setParams(bad).ok);
  EXPECT_EQ(gen.params().strategy, AttitudeStrategy::FixedTilt);
  EXPECT_FLOAT_EQ(gen.params().tilt_angle, deg2rad(10.f));
}

TEST(AttitudeSetpointGeneratorTest, InvalidInputHoldsLastSetpoint) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.1f, 0.f, -0.5f);
  in.dt = 0.004f;
  const AttitudeSetpoint good = gen.update(in);
  const float nan = std::nanf("");
  const float inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 5; ++k) {
    AttitudeSetpointInput bad = in;
    if (k == 0) bad.thrust_ned.x() = nan;
    if (k == 1) bad.yaw = inf;
    if (k == 2) bad.q_current = Quat(nan, 0.f, 0.f, 0.f);
    if (k == 3) bad.q_current = Quat(0.f, 0.f, 0.f, 0.f);
    if (k == 4) bad.dt = nan;
    const AttitudeSetpoint out = gen.update(bad);
    EXPECT_TRUE(out.flags & kAttInputInvalid) << k;
    EXPECT_TRUE(isFinite(out.q));
    EXPECT_LT(angleBetween(out.q, good.q), 1e-6f);
  }
}

TEST(AttitudeSetpointGeneratorTest, InvalidFirstInputIsLevelAtCurrentYaw) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(std::nanf(""), 0.f, -0.5f);
  in.q_current = quatFromEuler(0.1f, 0.05f, 0.8f);
  const AttitudeSetpoint out = gen.update(in);
  EXPECT_TRUE(out.flags & kAttInputInvalid);
  EXPECT_LT(angleBetween(out.q, quatFromYaw(0.8f)), 1e-5f);
}

TEST(AttitudeSetpointGeneratorTest, FullPoseNeedsAValidPose) {
  AttitudeSetpointGenerator gen;
  ASSERT_TRUE(gen.setParams(withStrategy(AttitudeStrategy::FullPose)).ok);
  AttitudeSetpointInput in;
  in.q_pose = quatFromEuler(0.2f, -0.1f, 0.4f);
  EXPECT_LT(angleBetween(gen.update(in).q, in.q_pose), 1e-6f);
  in.q_pose = Quat(std::nanf(""), 0.f, 0.f, 0.f);
  EXPECT_TRUE(gen.update(in).flags & kAttInputInvalid);
}

TEST(AttitudeSetpointGeneratorTest, CaptureTiltReproducesMeasuredAttitude) {
  AttitudeSetpointGenerator gen;
  const Quat measured = quatFromEuler(deg2rad(4.f), deg2rad(-6.f), deg2rad(35.f));
  ASSERT_TRUE(gen.captureTilt(measured).ok);
  const AttitudeSetpointParams p = gen.params();
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.f, 0.f, -0.5f);
  in.yaw = deg2rad(35.f);
  // Fixed-tilt with the captured values has the measured body z axis, at any yaw.
  const Quat ft =
      steadyTarget(AttitudeStrategy::FixedTilt, in.thrust_ned, deg2rad(-70.f), nullptr, p);
  EXPECT_LT(((ft * Vec3::UnitZ()) - (measured * Vec3::UnitZ())).norm(), 1e-5f);
  // Fixed-attitude with the captured values at the measured yaw is the measured attitude.
  const Quat fa = steadyTarget(AttitudeStrategy::FixedAttitude, in.thrust_ned, in.yaw, nullptr, p);
  EXPECT_LT(angleBetween(fa, measured), 1e-5f);
  EXPECT_FALSE(gen.captureTilt(Quat(std::nanf(""), 0.f, 0.f, 0.f)).ok);
}

TEST(AttitudeSetpointSwitching, StrategyChangeIsRateLimitedAndConverges) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointParams p = withStrategy(AttitudeStrategy::FullTilt);
  p.switch_rate = deg2rad(30.f);
  p.guard = false;  // (no lateral limit here: the guard would tilt zero-tilt all the way)
  ASSERT_TRUE(gen.setParams(p).ok);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.25f, -0.1f, -0.5f);  // full-tilt leans about 28 deg
  in.yaw = 0.5f;
  in.dt = 0.004f;
  Quat prev = gen.update(in).q;
  p.strategy = AttitudeStrategy::ZeroTilt;
  ASSERT_TRUE(gen.setParams(p).ok);
  const Quat goal = quatFromYaw(in.yaw);
  int steps = 0;
  for (; steps < 2000; ++steps) {
    const AttitudeSetpoint out = gen.update(in);
    EXPECT_LE(angleBetween(out.q, prev), p.switch_rate * in.dt + 1e-4f);
    prev = out.q;
    if (!(out.flags & kAttTransition)) {
      break;
    }
  }
  EXPECT_LT(angleBetween(prev, goal), 1e-4f);
  // 28 deg at 30 deg/s is a bit under one second, i.e. about 235 steps of 4 ms.
  const float start_angle = std::atan2(std::hypot(0.25f, 0.1f), 0.5f);
  EXPECT_NEAR(steps * in.dt, start_angle / p.switch_rate, 0.02f);
}

TEST(AttitudeSetpointSwitching, ParameterChangeIsBumplessToo) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointParams p = withStrategy(AttitudeStrategy::FixedTilt);
  p.tilt_angle = 0.f;
  ASSERT_TRUE(gen.setParams(p).ok);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.f, 0.f, -0.5f);
  in.dt = 0.01f;
  Quat prev = gen.update(in).q;
  p.tilt_angle = deg2rad(20.f);
  ASSERT_TRUE(gen.setParams(p).ok);
  const AttitudeSetpoint first = gen.update(in);
  EXPECT_TRUE(first.flags & kAttTransition);
  EXPECT_NEAR(angleBetween(first.q, prev), p.switch_rate * in.dt, 1e-4f);
}

TEST(AttitudeSetpointSwitching, NoNaNWhenSwitchingWithZeroThrustOrOppositeAttitudes) {
  AttitudeSetpointGenerator gen;
  AttitudeSetpointParams p = withStrategy(AttitudeStrategy::FullTilt);
  ASSERT_TRUE(gen.setParams(p).ok);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.f, 0.f, 0.5f);  // inverted demand: full-tilt upside down
  in.dt = 0.004f;
  gen.update(in);
  p.strategy = AttitudeStrategy::ZeroTilt;  // 180 deg away: the slerp axis is arbitrary
  ASSERT_TRUE(gen.setParams(p).ok);
  for (int i = 0; i < 2000; ++i) {
    in.thrust_ned = (i % 2 == 0) ? Vec3::Zero() : Vec3(0.f, 0.f, 0.5f);
    const AttitudeSetpoint out = gen.update(in);
    ASSERT_TRUE(isFinite(out.q));
    ASSERT_TRUE(isFinite(out.euler()));
  }
  // Zero dt: no movement, still finite.
  in.dt = 0.f;
  EXPECT_TRUE(isFinite(gen.update(in).q));
}

// attitudeFromBodyZ builds an upright attitude from half-angle rotations instead of a matrix; the
// matrix construction (x = y_C x k_S normalized, y = k_S x x, Eigen's conversion) is kept here as
// the reference. Same rotation and same quaternion sign, on random axes (down to nearly
// horizontal) and any yaw, including yaw beyond +-pi.
TEST(AttitudeSetpointProperties, UprightBodyZMatchesMatrixConstruction) {
  test::Rng rng(77u);
  for (int i = 0; i < 200000; ++i) {
    Vec3 z = rng.vec(-1.f, 1.f);
    z.z() = std::fabs(z.z()) * (i % 10 == 0 ? 1e-3f : 1.f) + 2e-6f;  // upright, some almost flat
    const float yaw = rng.uniform(-7.f, 7.f);
    const Quat q = attitudeFromBodyZ(z, yaw);
    const Vec3 k = z.normalized();
    const Vec3 y_c(-std::sin(yaw), std::cos(yaw), 0.f);
    const Vec3 x = y_c.cross(k).normalized();
    Mat3 r;
    r.col(0) = x;
    r.col(1) = k.cross(x);
    r.col(2) = k;
    const Quat ref = Quat(r).normalized();
    // Where the sign rule's own choice is a tie within rounding (trace or the two largest
    // diagonal entries within 1e-4), either sign is Eigen's answer.
    const Vec3 d = r.diagonal();
    Vec3 sorted = d;
    std::sort(sorted.data(), sorted.data() + 3);
    const bool tie = std::fabs(r.trace()) < 1e-4f || sorted(2) - sorted(1) < 1e-4f;
    const float same = (q.coeffs() - ref.coeffs()).cwiseAbs().maxCoeff();
    const float flipped = (q.coeffs() + ref.coeffs()).cwiseAbs().maxCoeff();
    ASSERT_LT(tie ? std::min(same, flipped) : same, 2e-5f)
        << z.transpose() << " yaw " << yaw << " q " << q.coeffs().transpose() << " ref "
        << ref.coeffs().transpose();
    ASSERT_NEAR(q.norm(), 1.f, 1e-6f);
  }
}

// What a strategy can push horizontally at its own attitude (the bounded push's capacity): the
// largest k with the demand's horizontal direction d scaled to k, its vertical part kept, inside
// the lateral limit in the body. Checked against a bisection on k at the strategy's attitude, over
// random headings, demands and strategies, for a generator fresh each time and for one that has
// just flown the same demand (which may reuse that update's attitude): both the same.
TEST(AttitudeSetpointCapacity, LargestHorizontalPushAtTheStrategysAttitude) {
  LateralThrustLimit limit;
  ASSERT_TRUE(limit.setConstant(0.12f).ok);
  std::mt19937 g(17u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const AttitudeStrategy strategies[] = {
      AttitudeStrategy::MinimumTilt, AttitudeStrategy::ZeroTilt, AttitudeStrategy::FixedTilt,
      AttitudeStrategy::FixedAttitude, AttitudeStrategy::FullPose};
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const AttitudeStrategy s = strategies[i % 5];
    AttitudeSetpointParams p = withStrategy(s);
    p.tilt_angle = 0.2f * (u(g) + 1.f);
    p.tilt_direction = 3.f * u(g);
    p.roll = 0.3f * u(g);
    p.pitch = 0.3f * u(g);
    AttitudeSetpointInput in;
    in.thrust_ned = Vec3(0.05f * u(g), 0.05f * u(g), -0.5f + 0.1f * u(g));
    in.yaw = 3.f * u(g);
    in.q_pose = quatFromEuler(0.3f * u(g), 0.3f * u(g), in.yaw);
    in.q_current = in.q_pose;
    in.dt = 0.004f;
    AttitudeSetpointGenerator fresh;
    AttitudeSetpointGenerator flown;
    ASSERT_TRUE(fresh.setParams(p).ok);
    ASSERT_TRUE(flown.setParams(p).ok);
    fresh.setLateralLimit(&limit);
    flown.setLateralLimit(&limit);
    (void)flown.update(in);
    (void)flown.update(in);
    const float k_fresh = fresh.horizontalCapacity(in);
    EXPECT_EQ(flown.horizontalCapacity(in), k_fresh) << i;
    // The oracle: the strategy's own attitude (level for minimum- and zero-tilt), then bisection.
    uint16_t flags = 0;
    const bool level = s == AttitudeStrategy::MinimumTilt || s == AttitudeStrategy::ZeroTilt;
    const Quat q =
        level ? quatFromYaw(in.yaw) : AttitudeSetpointGenerator::target(p, in, &limit, &flags);
    const Vec2 d = in.thrust_ned.head<2>().normalized();
    auto fits = [&](float k) {
      const Vec3 fb = q.conjugate() * Vec3(k * d.x(), k * d.y(), in.thrust_ned.z());
      return fb.head<2>().norm() <= 0.12f;
    };
    if (!fits(0.f)) {
      EXPECT_EQ(k_fresh, 0.f) << i;  // the vertical part alone does not fit
      continue;
    }
    float lo = 0.f;
    float hi = 2.f;
    for (int b = 0; b < 40; ++b) {
      const float mid = 0.5f * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
    EXPECT_NEAR(k_fresh, lo, 1e-5f) << i << " strategy " << toString(s);
    ++checked;
  }
  EXPECT_GT(checked, 2500);  // (the rest: a tilt whose vertical part alone is beyond the limit)
  // Full-tilt tilts for anything, and no horizontal demand has no direction: no bound.
  AttitudeSetpointGenerator full;
  full.setLateralLimit(&limit);
  AttitudeSetpointInput in;
  in.thrust_ned = Vec3(0.1f, 0.f, -0.5f);
  EXPECT_TRUE(std::isinf(full.horizontalCapacity(in)));
  AttitudeSetpointGenerator zero;
  ASSERT_TRUE(zero.setParams(withStrategy(AttitudeStrategy::ZeroTilt)).ok);
  zero.setLateralLimit(&limit);
  in.thrust_ned = Vec3(0.f, 0.f, -0.5f);
  EXPECT_TRUE(std::isinf(zero.horizontalCapacity(in)));
}
