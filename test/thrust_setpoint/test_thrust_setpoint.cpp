// Thrust Setpoint Generator: hand-computed cases, properties of both methods, feasibility identity,
// invalid input, table-valued limits.
#include <gtest/gtest.h>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "support/lateral_table.hpp"
#include "support/random.hpp"

using namespace fullact;

namespace {

constexpr int kRandomCases = 10000;

LateralThrustLimit constantLimit(float v) {
  LateralThrustLimit l;
  EXPECT_TRUE(l.setConstant(v).ok);
  return l;
}

ThrustSetpointParams withStrategy(ThrustStrategy s, float hover = 0.5f) {
  ThrustSetpointParams p;
  p.strategy = s;
  p.hover_thrust = hover;
  return p;
}

float lateralNorm(const Vec3& v) { return std::hypot(v.x(), v.y()); }

void expectVecNear(const Vec3& a, const Vec3& b, float tol) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " expected " << b.transpose();
}

// A limit that changes with direction (three lobes, like a tilted hexarotor) and normal thrust.
LateralThrustLimit lobedTable() {
  return test::tableFrom([](float dir, float n) {
    return 0.12f + 0.03f * std::cos(3.f * dir) + 0.1f * n * (1.f - n);
  });
}

}  // namespace

TEST(ThrustSetpointWorked, RotateOnlyIsRbiTimesDemand) {
  const Vec3 f(0.1f, 0.2f, -0.5f);
  const ThrustSetpoint out = ThrustSetpointGenerator::compute(
      withStrategy(ThrustStrategy::RotateOnly), f, quatFromYaw(kPi / 2.f), nullptr);
  expectVecNear(out.thrust_body, Vec3(0.2f, -0.1f, -0.5f), 1e-6f);
  EXPECT_TRUE(out.flags & kThrLateralExceeded);  // nullptr limit: no lateral capacity
}

TEST(ThrustSetpointWorked, Method1LevelScalesHorizontalOnly) {
  const LateralThrustLimit lim = constantLimit(0.25f);
  const ThrustSetpoint out = ThrustSetpointGenerator::compute(
      withStrategy(ThrustStrategy::KeepVertical), Vec3(0.3f, 0.4f, -0.5f), Quat::Identity(), &lim);
  expectVecNear(out.thrust_body, Vec3(0.15f, 0.2f, -0.5f), 1e-6f);
  EXPECT_TRUE(out.flags & kThrLateralBounded);
  EXPECT_NEAR(out.margin, 0.f, 1e-6f);
}

TEST(ThrustSetpointWorked, Method1RolledUsesVerticalShareFirst) {
  // Rolled 30 deg: the vertical demand (0, 0, -0.5) has a lateral share of -0.25 on body y, an East
  // demand e contributes e cos 30 per unit scale. Limit 0.3, e = 0.8: s = 0.55 / (0.8 cos 30).
  const float phi = deg2rad(30.f);
  const LateralThrustLimit lim = constantLimit(0.3f);
  const Quat q = quatFromEuler(phi, 0.f, 0.f);
  const ThrustSetpoint out = ThrustSetpointGenerator::compute(
      withStrategy(ThrustStrategy::KeepVertical), Vec3(0.f, 0.8f, -0.5f), q, &lim);
  const float s = 0.55f / (0.8f * std::cos(phi));
  expectVecNear(out.thrust_body, Vec3(0.f, 0.3f, -0.5f * std::cos(phi) - 0.8f * s * std::sin(phi)),
                1e-5f);
  expectVecNear(q * out.thrust_body, Vec3(0.f, 0.8f * s, -0.5f), 1e-5f);  // vertical kept
  EXPECT_FALSE(out.flags & kThrBaselineInfeasible);
}

TEST(ThrustSetpointWorked, Method1HorizontalCanRescueAnInfeasibleVerticalShare) {
  // Limit 0.2 is below the vertical share 0.25, yet an East demand of 2 brings the lateral part
  // back inside for s in [0.0289, 0.2598]: the largest such s keeps the vertical thrust.
  const float phi = deg2rad(30.f);
  const LateralThrustLimit lim = constantLimit(0.2f);
  const Quat q = quatFromEuler(phi, 0.f, 0.f);
  const ThrustSetpoint out = ThrustSetpointGenerator::compute(
      withStrategy(ThrustStrategy::KeepVertical), Vec3(0.f, 2.f, -0.5f), q, &lim);
  const float s = 0.45f / (2.f * std::cos(phi));
  expectVecNear(q * out.thrust_body, Vec3(0.f, 2.f * s, -0.5f), 1e-5f);
  EXPECT_NEAR(out.thrust_body.y(), 0.2f, 1e-6f);
  EXPECT_FALSE(out.flags & kThrBaselineInfeasible);
}

