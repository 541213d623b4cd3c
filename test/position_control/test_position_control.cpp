// Intent of PX4's PositionControlTest and ControlMathTest, in FullAct's units (F_des^I normalized,
// gravity compensated).
#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <random>

#include "fullact/position_control/PositionControl.hpp"

using namespace fullact;

namespace {

constexpr float kDt = 0.02f;

// Angle between the thrust vector and straight up.
float tiltOfThrust(const Vec3& thr) { return std::acos(clampf(-thr.z() / thr.norm(), -1.f, 1.f)); }

TrajectorySetpoint positionSetpoint(const Vec3& p) {
  TrajectorySetpoint sp;
  sp.position = p;
  return sp;
}

class PositionControlTest : public ::testing::Test {
 protected:
  bool run(const TrajectorySetpoint& sp) {
    pc.setInputSetpoint(sp);
    return pc.update(kDt);
  }
  PositionControl pc;
};

}  // namespace

// ---- ControlMath -------------------------------------------------------------------------------

TEST(ControlMath, LimitTiltHandCases) {
  const Vec3 up(0.f, 0.f, 1.f);
  Vec3 b(1.f, 0.f, 1.f);
  b.normalize();  // 45 deg
  control_math::limitTilt(b, up, deg2rad(30.f));
  EXPECT_NEAR(b.x(), 0.5f, 1e-6f);
  EXPECT_NEAR(b.y(), 0.f, 1e-6f);
  EXPECT_NEAR(b.z(), std::sqrt(3.f) / 2.f, 1e-6f);
  // Within the limit: unchanged.
  Vec3 c = Vec3(0.1f, -0.2f, 1.f).normalized();
  const Vec3 c0 = c;
  control_math::limitTilt(c, up, deg2rad(30.f));
  EXPECT_TRUE(c.isApprox(c0));
  // Opposite: ends up exactly at the limit, unit length.
  Vec3 d(0.f, 0.f, -1.f);
  control_math::limitTilt(d, up, deg2rad(20.f));
  EXPECT_NEAR(d.norm(), 1.f, 1e-6f);
  EXPECT_NEAR(std::acos(d.dot(up)), deg2rad(20.f), 1e-5f);
}

TEST(ControlMath, LimitTiltRandom) {
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0.f, 1.f);
  std::uniform_real_distribution<float> lim(0.05f, 1.5f);
  const Vec3 up(0.f, 0.f, 1.f);
  for (int k = 0; k < 5000; ++k) {
    Vec3 b = Vec3(n(rng), n(rng), n(rng)).normalized();
    const Vec3 b0 = b;
    const float max = lim(rng);
    control_math::limitTilt(b, up, max);
    EXPECT_NEAR(b.norm(), 1.f, 1e-5f);
    EXPECT_LE(std::acos(clampf(b.dot(up), -1.f, 1.f)), max + 1e-4f);
    // The horizontal direction is kept.
    const Vec2 h = b.head<2>();
    const Vec2 h0 = b0.head<2>();
    if (h0.norm() > 1e-3f && h.norm() > 1e-3f) {
      EXPECT_GT(h.normalized().dot(h0.normalized()), 1.f - 1e-4f);
    }
  }
}

TEST(ControlMath, ConstrainXYHandCases) {
  // Sum within the limit: unchanged.
  EXPECT_TRUE(
      control_math::constrainXY(Vec2(1.f, 0.f), Vec2(0.f, 1.f), 2.f).isApprox(Vec2(1.f, 1.f)));
  // v0 alone beyond the limit: v0 scaled, v1 dropped.
  EXPECT_TRUE(
      control_math::constrainXY(Vec2(3.f, 4.f), Vec2(0.f, 1.f), 1.f).isApprox(Vec2(0.6f, 0.8f)));
  // v0 = (1, 0), v1 = (0, 2), max = sqrt(2): s = 0.5.
  EXPECT_TRUE(control_math::constrainXY(Vec2(1.f, 0.f), Vec2(0.f, 2.f), std::sqrt(2.f))
                  .isApprox(Vec2(1.f, 1.f), 1e-5f));
  // Zero v0: v1 scaled to the limit.
  EXPECT_TRUE(
      control_math::constrainXY(Vec2::Zero(), Vec2(0.f, 5.f), 2.f).isApprox(Vec2(0.f, 2.f)));
}

