// LateralThrustLimit: constant mode, table interpolation, periodicity, clamping, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fullact/lateral_limit/LateralThrustLimit.hpp"

using namespace fullact;

namespace {
// Table value = 0.1 + 0.01 * i + 0.2 * normal: linear in both grid coordinates but across the wrap.
LateralThrustLimit::Table rampTable() {
  LateralThrustLimit::Table t{};
  for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
    for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
      t[i][j] = 0.1f + 0.01f * i + 0.2f * j / (LateralThrustLimit::kNormalLevels - 1);
    }
  }
  return t;
}
}  // namespace

TEST(LateralThrustLimit, ConstantEverywhere) {
  LateralThrustLimit l;
  ASSERT_TRUE(l.setConstant(0.2f).ok);
  EXPECT_FALSE(l.isTable());
  EXPECT_FLOAT_EQ(l.maxLateral(1.f, 0.5f), 0.2f);
  EXPECT_FLOAT_EQ(l.maxLateral(Vec2(0.f, 0.f), 0.9f), 0.2f);
  EXPECT_FLOAT_EQ(l.minOverDirections(0.1f), 0.2f);
}

TEST(LateralThrustLimit, RejectsBadValuesAndKeepsOld) {
  LateralThrustLimit l;
  ASSERT_TRUE(l.setConstant(0.2f).ok);
  EXPECT_FALSE(l.setConstant(-0.1f).ok);
  EXPECT_FALSE(l.setConstant(std::nanf("")).ok);
  LateralThrustLimit::Table t = rampTable();
  t[3][4] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(l.setTable(t).ok);
  t[3][4] = -1.f;
  EXPECT_FALSE(l.setTable(t).ok);
  EXPECT_FALSE(l.isTable());
  EXPECT_FLOAT_EQ(l.constant(), 0.2f);
}

TEST(LateralThrustLimit, InterpolatesBilinearlyAndWraps) {
  LateralThrustLimit l;
  ASSERT_TRUE(l.setTable(rampTable()).ok);
  const float step = 2.f * kPi / LateralThrustLimit::kDirections;
  const float dn = 1.f / (LateralThrustLimit::kNormalLevels - 1);
  // The entries are stored to half a step of their 16-bit scale (values up to 1.01: 2^-15).
  const float q = 0.5f * l.resolution();
  EXPECT_EQ(l.resolution(), 1.f / 32768.f);
  // On grid points.
  EXPECT_NEAR(l.maxLateral(0.f, 0.f), 0.1f, q + 1e-6f);
  EXPECT_NEAR(l.maxLateral(5 * step, 3 * dn), 0.1f + 0.05f + 0.2f * 3 * dn, q + 1e-5f);
  // Half way in both directions.
  EXPECT_NEAR(l.maxLateral(5.5f * step, 3.5f * dn), 0.1f + 0.055f + 0.2f * 3.5f * dn, q + 1e-5f);
  // Periodic: -step/2 lies between the last entry and the first.
  const float last = 0.1f + 0.01f * (LateralThrustLimit::kDirections - 1);
  EXPECT_NEAR(l.maxLateral(-0.5f * step, 0.f), 0.5f * (last + 0.1f), q + 1e-5f);
  EXPECT_NEAR(l.maxLateral(2.f * kPi + 5 * step, 0.f), l.maxLateral(5 * step, 0.f), q + 1e-5f);
  // Normal thrust clamped into the table.
  EXPECT_NEAR(l.maxLateral(0.f, -3.f), 0.1f, q + 1e-6f);
  EXPECT_NEAR(l.maxLateral(0.f, 7.f), 0.3f, q + 1e-6f);
  // Direction from a vector; a zero vector gets the minimum over directions.
  EXPECT_NEAR(l.maxLateral(Vec2(0.f, 1.f), 0.f), l.maxLateral(kPi / 2.f, 0.f), q + 1e-6f);
  EXPECT_NEAR(l.maxLateral(Vec2(0.f, 0.f), 0.f), 0.1f, q + 1e-6f);
  EXPECT_NEAR(l.minOverDirections(1.f), 0.3f, q + 1e-6f);
  // Non-finite queries are answered conservatively, never with NaN.
  EXPECT_EQ(l.maxLateral(std::nanf(""), 0.5f), 0.f);
  EXPECT_EQ(l.maxLateral(0.3f, std::nanf("")), 0.f);
}

