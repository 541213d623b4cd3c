// LexicographicSimplex on small problems solved by hand, in float and in double: levels in order,
// finished levels kept, infeasible rows met as nearly as possible, warm starts, bad input, the
// iteration cap; and optimality of the first level against random points of the box.
#include <gtest/gtest.h>

#include <random>

#include "control_allocation/LexicographicSimplexImpl.hpp"

using namespace fullact;

namespace {

template <typename S>
class Simplex : public ::testing::Test {
 public:
  using Lp = LexicographicSimplex<S, 6, 8, 4>;
  static constexpr S kTol = sizeof(S) == 4 ? S(1e-5) : S(1e-10);
};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Simplex, Scalars);

// Row x0 + x1 = 4 held at level 0, then maximize x0 + 2 x1 with x in [0, 3]^2: x = (1, 3).
template <typename Lp>
void buildTwoLevelExample(Lp& lp) {
  lp.reset(1, 2, 2);
  lp.setCoefficient(0, 0, 1);
  lp.setCoefficient(0, 1, 1);
  lp.setRhs(0, 4);
  lp.setWeight(0, 0, 1);
  lp.setBounds(0, 0, 3);
  lp.setBounds(1, 0, 3);
  lp.setCost(1, 0, -1);
  lp.setCost(1, 1, -2);
}

}  // namespace

// The two-level example: the second level picks (1, 3) among the first level's optima.
TYPED_TEST(Simplex, SecondLevelOptimizesAmongTheFirstLevelsOptima) {
  using S = TypeParam;
  typename TestFixture::Lp lp;
  buildTwoLevelExample(lp);
  ASSERT_EQ(lp.solve(32), TestFixture::Lp::Status::Optimal);
  EXPECT_NEAR(lp.x(0), S(1), TestFixture::kTol);
  EXPECT_NEAR(lp.x(1), S(3), TestFixture::kTol);
}

// The same optimum from a start inside the box, and from one outside it (clamped into it).
TYPED_TEST(Simplex, AnyStartReachesTheSameOptimum) {
  using S = TypeParam;
  for (const S start : {S(0.5), S(2.5), S(-7), S(9)}) {
    typename TestFixture::Lp lp;
    buildTwoLevelExample(lp);
    lp.setStart(0, start);
    lp.setStart(1, start);
    ASSERT_EQ(lp.solve(32), TestFixture::Lp::Status::Optimal) << start;
    EXPECT_NEAR(lp.x(0), S(1), TestFixture::kTol) << start;
    EXPECT_NEAR(lp.x(1), S(3), TestFixture::kTol) << start;
  }
}

// Row 0 (x0 + x1 = 10) cannot be met in [0, 3]^2: its least L1 error, 4, is at x0 = x1 = 3. Row 1
// (x0 - x2 = 0 at level 1, x2 in [0, 1]) must then live with x0 = 3: x2 = 1 (error 2), and level 2
// (maximize x1 - x0) may not trade row 0's error for its own gain.
TYPED_TEST(Simplex, InfeasibleRowsAreMetAsNearlyAsPossibleInPriorityOrder) {
  using S = TypeParam;
  typename TestFixture::Lp lp;
  lp.reset(2, 3, 3);
  lp.setCoefficient(0, 0, 1);
  lp.setCoefficient(0, 1, 1);
  lp.setRhs(0, 10);
  lp.setWeight(0, 0, 1);
  lp.setCoefficient(1, 0, 1);
  lp.setCoefficient(1, 2, -1);
  lp.setWeight(1, 1, 1);
  lp.setBounds(0, 0, 3);
  lp.setBounds(1, 0, 3);
  lp.setBounds(2, 0, 1);
  lp.setCost(2, 0, 1);
  lp.setCost(2, 1, -1);
  ASSERT_EQ(lp.solve(32), TestFixture::Lp::Status::Optimal);
  EXPECT_NEAR(lp.x(0), S(3), TestFixture::kTol);
  EXPECT_NEAR(lp.x(1), S(3), TestFixture::kTol);
  EXPECT_NEAR(lp.x(2), S(1), TestFixture::kTol);
}