TEST(ControlMath, ConstrainXYRandom) {
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.f, 3.f);
  for (int k = 0; k < 5000; ++k) {
    const Vec2 v0(n(rng), n(rng));
    const Vec2 v1(n(rng), n(rng));
    const float max = std::fabs(n(rng)) + 0.01f;
    const Vec2 r = control_math::constrainXY(v0, v1, max);
    EXPECT_LE(r.norm(), max * (1.f + 1e-4f) + 1e-5f);
    if ((v0 + v1).norm() > max) {
      EXPECT_NEAR(r.norm(), max, 1e-3f * max + 1e-5f);  // uses all it may
    }
  }
}

// ---- PositionControl ---------------------------------------------------------------------------

TEST_F(PositionControlTest, EmptySetpointRejected) { EXPECT_FALSE(run(TrajectorySetpoint{})); }

TEST_F(PositionControlTest, HoverAtSetpoint) {
  ASSERT_TRUE(run(positionSetpoint(Vec3::Zero())));
  EXPECT_TRUE(pc.thrustSetpoint().isApprox(Vec3(0.f, 0.f, -0.5f)));
  ASSERT_TRUE(pc.setHoverThrust(0.3f).ok);
  pc.resetIntegral();
  ASSERT_TRUE(run(positionSetpoint(Vec3::Zero())));
  EXPECT_TRUE(pc.thrustSetpoint().isApprox(Vec3(0.f, 0.f, -0.3f)));
}

// Every combination of NaN components of position, velocity and acceleration setpoints (2^9): valid
// exactly when every axis has some setpoint and x/y come in pairs; a valid one gives finite thrust.
TEST_F(PositionControlTest, EveryNanCombination) {
  int valid_count = 0;
  for (int mask = 0; mask < 512; ++mask) {
    TrajectorySetpoint sp;
    for (int c = 0; c < 9; ++c) {
      const bool given = (mask >> c) & 1;
      const float v = given ? 0.1f * static_cast<float>(c + 1) : kNaN;
      if (c < 3)
        sp.position(c) = v;
      else if (c < 6)
        sp.velocity(c - 3) = v;
      else
        sp.acceleration(c - 6) = v;
    }
    bool expected = true;
    for (int axis = 0; axis < 3; ++axis) {
      expected = expected && (isFinite(sp.position(axis)) || isFinite(sp.velocity(axis)) ||
                              isFinite(sp.acceleration(axis)));
    }
    expected = expected && isFinite(sp.position.x()) == isFinite(sp.position.y()) &&
               isFinite(sp.velocity.x()) == isFinite(sp.velocity.y()) &&
               isFinite(sp.acceleration.x()) == isFinite(sp.acceleration.y());
    PositionControl p;
    p.setInputSetpoint(sp);
    EXPECT_EQ(p.update(kDt), expected) << "mask " << mask;
    if (expected) {
      ++valid_count;
      EXPECT_TRUE(p.thrustSetpoint().allFinite()) << "mask " << mask;
      EXPECT_TRUE(p.accelerationSetpoint().allFinite()) << "mask " << mask;
    }
  }
  EXPECT_EQ(valid_count, 7 * 7);  // per pair (xy, z): 7 non-empty patterns each
}

TEST_F(PositionControlTest, NanStateRejected) {
  for (int c = 0; c < 9; ++c) {
    PositionControl p;
    PositionControlStates s;
    if (c < 3)
      s.position(c) = kNaN;
    else if (c < 6)
      s.velocity(c - 3) = kNaN;
    else
      s.acceleration(c - 6) = kNaN;
    p.setState(s);
    p.setInputSetpoint(positionSetpoint(Vec3(1.f, 2.f, -3.f)));
    EXPECT_FALSE(p.update(kDt)) << c;
    EXPECT_TRUE(p.thrustSetpoint().allFinite());
    EXPECT_TRUE(p.integral().isZero());
  }
  // Only the acceleration is commanded: a NaN position or velocity estimate does not matter.
  PositionControl p;
  PositionControlStates s;
  s.position = Vec3(kNaN, kNaN, kNaN);
  s.velocity = Vec3(kNaN, kNaN, kNaN);
  p.setState(s);
  TrajectorySetpoint sp;
  sp.acceleration = Vec3(1.f, 0.f, 0.f);
  p.setInputSetpoint(sp);
  EXPECT_TRUE(p.update(kDt));
  EXPECT_FALSE(p.update(0.f));  // bad dt
  EXPECT_FALSE(p.update(kNaN));
}

