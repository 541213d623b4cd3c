// DerivativeEstimator: exact on a ramp once settled, the first-order filter's step response by
// hand, priming, skipped non-finite samples, the unfiltered case.
#include <gtest/gtest.h>

#include "fullact/derivative_estimator/DerivativeEstimator.hpp"

using namespace fullact;

TEST(DerivativeEstimator, FirstSamplePrimesThenFiltersTheDifferenceQuotient) {
  DerivativeEstimator d;
  ASSERT_TRUE(d.setCutoff(5.f));
  EXPECT_TRUE(d.update(0.001f, Vec3(3.f, 0.f, 0.f)).isZero());  // primes only
  // x grows 2 /s: raw derivative 2; one step of the filter gives alpha * 2 with
  // alpha = dt / (dt + 1 / (2 pi fc)) = 0.001 / (0.001 + 0.0318310) = 0.0304226.
  const Vec3 v = d.update(0.001f, Vec3(3.002f, 0.f, 0.f));
  EXPECT_NEAR(v.x(), 2.f * 0.0304226f, 2e-4f);
  for (int k = 2; k < 2000; ++k)
    d.update(0.001f, Vec3(3.f + 0.002f * static_cast<float>(k), 0.f, 0.f));
  EXPECT_NEAR(d.value().x(), 2.f, 2e-3f);  // settled on the ramp
}

TEST(DerivativeEstimator, ZeroCutoffIsTheRawQuotientAndNaNIsSkipped) {
  DerivativeEstimator d;
  ASSERT_TRUE(d.setCutoff(0.f));
  d.update(0.01f, Vec3(0.f, 1.f, 2.f));
  EXPECT_TRUE(d.update(0.01f, Vec3(0.f, 1.1f, 1.f)).isApprox(Vec3(0.f, 10.f, -100.f), 1e-4f));
  const Vec3 before = d.value();
  EXPECT_EQ(d.update(0.01f, Vec3(kNaN, 0.f, 0.f)), before);  // skipped, previous sample kept
  EXPECT_TRUE(d.update(0.01f, Vec3(0.f, 1.2f, 1.f)).isApprox(Vec3(0.f, 10.f, 0.f), 1e-4f));
  d.reset();
  EXPECT_TRUE(d.value().isZero());
  EXPECT_TRUE(d.update(0.01f, Vec3(5.f, 5.f, 5.f)).isZero());  // primes again
}

TEST(DerivativeEstimator, RefusesNegativeOrNonFiniteCutoff) {
  DerivativeEstimator d;
  ASSERT_TRUE(d.setCutoff(30.f));
  EXPECT_FALSE(d.setCutoff(-1.f));
  EXPECT_FALSE(d.setCutoff(kNaN));
  EXPECT_FLOAT_EQ(d.cutoff(), 30.f);
}