TEST(LateralThrustLimit, VectorDirectionMatchesAngleLookup) {
  // The vector form locates the direction with a fast atan2; over random vectors it must agree with
  // the angle form (library atan2) to far below the grid resolution.
  LateralThrustLimit l;
  ASSERT_TRUE(l.setTable(rampTable()).ok);
  std::mt19937 g(3u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < 100000; ++i) {
    const Vec2 v(u(g), u(g));
    if (v.squaredNorm() < 1e-10f) continue;
    const float n = 0.5f * (u(g) + 1.f);
    const float a = l.maxLateral(v, n);
    const float b = l.maxLateral(std::atan2(v.y(), v.x()), n);
    // The ramp table climbs 0.01 per 5 deg cell (0.115 per rad) except in the last cell, (-5, 0)
    // deg, where it falls back by 0.71 to the first entry: compare outside that cell, where 2e-5 of
    // value is about 2e-4 rad of direction.
    const float angle = std::atan2(v.y(), v.x());
    if (angle >= 0.f || angle < -deg2rad(5.f)) {
      ASSERT_NEAR(a, b, 2e-5f) << v.transpose();
    }
  }
  EXPECT_EQ(l.maxLateral(Vec2(std::nanf(""), 0.f), 0.5f), 0.f);
}

TEST(LateralThrustLimit, PackedTableKeepsEveryEntryWithinHalfAStep) {
  // setTable picks the smallest power-of-two step that holds the largest entry; each entry is then
  // rounded once. Random tables of several magnitudes.
  std::mt19937 g(11u);
  for (float scale : {0.003f, 0.05f, 0.3f, 0.49f, 1.7f, 40.f}) {
    std::uniform_real_distribution<float> u(0.f, scale);
    LateralThrustLimit::Table t{};
    float largest = 0.f;
    for (auto& row : t) {
      for (float& v : row) {
        v = u(g);
        largest = std::max(largest, v);
      }
    }
    LateralThrustLimit l;
    ASSERT_TRUE(l.setTable(t).ok);
    const float step = l.resolution();
    EXPECT_GE(step * 65535.f, largest) << scale;
    EXPECT_TRUE(step * 0.5f * 65535.f < largest || step == 1.f / 1048576.f) << scale;
    EXPECT_EQ(std::exp2(std::round(std::log2(step))), step);  // a power of two
    for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
      for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
        ASSERT_NEAR(l.entry(i, j), t[i][j], 0.5f * step * 1.0001f) << scale;
      }
    }
  }
}

TEST(LateralThrustLimit, EntriesWrittenOneByOneStayWithinOneStep) {
  // The builder's path: entries arrive one at a time, growing from small to large, so the step
  // grows several times and the earlier entries are rounded again: within one final step.
  LateralThrustLimit l;
  ASSERT_TRUE(l.setConstant(0.f).ok);
  LateralThrustLimit::Table t{};
  std::mt19937 g(5u);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
    for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
      t[i][j] = 0.45f * u(g) * static_cast<float>(i + 1) / LateralThrustLimit::kDirections;
      ASSERT_TRUE(l.setEntry(i, j, t[i][j]).ok);
    }
  }
  EXPECT_FALSE(l.isTable());  // not in force until useTable()
  EXPECT_EQ(l.maxLateral(0.3f, 0.4f), 0.f);
  l.useTable();
  EXPECT_EQ(l.resolution(), 1.f / 131072.f);  // entries up to 0.45: 2^-17
  for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
    for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
      ASSERT_NEAR(l.entry(i, j), t[i][j], l.resolution()) << i << " " << j;
    }
  }
  EXPECT_FALSE(l.setEntry(0, 0, -1.f).ok);
  EXPECT_FALSE(l.setEntry(0, LateralThrustLimit::kNormalLevels, 0.1f).ok);
  EXPECT_EQ(l.entry(-1, 0), 0.f);
}