TEST_F(PositionControlTest, InvalidUpdateKeepsPreviousThrust) {
  ASSERT_TRUE(run(positionSetpoint(Vec3(1.f, 0.f, 0.f))));
  const Vec3 thr = pc.thrustSetpoint();
  EXPECT_FALSE(run(TrajectorySetpoint{}));
  EXPECT_EQ(pc.thrustSetpoint(), thr);
}

TEST_F(PositionControlTest, Signs) {
  // Setpoint to the north-east and above (NED: z negative): thrust leans north-east, more than
  // hover.
  ASSERT_TRUE(run(positionSetpoint(Vec3(1.f, 1.f, -1.f))));
  EXPECT_GT(pc.thrustSetpoint().x(), 0.f);
  EXPECT_GT(pc.thrustSetpoint().y(), 0.f);
  EXPECT_NEAR(pc.thrustSetpoint().x(), pc.thrustSetpoint().y(), 1e-6f);
  EXPECT_LT(pc.thrustSetpoint().z(), -0.5f);
  EXPECT_LT(pc.velocitySetpoint().z(), 0.f);
  // Below: less than hover.
  pc.resetIntegral();
  ASSERT_TRUE(run(positionSetpoint(Vec3(0.f, -1.f, 1.f))));
  EXPECT_LT(pc.thrustSetpoint().y(), 0.f);
  EXPECT_NEAR(pc.thrustSetpoint().x(), 0.f, 1e-6f);
  EXPECT_GT(pc.thrustSetpoint().z(), -0.5f);
  // Moving east too fast with a velocity setpoint of zero: brake westward.
  PositionControlStates s;
  s.velocity = Vec3(0.f, 2.f, 0.f);
  pc.setState(s);
  pc.resetIntegral();
  TrajectorySetpoint sp;
  sp.velocity = Vec3::Zero();
  ASSERT_TRUE(run(sp));
  EXPECT_LT(pc.thrustSetpoint().y(), 0.f);
}

// Hand-computed first step: position error 1 m north, P 0.95 -> vel_sp 0.95, vel P 1.8 -> acc 1.71,
// no integral yet: F = (1.71, 0, -g) * hover / g.
TEST_F(PositionControlTest, HandComputedStep) {
  ASSERT_TRUE(run(positionSetpoint(Vec3(1.f, 0.f, 0.f))));
  EXPECT_NEAR(pc.velocitySetpoint().x(), 0.95f, 1e-6f);
  EXPECT_NEAR(pc.accelerationSetpoint().x(), 0.95f * 1.8f, 1e-5f);
  EXPECT_NEAR(pc.thrustSetpoint().x(), 0.95f * 1.8f * 0.5f / kGravity, 1e-6f);
  EXPECT_NEAR(pc.thrustSetpoint().z(), -0.5f, 1e-6f);
  EXPECT_NEAR(pc.integral().x(), 0.95f * 0.4f * kDt, 1e-7f);
}

TEST_F(PositionControlTest, VelocityLimits) {
  ASSERT_TRUE(pc.setVelocityLimits(5.f, 2.f, 1.f).ok);
  ASSERT_TRUE(run(positionSetpoint(Vec3(100.f, 100.f, -100.f))));
  EXPECT_NEAR(pc.velocitySetpoint().head<2>().norm(), 5.f, 1e-4f);
  EXPECT_NEAR(pc.velocitySetpoint().z(), -2.f, 1e-6f);
  ASSERT_TRUE(run(positionSetpoint(Vec3(-100.f, 0.f, 100.f))));
  EXPECT_NEAR(pc.velocitySetpoint().x(), -5.f, 1e-4f);
  EXPECT_NEAR(pc.velocitySetpoint().z(), 1.f, 1e-6f);
  // The position-error part has priority over a feed-forward velocity: 4 m/s from P (error 4.21 m)
  // plus 10 m/s east feed-forward within 5 m/s gives 4 north + 3 east.
  TrajectorySetpoint sp = positionSetpoint(Vec3(4.f / 0.95f, 0.f, 0.f));
  sp.velocity = Vec3(0.f, 10.f, 0.f);
  ASSERT_TRUE(run(sp));
  EXPECT_NEAR(pc.velocitySetpoint().x(), 4.f, 1e-4f);
  EXPECT_NEAR(pc.velocitySetpoint().y(), 3.f, 1e-3f);
}

