// LoopTimer: phase-locked runs with jitter, the tolerance, restart, and a pause.
#include <gtest/gtest.h>

#include "fullact/flight_controller/LoopTimer.hpp"

using namespace fullact;

TEST(LoopTimer, RunsAtItsRateOnAFasterClockWithoutDrift) {
  LoopTimer t;
  ASSERT_TRUE(t.setRate(50.f));
  EXPECT_EQ(t.periodUs(), 20000u);
  int runs = 0;
  float dt = 0.f;
  float dt_sum = 0.f;
  // A 1 kHz clock with +-100 us jitter, 10 s: exactly 500 runs, the dt summing to the span.
  for (uint64_t k = 0; k < 10000; ++k) {
    const uint64_t now = 1000 * k + ((k % 3 == 0) ? 100 : 0);
    if (t.due(now, 500, &dt)) {
      ++runs;
      dt_sum += runs > 1 ? dt : 0.f;
    }
  }
  EXPECT_EQ(runs, 500);
  EXPECT_NEAR(dt_sum, 9.98f, 2e-3f);
}

TEST(LoopTimer, FirstRunReportsOnePeriodAndToleranceCountsAsDue) {
  LoopTimer t;
  ASSERT_TRUE(t.setRate(250.f));
  float dt = 0.f;
  ASSERT_TRUE(t.due(7000, 0, &dt));
  EXPECT_FLOAT_EQ(dt, 0.004f);
  EXPECT_FALSE(t.due(10000, 500, &dt));  // 1 ms early, beyond the tolerance
  EXPECT_TRUE(t.due(10600, 500, &dt));   // 0.4 ms early: due
  EXPECT_NEAR(dt, 0.0036f, 1e-6f);
  t.restart();
  EXPECT_TRUE(t.due(10700, 0, &dt));
  EXPECT_FLOAT_EQ(dt, 0.004f);
}

TEST(LoopTimer, AfterAPauseItRestartsThePhaseInsteadOfCatchingUp) {
  LoopTimer t;
  ASSERT_TRUE(t.setRate(100.f));
  float dt = 0.f;
  ASSERT_TRUE(t.due(0, 0, &dt));
  ASSERT_TRUE(t.due(1000000, 0, &dt));  // 1 s later
  EXPECT_FLOAT_EQ(dt, 1.f);
  EXPECT_FALSE(t.due(1001000, 0, &dt));  // not 99 catch-up runs
  EXPECT_TRUE(t.due(1010000, 0, &dt));
}

TEST(LoopTimer, RefusesNonPositiveRates) {
  LoopTimer t;
  EXPECT_FALSE(t.setRate(0.f));
  EXPECT_FALSE(t.setRate(-5.f));
  EXPECT_FALSE(t.setRate(kNaN));
  EXPECT_FALSE(t.setRate(1e-5f));  // a period beyond 32 bits of microseconds
  EXPECT_EQ(t.periodUs(), 1000u);
}
