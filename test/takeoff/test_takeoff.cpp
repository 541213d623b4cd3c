// Takeoff: the climb-rate ramp from the gravity-cancelling descent rate to MPC_TKO_SPEED, the hold
// of the start point's horizontal position and yaw, arrival, and refusals.
#include <gtest/gtest.h>

#include "fullact/takeoff/Takeoff.hpp"

using namespace fullact;

namespace {
TakeoffParams params(float speed, float ramp, float alt, float start) {
  TakeoffParams p;
  p.speed = speed;
  p.ramp_time = ramp;
  p.altitude = alt;
  p.ramp_start_speed = start;
  return p;
}
}  // namespace

TEST(Takeoff, RampsClimbRateLinearlyAndHoldsTheStartPoint) {
  Takeoff t;
  ASSERT_TRUE(t.setParams(params(1.5f, 3.f, 2.5f, 2.45f)));
  ASSERT_TRUE(t.start(Vec3(1.f, -2.f, 0.f), 0.7f));
  EXPECT_FLOAT_EQ(t.target().z(), -2.5f);
  // After 1.5 s of 0.02 s steps the ramp is half way: v = 2.45 + (-1.5 - 2.45) / 2 = 0.475 m/s
  // down.
  TrajectorySetpoint sp;
  for (int k = 0; k < 75; ++k) sp = t.update(0.02f, Vec3(1.f, -2.f, 0.f));
  EXPECT_NEAR(sp.velocity.z(), 0.475f, 1e-4f);
  EXPECT_FLOAT_EQ(sp.position.x(), 1.f);
  EXPECT_FLOAT_EQ(sp.position.y(), -2.f);
  EXPECT_TRUE(std::isnan(sp.position.z()));  // the climb is velocity-controlled
  EXPECT_TRUE(std::isnan(sp.velocity.x()));
  EXPECT_FLOAT_EQ(sp.yaw, 0.7f);
  // After the ramp: MPC_TKO_SPEED upward, constant.
  for (int k = 0; k < 200; ++k) sp = t.update(0.02f, Vec3(1.f, -2.f, -1.f));
  EXPECT_FLOAT_EQ(sp.velocity.z(), -1.5f);
  EXPECT_FALSE(t.done());
}

TEST(Takeoff, ArrivalWithinFiveCentimetresHoldsTheTarget) {
  Takeoff t;
  ASSERT_TRUE(t.setParams(params(1.f, 0.f, 3.f, 0.f)));
  ASSERT_TRUE(t.start(Vec3(0.f, 0.f, -0.1f), 0.f));
  EXPECT_FLOAT_EQ(t.update(0.02f, Vec3(0.f, 0.f, -1.f)).velocity.z(), -1.f);  // no ramp
  EXPECT_FALSE(t.done());
  EXPECT_TRUE(t.update(0.02f, Vec3(0.f, 0.f, -3.04f)).position.hasNaN());  // 6 cm short
  EXPECT_FALSE(t.done());
  EXPECT_FALSE(t.update(0.02f, Vec3(0.f, 0.f, -3.06f)).position.hasNaN());
  EXPECT_TRUE(t.done());
  const TrajectorySetpoint sp = t.update(0.02f, Vec3(0.f, 0.f, -2.f));  // stays done
  EXPECT_TRUE(t.done());
  EXPECT_TRUE(sp.position.isApprox(Vec3(0.f, 0.f, -3.1f)));
  EXPECT_TRUE(sp.velocity.hasNaN());
}

TEST(Takeoff, RefusesBadParametersAndUnknownStart) {
  Takeoff t;
  EXPECT_FALSE(t.setParams(params(0.f, 3.f, 2.5f, 1.f)));
  EXPECT_FALSE(t.setParams(params(1.f, -1.f, 2.5f, 1.f)));
  EXPECT_FALSE(t.setParams(params(1.f, 3.f, kNaN, 1.f)));
  EXPECT_FALSE(t.setParams(params(1.f, 3.f, 2.5f, -1.f)));
  EXPECT_FLOAT_EQ(t.params().speed, 1.5f);  // the defaults are kept
  EXPECT_FALSE(t.start(Vec3(kNaN, 0.f, 0.f), 0.f));
  EXPECT_FALSE(t.start(Vec3::Zero(), kNaN));
  EXPECT_FALSE(t.active());
}

TEST(Takeoff, ReadsItsParametersFromTheStore) {
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_Z_VEL_P_ACC, 4.f));
  ASSERT_TRUE(store.setFloat(ParamId::MIS_TAKEOFF_ALT, 7.f));
  Takeoff t;
  ASSERT_TRUE(configure(t, store));
  EXPECT_FLOAT_EQ(t.params().altitude, 7.f);
  EXPECT_FLOAT_EQ(t.params().ramp_start_speed, kGravity / 4.f);
  EXPECT_FLOAT_EQ(t.params().speed, store.getFloat(ParamId::MPC_TKO_SPEED));
}