// Random states and setpoints: tilt never above the limit, thrust norm never above the maximum,
// collective along the planned direction never below the minimum, all finite.
TEST_F(PositionControlTest, LimitsHoldForRandomInputs) {
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.f, 20.f);
  std::uniform_real_distribution<float> tilt(deg2rad(20.f), deg2rad(89.f));
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int k = 0; k < 5000; ++k) {
    PositionControl p;
    const float tmax = tilt(rng);
    ASSERT_TRUE(p.setTiltLimit(tmax).ok);
    const float thr_min = 0.05f + 0.2f * u(rng);
    const float thr_max = 0.7f + 0.3f * u(rng);
    ASSERT_TRUE(p.setThrustLimits(thr_min, thr_max).ok);
    PositionControlStates s;
    s.position = Vec3(n(rng), n(rng), n(rng));
    s.velocity = Vec3(n(rng), n(rng), n(rng)) * 0.3f;
    s.acceleration = Vec3(n(rng), n(rng), n(rng)) * 0.3f;
    p.setState(s);
    TrajectorySetpoint sp = positionSetpoint(Vec3(n(rng), n(rng), n(rng)));
    if (k % 2) sp.velocity = Vec3(n(rng), n(rng), n(rng));
    if (k % 3 == 0) sp.acceleration = Vec3(n(rng), n(rng), n(rng));
    p.setInputSetpoint(sp);
    for (int step = 0; step < 3; ++step) {
      ASSERT_TRUE(p.update(kDt));
      const Vec3 thr = p.thrustSetpoint();
      ASSERT_TRUE(thr.allFinite());
      EXPECT_LE(tiltOfThrust(thr), tmax + 1e-3f) << k;
      EXPECT_LE(thr.norm(), thr_max + 1e-5f) << k;
      EXPECT_GE(thr.norm(), std::fmin(thr_min, thr_max) * std::cos(tmax) - 1e-5f) << k;
      EXPECT_LT(thr.z(), 0.f) << k;  // always some upward thrust
    }
  }
}

TEST_F(PositionControlTest, MinimumThrustWhenFalling) {
  TrajectorySetpoint sp;
  sp.acceleration = Vec3(0.f, 0.f, 30.f);  // faster than free fall
  ASSERT_TRUE(run(sp));
  EXPECT_TRUE(pc.thrustSetpoint().isApprox(Vec3(0.f, 0.f, -0.12f)));
}

// Vertical priority: a huge climb and sideways demand keeps sqrt(max^2 - margin^2) vertically and
// the margin horizontally.
TEST_F(PositionControlTest, VerticalThrustPriority) {
  ASSERT_TRUE(pc.setTiltLimit(deg2rad(80.f)).ok);
  TrajectorySetpoint sp;
  sp.acceleration = Vec3(30.f, 0.f, -40.f);
  ASSERT_TRUE(run(sp));
  const Vec3 thr = pc.thrustSetpoint();
  EXPECT_NEAR(thr.z(), -std::sqrt(1.f - 0.3f * 0.3f), 1e-5f);
  EXPECT_NEAR(thr.x(), 0.3f, 1e-5f);
  EXPECT_NEAR(thr.norm(), 1.f, 1e-5f);
  // Without horizontal demand the whole maximum goes up.
  sp.acceleration = Vec3(0.f, 0.f, -40.f);
  ASSERT_TRUE(run(sp));
  EXPECT_NEAR(pc.thrustSetpoint().z(), -1.f, 1e-6f);
}

TEST_F(PositionControlTest, TiltLimitOnThrust) {
  ASSERT_TRUE(pc.setTiltLimit(deg2rad(20.f)).ok);
  TrajectorySetpoint sp;
  sp.acceleration = Vec3(kGravity, 0.f, 0.f);  // would need 45 deg
  ASSERT_TRUE(run(sp));
  const Vec3 thr = pc.thrustSetpoint();
  EXPECT_NEAR(tiltOfThrust(thr), deg2rad(20.f), 1e-5f);
  // The vertical part still balances gravity.
  EXPECT_NEAR(thr.z(), -0.5f, 1e-5f);
}

