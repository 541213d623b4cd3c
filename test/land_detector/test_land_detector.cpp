// LandDetector: landed only after still + low thrust held for the trigger time; any motion or
// thrust near hover restarts the count.
#include <gtest/gtest.h>

#include "fullact/land_detector/LandDetector.hpp"

using namespace fullact;

namespace {
LandDetector detector(float trigger, float hover) {
  LandDetector d;
  LandDetectorParams p;
  p.trigger_time = trigger;
  p.hover_thrust = hover;
  EXPECT_TRUE(d.setParams(p));
  return d;
}
}  // namespace

TEST(LandDetector, LandedAfterTheTriggerTimeOfStillLowThrust) {
  LandDetector d = detector(2.f, 0.5f);
  const Vec3 still(0.05f, 0.f, 0.05f);
  int steps = 1;
  while (!d.update(0.02f, still, -0.2f) && steps < 1000) ++steps;
  // 100 steps of 0.02 s sum to 2 s within float rounding: landed at the 100th or the 101st.
  EXPECT_GE(steps, 100);
  EXPECT_LE(steps, 101);
  EXPECT_TRUE(d.landed());
}

TEST(LandDetector, MotionOrHoverThrustRestartsTheCount) {
  LandDetector d = detector(1.f, 0.5f);
  for (int k = 0; k < 40; ++k) ASSERT_FALSE(d.update(0.02f, Vec3::Zero(), -0.2f));
  EXPECT_FALSE(d.update(0.02f, Vec3(0.f, 0.f, 0.2f), -0.2f));  // descending 0.2 m/s
  for (int k = 0; k < 40; ++k) ASSERT_FALSE(d.update(0.02f, Vec3::Zero(), -0.2f));
  EXPECT_FALSE(d.update(0.02f, Vec3(0.4f, 0.f, 0.f), -0.2f));  // sliding
  for (int k = 0; k < 40; ++k) ASSERT_FALSE(d.update(0.02f, Vec3::Zero(), -0.2f));
  EXPECT_FALSE(d.update(0.02f, Vec3::Zero(), -0.31f));         // 62 % of hover: still flying
  EXPECT_FALSE(d.update(0.02f, Vec3(kNaN, 0.f, 0.f), -0.2f));  // unknown velocity: not landed
  for (int k = 0; k < 49; ++k) ASSERT_FALSE(d.update(0.02f, Vec3::Zero(), -0.29f));
  d.update(0.02f, Vec3::Zero(), -0.29f);
  EXPECT_TRUE(d.update(0.02f, Vec3::Zero(), -0.29f));  // 1 s, within a step
  d.reset();
  EXPECT_FALSE(d.landed());
}

TEST(LandDetector, ZeroTriggerTimeLandsAtTheFirstStillStep) {
  LandDetector d = detector(0.f, 0.5f);
  EXPECT_TRUE(d.update(0.02f, Vec3::Zero(), 0.f));
}

TEST(LandDetector, RefusesBadParameters) {
  LandDetector d;
  LandDetectorParams p;
  p.trigger_time = -1.f;
  EXPECT_FALSE(d.setParams(p));
  p.trigger_time = 1.f;
  p.hover_thrust = 0.f;
  EXPECT_FALSE(d.setParams(p));
  p.hover_thrust = kNaN;
  EXPECT_FALSE(d.setParams(p));
  EXPECT_FLOAT_EQ(d.params().trigger_time, 2.f);
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::COM_DISARM_LAND, 5.f));
  ASSERT_TRUE(configure(d, store));
  EXPECT_FLOAT_EQ(d.params().trigger_time, 5.f);
}
