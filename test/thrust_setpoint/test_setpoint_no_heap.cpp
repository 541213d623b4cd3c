// The setpoint generators make no heap allocation in their update (firmware rule). The test binary
// counts calls of the global operator new and of the C allocator (support/alloc_counter.cpp).
#include <gtest/gtest.h>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"
#include "support/alloc_counter.hpp"
#include "support/random.hpp"

using namespace fullact;

TEST(SetpointNoHeap, CounterSeesAllocations) {
  test::ScopedAllocationCount count;
  // The counter must notice this one, or the zero below means nothing. A direct call, since a
  // new-expression whose result is unused may be elided by the compiler.
  void* p = ::operator new(16);
  ::operator delete(p);
  EXPECT_EQ(count.count(), 1u);
}

TEST(SetpointNoHeap, EveryStrategyAndMethodUpdatesWithoutAllocating) {
  LateralThrustLimit table_limit;
  LateralThrustLimit::Table t{};
  for (auto& row : t) {
    row.fill(0.15f);
  }
  ASSERT_TRUE(table_limit.setTable(t).ok);
  test::Rng rng(5u);
  AttitudeSetpointGenerator att;
  ThrustSetpointGenerator thr;
  att.setLateralLimit(&table_limit);
  thr.setLateralLimit(&table_limit);
  test::ScopedAllocationCount count;
  for (int i = 0; i < 20000; ++i) {
    AttitudeSetpointParams ap;
    ap.strategy = static_cast<AttitudeStrategy>(i % kAttitudeStrategyCount);
    ap.tilt_angle = 0.1f;
    ThrustSetpointParams tp;
    tp.strategy = static_cast<ThrustStrategy>((i / 7) % kThrustStrategyCount);
    ASSERT_TRUE(att.setParams(ap).ok);
    ASSERT_TRUE(thr.setParams(tp).ok);
    AttitudeSetpointInput in;
    in.thrust_ned = rng.thrustDemand(0.6f);
    in.yaw = rng.uniform(-3.f, 3.f);
    in.q_current = rng.quat();
    in.q_pose = rng.quat();
    in.dt = 0.004f;
    if (i % 97 == 0) {
      in.thrust_ned.x() = std::nanf("");  // the invalid-input path too
    }
    const AttitudeSetpoint a = att.update(in);
    const ThrustSetpoint s = thr.update(in.thrust_ned, a.q, in.q_current);
    ASSERT_TRUE(isFinite(a.q));
    ASSERT_TRUE(isFinite(s.thrust_body));
  }
  EXPECT_EQ(count.count(), 0u);
  if (test::mallocCountingAvailable()) {
    EXPECT_EQ(count.mallocCount(), 0u);
  }
}