// While the horizontal thrust is saturated, the tracking anti-windup keeps the integrator far below
// what the plain integral would reach; the vertical integrator freezes at the thrust limit.
TEST_F(PositionControlTest, IntegratorAntiWindup) {
  ASSERT_TRUE(pc.setTiltLimit(deg2rad(20.f)).ok);
  PositionControlStates s;
  pc.setState(s);
  TrajectorySetpoint sp;
  sp.velocity = Vec3(10.f, 0.f, 0.f);  // the vehicle never moves: permanent error
  sp.position = Vec3(kNaN, kNaN, 0.f);
  const int steps = 1000;  // 20 s
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(run(sp));
  }
  const float plain = 0.4f * 10.f * kDt * steps;  // 80 m/s^2 without anti-windup
  // Tracking anti-windup equilibrium: e - (2/P)(P e + I - a_produced) = 0, so
  // I = a_produced - P e / 2 with a_produced = g tan(20 deg).
  const float expected = kGravity * std::tan(deg2rad(20.f)) - 1.8f * 10.f / 2.f;
  EXPECT_NEAR(pc.integral().x(), expected, 0.01f);
  EXPECT_LT(std::fabs(pc.integral().x()), 0.1f * plain);
  EXPECT_NEAR(tiltOfThrust(pc.thrustSetpoint()), deg2rad(20.f), 1e-4f);

  // Vertical: climbing demand at full thrust, velocity stays zero: integral stops growing.
  PositionControl p2;
  TrajectorySetpoint up;
  up.position = Vec3(0.f, 0.f, kNaN);
  up.velocity = Vec3(kNaN, kNaN, -3.f);
  ASSERT_TRUE(p2.setThrustLimits(0.12f, 0.6f).ok);
  p2.setInputSetpoint(up);
  float last = 0.f;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(p2.update(kDt));
    last = p2.integral().z();
  }
  EXPECT_NEAR(p2.thrustSetpoint().z(), -0.6f, 1e-5f);
  ASSERT_TRUE(p2.update(kDt));
  EXPECT_EQ(p2.integral().z(), last);  // frozen
  EXPECT_GE(last, -kGravity);
}

// Downstream cuts (lateral thrust limit, allocation) count as saturation for the tracking
// anti-windup: pushing against a wall with 0.05 of lateral thrust, the integrator settles at the
// equilibrium for that produced thrust instead of winding up toward the tilt-limited one.
TEST_F(PositionControlTest, AntiWindupSeesThrustCutDownstream) {
  PositionControlStates s;
  pc.setState(s);
  TrajectorySetpoint sp;
  sp.velocity = Vec3(10.f, 0.f, 0.f);
  sp.position = Vec3(kNaN, kNaN, 0.f);
  for (int k = 0; k < 1000; ++k) {
    pc.setProducedHorizontalThrust(Vec2(0.05f, 0.f));
    ASSERT_TRUE(run(sp));
  }
  const float expected = 0.05f * kGravity / 0.5f - 1.8f * 10.f / 2.f;  // a_produced - P e / 2
  EXPECT_NEAR(pc.integral().x(), expected, 0.01f);
  // Unknown (NaN) feedback falls back to the controller's own limits; reset forgets it.
  pc.resetIntegral();
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(run(sp));
  }
  EXPECT_NEAR(pc.integral().x(), kGravity * std::tan(deg2rad(45.f)) - 9.f, 0.05f);
}

TEST_F(PositionControlTest, HoverThrustChangeIsBumpless) {
  PositionControlStates s;
  s.velocity = Vec3(0.3f, 0.f, 0.2f);
  pc.setState(s);
  const TrajectorySetpoint sp = positionSetpoint(Vec3(1.f, 0.f, -1.f));
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(run(sp));
  PositionControl copy = pc;
  ASSERT_TRUE(copy.setHoverThrust(0.4f).ok);
  pc.setInputSetpoint(sp);
  copy.setInputSetpoint(sp);
  ASSERT_TRUE(copy.update(kDt));
  ASSERT_TRUE(pc.update(kDt));
  // Vertical thrust continues as if nothing happened (to the integrator's tiny step difference).
  EXPECT_NEAR(copy.thrustSetpoint().z(), pc.thrustSetpoint().z(), 2e-3f);
  // A plain hover change without the compensation would step by 0.1.
  EXPECT_LT(std::fabs(copy.thrustSetpoint().z() - pc.thrustSetpoint().z()), 0.02f * 0.1f);
}