TEST(LateralThrustLimit, LocatedDirectionGivesTheSameLimit) {
  // locate() once, then several normal thrusts: exactly the vector look-up, on random vectors,
  // zero and non-finite ones, and in constant mode.
  LateralThrustLimit l;
  ASSERT_TRUE(l.setTable(rampTable()).ok);
  std::mt19937 g(9u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < 20000; ++i) {
    Vec2 v(u(g), u(g));
    if (i % 97 == 0) v.setZero();
    if (i % 101 == 0) v.x() = std::nanf("");
    const LateralThrustLimit::Direction d = l.locate(v);
    for (float n : {u(g), 0.5f * (u(g) + 1.f), 2.f, std::nanf("")}) {
      ASSERT_EQ(l.maxLateral(d, n), l.maxLateral(v, n)) << v.transpose() << " " << n;
    }
  }
  ASSERT_TRUE(l.setConstant(0.2f).ok);
  EXPECT_EQ(l.maxLateral(l.locate(Vec2(0.3f, 0.1f)), 0.4f), 0.2f);
}

// The polynomial atan2 and small-angle sincos (common/math.hpp) the table's look-up and the guard
// use: within their stated accuracy against the double-precision library over every octant, and
// exact where it matters (axes, zero, NaN).
TEST(FastTrigonometry, Atan2PolyWithin2e6EverywhereAndExactOnTheAxes) {
  std::mt19937 g(3u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_real_distribution<float> e(-20.f, 20.f);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float scale = std::pow(2.f, e(g));  // tiny to huge magnitudes
    const float y = scale * u(g);
    const float x = scale * u(g);
    const double err = std::fabs(static_cast<double>(atan2Poly(y, x)) -
                                 std::atan2(static_cast<double>(y), static_cast<double>(x)));
    worst = std::max(worst, err);
  }
  EXPECT_LT(worst, 2e-6);
  EXPECT_EQ(atan2Poly(0.f, 1.f), 0.f);
  EXPECT_FLOAT_EQ(atan2Poly(1.f, 0.f), kPi / 2.f);
  EXPECT_FLOAT_EQ(atan2Poly(-1.f, 0.f), -kPi / 2.f);
  EXPECT_FLOAT_EQ(atan2Poly(0.f, -1.f), kPi);
  EXPECT_NEAR(atan2Poly(1.f, 1.f), kPi / 4.f, 2e-6f);  // (the fit's end point)
  EXPECT_EQ(atan2Poly(0.f, 0.f), 0.f);
  EXPECT_TRUE(std::isnan(atan2Poly(kNaN, 1.f)));
  EXPECT_TRUE(std::isnan(atan2Poly(1.f, kNaN)));
}

TEST(FastTrigonometry, SinCosSmallWithin3e7OnAQuarterTurn) {
  double worst = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    const float a = 0.5f * kPi * static_cast<float>(i) / 100000.f;
    float s = 0.f;
    float c = 0.f;
    sinCosSmall(a, &s, &c);
    worst = std::max({worst, std::fabs(s - std::sin(static_cast<double>(a))),
                      std::fabs(c - std::cos(static_cast<double>(a)))});
  }
  EXPECT_LT(worst, 3e-7);
  float s = 1.f;
  float c = 0.f;
  sinCosSmall(0.f, &s, &c);
  EXPECT_EQ(s, 0.f);
  EXPECT_EQ(c, 1.f);
}
