// Rotor failure detector: a report counts once it has held for FA_FD_DELAY.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fullact/failure_detector/FailureDetector.hpp"

using namespace fullact;

namespace {

FailureDetector detector(float delay_s) {
  FailureDetector d;
  FailureDetectorParams p;
  p.delay = delay_s;
  EXPECT_TRUE(d.setParams(p));
  return d;
}

}  // namespace

TEST(FailureDetector, AReportCountsAfterTheDelayNotBefore) {
  FailureDetector d = detector(0.1f);
  EXPECT_EQ(d.update(1'000'000), 0u);
  d.setReported(0b1);
  EXPECT_EQ(d.update(2'000'000), 0u);  // first seen
  EXPECT_EQ(d.update(2'099'999), 0u);  // 1 us short
  EXPECT_EQ(d.update(2'100'000), 0b1u);
  EXPECT_EQ(d.failed(), 0b1u);
}

TEST(FailureDetector, ARecoveryAlsoWaitsForTheDelay) {
  FailureDetector d = detector(0.05f);
  d.setReported(0b100);
  (void)d.update(0);
  ASSERT_EQ(d.update(50'000), 0b100u);
  d.setReported(0);
  EXPECT_EQ(d.update(60'000), 0b100u);
  EXPECT_EQ(d.update(109'999), 0b100u);
  EXPECT_EQ(d.update(110'000), 0u);
}

TEST(FailureDetector, AReportThatFlickersNeverCounts) {
  FailureDetector d = detector(0.1f);
  for (uint64_t t = 0; t < 2'000'000; t += 1000) {
    d.setReported((t / 50'000) % 2 == 0 ? 0b10u : 0u);  // 50 ms on, 50 ms off
    EXPECT_EQ(d.update(t), 0u) << "t = " << t;
  }
}

TEST(FailureDetector, AChangedReportRestartsTheWait) {
  FailureDetector d = detector(0.1f);
  d.setReported(0b1);
  (void)d.update(0);
  d.setReported(0b11);  // a second rotor goes 60 ms later
  EXPECT_EQ(d.update(60'000), 0u);
  EXPECT_EQ(d.update(159'999), 0u);
  EXPECT_EQ(d.update(160'000), 0b11u);
}

TEST(FailureDetector, ZeroDelayCountsAtOnce) {
  FailureDetector d = detector(0.f);
  d.setReported(0b100000);
  EXPECT_EQ(d.update(5), 0b100000u);
}

TEST(FailureDetector, ATimeGoingBackwardsRestartsTheWait) {
  FailureDetector d = detector(0.1f);
  d.setReported(0b1);
  (void)d.update(1'000'000);
  EXPECT_EQ(d.update(500'000), 0u);  // (the board's clock was reset) no unsigned wrap-around
  EXPECT_EQ(d.update(599'999), 0u);
  EXPECT_EQ(d.update(600'000), 0b1u);
}

TEST(FailureDetector, ResetForgetsEverything) {
  FailureDetector d = detector(0.f);
  d.setReported(0b1);
  ASSERT_EQ(d.update(0), 0b1u);
  d.reset();
  EXPECT_EQ(d.failed(), 0u);
  EXPECT_EQ(d.reported(), 0u);
  EXPECT_EQ(d.update(1), 0u);
}

TEST(FailureDetector, OutOfRangeDelaysAreRefusedAndTheOldOneKept) {
  FailureDetector d = detector(0.2f);
  for (float bad : {-0.01f, 10.5f, std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::infinity()}) {
    FailureDetectorParams p;
    p.delay = bad;
    const Result r = d.setParams(p);
    EXPECT_FALSE(r) << bad;
    EXPECT_NE(std::string(r.message).find("FA_FD_DELAY"), std::string::npos);
    EXPECT_FLOAT_EQ(d.params().delay, 0.2f);
  }
}

// Property: over random report sequences, a mask is confirmed exactly when it has been reported
// without change for at least the delay (checked against a direct scan of the history).
TEST(FailureDetector, ConfirmsExactlyTheReportsThatHeld) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step_us(100, 30'000);
  std::uniform_int_distribution<int> change(0, 9);
  for (int trial = 0; trial < 200; ++trial) {
    const float delay = static_cast<float>(trial % 5) * 0.025f;
    FailureDetector d = detector(delay);
    const uint64_t delay_us = static_cast<uint64_t>(std::lround(delay * 1e6f));
    uint64_t t = 0;
    uint32_t mask = 0, expected = 0;
    uint64_t since = 0;  // the first update that saw the present report
    for (int k = 0; k < 500; ++k) {
      t += static_cast<uint64_t>(step_us(rng));
      const uint32_t before = mask;
      if (change(rng) == 0) {
        mask = static_cast<uint32_t>(rng() & 0x3fu);
      }
      if (k == 0 || mask != before) since = t;
      d.setReported(mask);
      if (mask != expected && t - since >= delay_us) expected = mask;
      ASSERT_EQ(d.update(t), expected) << "trial " << trial << " step " << k;
    }
  }
}