TEST_F(PositionControlTest, YawPassThrough) {
  PositionControlStates s;
  s.yaw = 0.7f;
  pc.setState(s);
  TrajectorySetpoint sp = positionSetpoint(Vec3::Zero());
  ASSERT_TRUE(run(sp));
  EXPECT_FLOAT_EQ(pc.yawSetpoint(), 0.7f);
  EXPECT_FLOAT_EQ(pc.yawspeedSetpoint(), 0.f);
  sp.yaw = -1.f;
  sp.yawspeed = 0.2f;
  ASSERT_TRUE(run(sp));
  EXPECT_FLOAT_EQ(pc.yawSetpoint(), -1.f);
  EXPECT_FLOAT_EQ(pc.yawspeedSetpoint(), 0.2f);
}

TEST_F(PositionControlTest, SettersRefuseBadValues) {
  EXPECT_FALSE(pc.setPositionGains(Vec3(-1.f, 1.f, 1.f)).ok);
  EXPECT_FALSE(pc.setPositionGains(Vec3(kNaN, 1.f, 1.f)).ok);
  EXPECT_FALSE(pc.setVelocityGains(Vec3(0.f, 1.f, 1.f), Vec3::Zero(), Vec3::Zero()).ok);
  EXPECT_FALSE(pc.setVelocityLimits(0.f, 1.f, 1.f).ok);
  EXPECT_FALSE(pc.setThrustLimits(0.6f, 0.5f).ok);
  EXPECT_FALSE(pc.setThrustLimits(0.6f, 0.9f).ok);  // hover 0.5 outside
  EXPECT_FALSE(pc.setThrustLimits(0.1f, 1.1f).ok);
  EXPECT_FALSE(pc.setTiltLimit(0.f).ok);
  EXPECT_FALSE(pc.setTiltLimit(2.f).ok);
  EXPECT_FALSE(pc.setHoverThrust(1.f).ok);
  EXPECT_FALSE(pc.setHoverThrust(kNaN).ok);
  EXPECT_FALSE(pc.setHorizontalThrustMargin(1.f).ok);
  EXPECT_FLOAT_EQ(pc.hoverThrust(), 0.5f);
  EXPECT_FLOAT_EQ(pc.tiltLimit(), deg2rad(45.f));
  EXPECT_FLOAT_EQ(pc.thrustMin(), 0.12f);
  // Behaviour unchanged: hover at 0.5.
  ASSERT_TRUE(run(positionSetpoint(Vec3::Zero())));
  EXPECT_TRUE(pc.thrustSetpoint().isApprox(Vec3(0.f, 0.f, -0.5f)));
}

// Parameters are validated as one set: refused as a whole, the previous values stay in force.
TEST_F(PositionControlTest, ParamsAreValidatedAsASet) {
  PositionControlParams p = pc.params();
  p.thr_min = 0.3f;
  p.hover_thrust = 0.25f;  // each fine alone, inconsistent together
  p.pos_p = Vec3(2.f, 2.f, 2.f);
  const Result r = pc.setParams(p);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message).find("MPC_THR_HOVER"), std::string::npos);
  EXPECT_FLOAT_EQ(pc.params().pos_p.x(), 0.95f);
  p.hover_thrust = 0.35f;
  EXPECT_TRUE(pc.setParams(p));
  EXPECT_FLOAT_EQ(pc.params().pos_p.x(), 2.f);
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_XY_P, 1.5f));
  ASSERT_TRUE(configure(pc, store));
  EXPECT_FLOAT_EQ(pc.params().pos_p.y(), 1.5f);
  EXPECT_FLOAT_EQ(pc.params().tilt_max, deg2rad(store.getFloat(ParamId::MPC_TILTMAX_AIR)));
}