TEST(ThrustSetpointWorked, Method2ScalesAccelerationAroundHover) {
  const LateralThrustLimit lim = constantLimit(0.25f);
  const ThrustSetpoint out =
      ThrustSetpointGenerator::compute(withStrategy(ThrustStrategy::KeepDirection, 0.5f),
                                       Vec3(0.3f, 0.4f, -0.7f), Quat::Identity(), &lim);
  expectVecNear(out.thrust_body, Vec3(0.15f, 0.2f, -0.6f), 1e-6f);
  EXPECT_TRUE(out.flags & kThrLateralBounded);
}

TEST(ThrustSetpointWorked, Method2BelowHoverKeepsDirectionToo) {
  // Demand below hover (descending while pushing sideways): the hover baseline is kept, so the
  // result has more upward thrust than asked, and the acceleration direction is unchanged.
  const LateralThrustLimit lim = constantLimit(0.2f);
  const ThrustSetpoint out =
      ThrustSetpointGenerator::compute(withStrategy(ThrustStrategy::KeepDirection, 0.5f),
                                       Vec3(0.4f, 0.f, -0.3f), Quat::Identity(), &lim);
  expectVecNear(out.thrust_body, Vec3(0.2f, 0.f, -0.4f), 1e-6f);
}

TEST(ThrustSetpointWorked, MinimumTiltBodyThrustHasTheRightSign) {
  // The reference fork computed z = -(|T_z| / cos(lambda) - F tan(lambda)); the right sign is +,
  // which is what R F_sp^B = F_des^I requires. Here: |F| = 0.5099, L = 0.05, so the body thrust is
  // (0.05, 0, -sqrt(|F|^2 - L^2)) and nothing is lost.
  const Vec3 f(0.1f, 0.f, -0.5f);
  const LateralThrustLimit lim = constantLimit(0.05f);
  AttitudeSetpointParams ap;
  ap.strategy = AttitudeStrategy::MinimumTilt;
  AttitudeSetpointInput in;
  in.thrust_ned = f;
  const Quat q = AttitudeSetpointGenerator::target(ap, in, &lim);
  for (auto s :
       {ThrustStrategy::RotateOnly, ThrustStrategy::KeepVertical, ThrustStrategy::KeepDirection}) {
    const ThrustSetpoint out = ThrustSetpointGenerator::compute(withStrategy(s), f, q, &lim);
    expectVecNear(out.thrust_body, Vec3(0.05f, 0.f, -std::sqrt(f.squaredNorm() - 0.0025f)), 1e-5f);
    expectVecNear(q * out.thrust_body, f, 1e-5f);
    EXPECT_FALSE(out.flags & kThrLateralBounded);
  }
  // The fork's formula would have lost 2 |F| sin(lambda) of vertical thrust.
  const float lambda = std::atan2(0.1f, 0.5f) - std::asin(0.05f / f.norm());
  EXPECT_GT(2.f * f.norm() * std::sin(lambda), 0.05f);
}

TEST(ThrustSetpointProperties, FeasibleDemandIsReproducedForEveryStrategy) {
  test::Rng rng(21u);
  int feasible = 0;
  for (int s = 0; s < kAttitudeStrategyCount; ++s) {
    for (int i = 0; i < kRandomCases; ++i) {
      const LateralThrustLimit lim = constantLimit(rng.uniform(0.05f, 0.3f));
      AttitudeSetpointParams ap;
      ap.strategy = static_cast<AttitudeStrategy>(s);
      ap.tilt_angle = rng.uniform(0.f, deg2rad(30.f));
      ap.tilt_direction = rng.uniform(-kPi, kPi);
      ap.roll = rng.uniform(-0.4f, 0.4f);
      ap.pitch = rng.uniform(-0.4f, 0.4f);
      AttitudeSetpointInput in;
      in.thrust_ned = rng.thrustDemand(0.5f);
      in.yaw = rng.uniform(-kPi, kPi);
      in.q_pose = quatFromEuler(rng.uniform(-0.4f, 0.4f), rng.uniform(-0.4f, 0.4f), in.yaw);
      const Quat q = AttitudeSetpointGenerator::target(ap, in, &lim);
      const Vec3 body = q.conjugate() * in.thrust_ned;
      if (lateralNorm(body) > lim.constant()) {
        continue;
      }
      ++feasible;
      for (int t = 0; t < kThrustStrategyCount; ++t) {
        ThrustSetpointParams tp = withStrategy(static_cast<ThrustStrategy>(t));
        tp.projection = ProjectionAxes::Setpoint;
        ThrustSetpointGenerator gen;
        ASSERT_TRUE(gen.setParams(tp).ok);
        gen.setLateralLimit(&lim);
        const ThrustSetpoint out = gen.update(in.thrust_ned, q, Quat::Identity());
        ASSERT_LT((q * out.thrust_body - in.thrust_ned).norm(), 1e-5f)
            << "attitude strategy " << s << " thrust strategy " << t << " case " << i;
        EXPECT_FALSE(out.flags & kThrLateralBounded);
      }
    }
  }
  EXPECT_GT(feasible, kRandomCases);  // minimum-tilt alone is always feasible
}