// Maximize a scale s in [0, 1] with x0 = 2 s and x1 = 3 s held (levels 0 and 1 the rows' errors,
// level 2 the scale), x in [0, 1]^2: the x1 bound caps it at s = 1/3.
TYPED_TEST(Simplex, ScaleIsCappedByTheTightestBound) {
  using S = TypeParam;
  typename TestFixture::Lp lp;
  lp.reset(2, 3, 2);
  lp.setCoefficient(0, 0, 1);
  lp.setCoefficient(0, 2, -2);
  lp.setCoefficient(1, 1, 1);
  lp.setCoefficient(1, 2, -3);
  lp.setWeight(0, 0, 1);
  lp.setWeight(0, 1, 1);
  lp.setBounds(0, 0, 1);
  lp.setBounds(1, 0, 1);
  lp.setBounds(2, 0, 1);
  lp.setStart(2, 1);
  lp.setCost(1, 2, -1);
  ASSERT_EQ(lp.solve(32), TestFixture::Lp::Status::Optimal);
  EXPECT_NEAR(lp.x(2), S(1) / 3, TestFixture::kTol);
  EXPECT_NEAR(lp.x(0), S(2) / 3, TestFixture::kTol);
  EXPECT_NEAR(lp.x(1), S(1), TestFixture::kTol);
}

TYPED_TEST(Simplex, BadInputIsRefused) {
  using S = TypeParam;
  typename TestFixture::Lp lp;
  lp.reset(0, 2, 1);  // no rows
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
  lp.reset(7, 2, 1);  // more rows than the storage has
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
  lp.reset(1, 2, 5);  // more levels than the storage has
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
  lp.reset(1, 2, 1);
  lp.setBounds(0, 1, 0);  // lower above upper
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
  lp.setBounds(0, 0, std::numeric_limits<S>::quiet_NaN());
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
  lp.setBounds(0, 0, std::numeric_limits<S>::infinity());
  EXPECT_EQ(lp.solve(8), TestFixture::Lp::Status::BadInput);
}

// Stopped before the optimum, the iterate is still inside the bounds.
TYPED_TEST(Simplex, IterationCapLeavesABoundedIterate) {
  using S = TypeParam;
  typename TestFixture::Lp lp;
  buildTwoLevelExample(lp);
  EXPECT_EQ(lp.solve(0), TestFixture::Lp::Status::IterationLimit);
  EXPECT_EQ(lp.iterations(), 0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_GE(lp.x(j), S(0));
    EXPECT_LE(lp.x(j), S(3));
  }
}

// Random problems with 6 rows and 8 variables in random boxes, level 0 the rows' L1 error: no point
// of the box does better than the solver's answer, and the later levels (random costs) never make
// it worse than it was.
TYPED_TEST(Simplex, FirstLevelIsOptimalOnRandomProblems) {
  using S = TypeParam;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1., 1.);
  for (int trial = 0; trial < 2000; ++trial) {
    typename TestFixture::Lp lp;
    S A[6][8];
    S b[6];
    S lo[8];
    S hi[8];
    lp.reset(6, 8, 3);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 8; ++j) {
        A[i][j] = static_cast<S>(U(rng));
        lp.setCoefficient(i, j, A[i][j]);
      }
      b[i] = static_cast<S>(3. * U(rng));
      lp.setRhs(i, b[i]);
      lp.setWeight(0, i, 1);
    }
    for (int j = 0; j < 8; ++j) {
      lo[j] = static_cast<S>(-0.5 + 0.4 * U(rng));
      hi[j] = static_cast<S>(0.5 + 0.4 * U(rng));
      lp.setBounds(j, lo[j], hi[j]);
      lp.setCost(1, j, static_cast<S>(U(rng)));
      lp.setCost(2, j, static_cast<S>(U(rng)));
      lp.setStart(j, static_cast<S>(U(rng)));
    }
    ASSERT_EQ(lp.solve(64), TestFixture::Lp::Status::Optimal) << trial;
    auto l1 = [&](const S* x) {
      double e = 0.;
      for (int i = 0; i < 6; ++i) {
        double r = b[i];
        for (int j = 0; j < 8; ++j) {
          r -= static_cast<double>(A[i][j]) * static_cast<double>(x[j]);
        }
        e += std::fabs(r);
      }
      return e;
    };
    S x[8];
    for (int j = 0; j < 8; ++j) {
      x[j] = lp.x(j);
      ASSERT_GE(x[j], lo[j]) << trial;
      ASSERT_LE(x[j], hi[j]) << trial;
    }
    const double best = l1(x);
    for (int k = 0; k < 200; ++k) {
      S y[8];
      for (int j = 0; j < 8; ++j) {
        const double t = 0.5 + 0.5 * U(rng);
        y[j] = static_cast<S>(static_cast<double>(lo[j]) + t * static_cast<double>(hi[j] - lo[j]));
      }
      ASSERT_GE(l1(y), best - 1e3 * static_cast<double>(TestFixture::kTol)) << trial;
    }
  }
}