// The failsafe stops where a velocity estimate exists, else balances gravity; x and y as a pair.
TEST(PositionControlFailsafe, StopsOrBalancesGravityPerAxis) {
  TrajectorySetpoint fs = failsafeSetpoint(Vec3(1.f, 2.f, 3.f), 0.4f);
  EXPECT_TRUE(fs.velocity.isZero());
  EXPECT_TRUE(fs.acceleration.hasNaN());
  EXPECT_TRUE(fs.position.hasNaN());
  EXPECT_FLOAT_EQ(fs.yaw, 0.4f);
  fs = failsafeSetpoint(Vec3(kNaN, 2.f, kNaN), 0.f);  // one horizontal axis unknown: both by accel
  EXPECT_TRUE(std::isnan(fs.velocity.x()) && std::isnan(fs.velocity.y()) &&
              std::isnan(fs.velocity.z()));
  EXPECT_EQ(fs.acceleration, Vec3::Zero());
  PositionControl pc;
  PositionControlStates s;
  s.velocity = Vec3(kNaN, kNaN, kNaN);
  pc.setState(s);
  pc.setInputSetpoint(failsafeSetpoint(s.velocity, 0.f));
  ASSERT_TRUE(pc.update(0.02f));                                     // flyable without any estimate
  EXPECT_TRUE(pc.thrustSetpoint().isApprox(Vec3(0.f, 0.f, -0.5f)));  // hover thrust
}

// Point mass driven by the thrust (hover thrust = one g) converges to a position step, without
// overshooting the velocity limits.
TEST_F(PositionControlTest, ClosedLoopPointMassConverges) {
  PositionControlStates s;
  const TrajectorySetpoint sp = positionSetpoint(Vec3(5.f, -3.f, -2.f));
  const float h = 0.01f;
  for (int k = 0; k < 3000; ++k) {  // 30 s
    pc.setState(s);
    pc.setInputSetpoint(sp);
    ASSERT_TRUE(pc.update(h));
    const Vec3 acc = pc.thrustSetpoint() * (kGravity / pc.hoverThrust()) + Vec3(0.f, 0.f, kGravity);
    s.acceleration = acc;
    s.velocity += acc * h;
    s.position += s.velocity * h;
    EXPECT_LE(s.velocity.head<2>().norm(), 12.5f);
  }
  EXPECT_LT((s.position - sp.position).norm(), 0.02f);
  EXPECT_LT(s.velocity.norm(), 0.02f);
}

// The bounded push asks a capacity source only while a horizontal speed is commanded, and flies
// exactly as with the capacity set before every update: a vehicle that hovers, then is commanded
// toward a wall it cannot pass (held still, then freed), with a capacity that changes every step.
TEST(PositionControlCapacity, SourceAskedOnlyWhenThePushNeedsIt) {
  struct Counting final : PositionControl::CapacitySource {
    float value{0.f};
    mutable int asked{0};
    float horizontalCapacity() const override {
      ++asked;
      return value;
    }
  };
  PositionControl set_before;
  PositionControl asking;
  Counting source;
  std::mt19937 g(5u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int asked_while_hovering = 0;
  int pushes = 0;
  for (int k = 0; k < 3000; ++k) {
    const bool commanded = k >= 500 && k < 2500;
    PositionControlStates s;
    s.position = Vec3(0.01f * u(g), 0.01f * u(g), -2.f);
    s.velocity = Vec3(0.05f * u(g), 0.05f * u(g), 0.f);  // still: against the wall when commanded
    s.acceleration = Vec3(0.1f * u(g), 0.1f * u(g), 0.f);
    TrajectorySetpoint sp;
    sp.position = Vec3(kNaN, kNaN, -2.f);
    sp.velocity = commanded ? Vec3(1.5f, 0.5f * u(g), kNaN) : Vec3(0.f, 0.f, kNaN);
    source.value = 0.05f + 0.03f * std::sin(0.01f * static_cast<float>(k));
    for (PositionControl* p : {&set_before, &asking}) {
      p->setState(s);
      p->setInputSetpoint(sp);
    }
    set_before.setHorizontalCapacity(source.value);
    const int before = source.asked;
    ASSERT_TRUE(set_before.update(kDt));
    ASSERT_TRUE(asking.update(kDt, &source));
    if (!commanded) {
      asked_while_hovering += source.asked - before;
    }
    ASSERT_EQ(set_before.thrustSetpoint(), asking.thrustSetpoint()) << k;
    ASSERT_EQ(set_before.pushLimited(), asking.pushLimited()) << k;
    pushes += asking.pushLimited() ? 1 : 0;
  }
  EXPECT_EQ(asked_while_hovering, 0);
  EXPECT_GT(source.asked, 1900);  // every commanded step
  EXPECT_GT(pushes, 1000);        // held against the wall for most of the commanded time
}