TEST(ThrustSetpointProperties, Method1BoundsLateralAndKeepsVertical) {
  test::Rng rng(22u);
  for (int i = 0; i < kRandomCases; ++i) {
    const float l_max = rng.uniform(0.05f, 0.3f);
    const LateralThrustLimit lim = constantLimit(l_max);
    const Vec3 f = rng.thrustDemand(1.f);
    const Quat q =
        quatFromEuler(rng.uniform(-0.3f, 0.3f), rng.uniform(-0.3f, 0.3f), rng.uniform(-kPi, kPi));
    const ThrustSetpoint out =
        ThrustSetpointGenerator::compute(withStrategy(ThrustStrategy::KeepVertical), f, q, &lim);
    ASSERT_TRUE(isFinite(out.thrust_body));
    EXPECT_LE(lateralNorm(out.thrust_body), l_max * (1.f + 2e-5f) + 1e-6f);
    const Vec3 world = q * out.thrust_body;
    if (!(out.flags & kThrBaselineInfeasible)) {
      EXPECT_NEAR(world.z(), f.z(), 1e-5f) << "case " << i;
      // The horizontal part is the demanded one scaled by s in [0, 1].
      const Vec2 h(f.x(), f.y()), hw(world.x(), world.y());
      EXPECT_LT(std::fabs(h.x() * hw.y() - h.y() * hw.x()), 1e-5f);
      EXPECT_GE(h.dot(hw), -1e-6f);
      EXPECT_LE(hw.norm(), h.norm() + 1e-5f);
    } else {
      // Baseline infeasible only when the vertical share alone exceeds the limit.
      const Vec3 v = q.conjugate() * Vec3(0.f, 0.f, f.z());
      EXPECT_GT(lateralNorm(v), l_max);
    }
  }
}

TEST(ThrustSetpointProperties, Method2BoundsLateralAndKeepsAccelerationDirection) {
  test::Rng rng(23u);
  for (int i = 0; i < kRandomCases; ++i) {
    const float l_max = rng.uniform(0.05f, 0.3f);
    const float hover = rng.uniform(0.3f, 0.7f);
    const LateralThrustLimit lim = constantLimit(l_max);
    const Vec3 f = rng.thrustDemand(1.f);
    const Quat q =
        quatFromEuler(rng.uniform(-0.3f, 0.3f), rng.uniform(-0.3f, 0.3f), rng.uniform(-kPi, kPi));
    const ThrustSetpoint out = ThrustSetpointGenerator::compute(
        withStrategy(ThrustStrategy::KeepDirection, hover), f, q, &lim);
    ASSERT_TRUE(isFinite(out.thrust_body));
    EXPECT_LE(lateralNorm(out.thrust_body), l_max * (1.f + 2e-5f) + 1e-6f);
    if (!(out.flags & kThrBaselineInfeasible)) {
      const Vec3 hov(0.f, 0.f, -hover);
      const Vec3 want = f - hov, got = q * out.thrust_body - hov;
      EXPECT_LT(want.cross(got).norm(), 1e-5f) << "case " << i;
      EXPECT_GE(want.dot(got), -1e-6f);
      EXPECT_LE(got.norm(), want.norm() + 1e-5f);
    }
  }
}

TEST(ThrustSetpointProperties, TableLimitIsRespectedInItsDirection) {
  const LateralThrustLimit lim = lobedTable();
  test::Rng rng(24u);
  for (int t = 1; t < kThrustStrategyCount; ++t) {
    for (int i = 0; i < kRandomCases; ++i) {
      const Vec3 f = rng.thrustDemand(0.8f);
      const Quat q =
          quatFromEuler(rng.uniform(-0.2f, 0.2f), rng.uniform(-0.2f, 0.2f), rng.uniform(-kPi, kPi));
      const ThrustSetpoint out = ThrustSetpointGenerator::compute(
          withStrategy(static_cast<ThrustStrategy>(t)), f, q, &lim);
      const Vec3& b = out.thrust_body;
      const float allowed = lim.maxLateral(Vec2(b.x(), b.y()), -b.z());
      EXPECT_LE(lateralNorm(b), allowed * (1.f + 1e-3f) + 1e-6f) << "strategy " << t << " " << i;
      if (t == 1 && !(out.flags & kThrBaselineInfeasible)) {
        EXPECT_NEAR((q * b).z(), f.z(), 1e-5f);
      }
    }
  }
}

TEST(ThrustSetpointGeneratorTest, ProjectionAxesSelectsAttitude) {
  const LateralThrustLimit lim = constantLimit(1.f);
  ThrustSetpointGenerator gen;
  gen.setLateralLimit(&lim);
  const Quat q_sp = quatFromYaw(0.5f), q_cur = quatFromYaw(-0.5f);
  const Vec3 f(0.2f, 0.f, -0.5f);
  ThrustSetpointParams p = withStrategy(ThrustStrategy::RotateOnly);
  p.projection = ProjectionAxes::Current;
  ASSERT_TRUE(gen.setParams(p).ok);
  expectVecNear(gen.update(f, q_sp, q_cur).thrust_body, q_cur.conjugate() * f, 1e-6f);
  p.projection = ProjectionAxes::Setpoint;
  ASSERT_TRUE(gen.setParams(p).ok);
  expectVecNear(gen.update(f, q_sp, q_cur).thrust_body, q_sp.conjugate() * f, 1e-6f);
}

TEST(ThrustSetpointGeneratorTest, InvalidInputHoldsAndParamsValidated) {
  const LateralThrustLimit lim = constantLimit(0.2f);
  ThrustSetpointGenerator gen;
  gen.setLateralLimit(&lim);
  ThrustSetpointParams p = withStrategy(ThrustStrategy::KeepVertical, 0.55f);
  ASSERT_TRUE(gen.setParams(p).ok);
  const float nan = std::nanf("");
  // Before any valid input: level hover thrust.
  ThrustSetpoint out = gen.update(Vec3(nan, 0.f, -0.5f), Quat::Identity(), Quat::Identity());
  EXPECT_TRUE(out.flags & kThrInputInvalid);
  expectVecNear(out.thrust_body, Vec3(0.f, 0.f, -0.55f), 1e-7f);
  const ThrustSetpoint good =
      gen.update(Vec3(0.1f, 0.f, -0.6f), Quat::Identity(), Quat::Identity());
  out = gen.update(Vec3(0.1f, 0.f, -0.6f), Quat::Identity(), Quat(nan, 0.f, 0.f, 0.f));
  EXPECT_TRUE(out.flags & kThrInputInvalid);
  expectVecNear(out.thrust_body, good.thrust_body, 1e-7f);
  out = gen.update(Vec3(0.1f, 0.f, -0.6f), Quat::Identity(), Quat(0.f, 0.f, 0.f, 0.f));
  EXPECT_TRUE(out.flags & kThrInputInvalid);

  for (float bad_hover : {0.f, -0.1f, 1.5f, nan}) {
    ThrustSetpointParams bad = p;
    bad.hover_thrust = bad_hover;
    EXPECT_FALSE(gen.setParams(bad).ok);
  }
  ThrustSetpointParams bad = p;
  bad.strategy = static_cast<ThrustStrategy>(7);
  EXPECT_FALSE(gen.setParams(bad).ok);
  EXPECT_FLOAT_EQ(gen.params().hover_thrust, 0.55f);
}

TEST(ThrustSetpointGeneratorTest, BaselineBeyondLimitIsClippedAndFlagged) {
  // Rolled 45 deg with a small limit: the vertical share alone does not fit.
  const LateralThrustLimit lim = constantLimit(0.1f);
  const Quat q = quatFromEuler(deg2rad(45.f), 0.f, 0.f);
  for (auto s : {ThrustStrategy::KeepVertical, ThrustStrategy::KeepDirection}) {
    const ThrustSetpoint out =
        ThrustSetpointGenerator::compute(withStrategy(s), Vec3(0.f, 0.3f, -0.5f), q, &lim);
    EXPECT_TRUE(out.flags & kThrBaselineInfeasible);
    EXPECT_LE(lateralNorm(out.thrust_body), 0.1f + 1e-6f);
    EXPECT_TRUE(isFinite(out.thrust_body));
  }
}
