// LexicographicSimplex on small problems solved by hand, in float and in double: levels in order,
// finished levels kept, infeasible rows met as nearly as possible, warm starts, bad input, the
// iteration cap. Then thousands of random problems checked level by level against an independent
// solver (the tests' dense textbook simplex, support/dense_simplex.hpp, in long double), and
// against the library itself solving only a prefix of the levels: a later level never makes an
// earlier one worse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "control_allocation/LexicographicSimplexImpl.hpp"
#include "support/dense_simplex.hpp"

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

// ---- random problems against an independent solver --------------------------------------------

namespace {

constexpr int kRows = 6;
constexpr int kStructs = 8;
constexpr int kLevels = 4;

// One lexicographic problem in the library's form: rows A x - p + q = b, lo <= x <= hi, level l
// minimizes c_l x + w_l (p + q). The data are held in double but already rounded to the scalar
// type under test, so both solvers see the same problem.
struct Problem {
  int m{0}, n{0}, levels{0};
  double A[kRows][kStructs]{}, b[kRows]{}, lo[kStructs]{}, hi[kStructs]{};
  double c[kLevels][kStructs]{}, w[kLevels][kRows]{};
  double start[kStructs]{};
  bool has_start{false};

  // Level l at x (the elastic slacks at their least, |row residual|; weights are >= 0).
  double objective(int l, const double* x) const {
    double f = 0.0;
    for (int j = 0; j < n; ++j) {
      f += c[l][j] * x[j];
    }
    for (int i = 0; i < m; ++i) {
      double r = b[i];
      for (int j = 0; j < n; ++j) {
        r -= A[i][j] * x[j];
      }
      f += w[l][i] * std::fabs(r);
    }
    return f;
  }
};

// Random problems of several kinds, all sizes up to 6 x 8 with up to 4 levels: dense real data;
// rows that some point of the box meets exactly (so level 0 ends at 0, on degenerate vertices);
// small integer coefficients, repeated rows and zero columns (ties everywhere). Each level weighs
// some rows, costs some variables, or both; level 0 usually weighs rows, as in the allocator.
template <typename S>
Problem randomProblem(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  auto round = [](double v) { return static_cast<double>(static_cast<S>(v)); };
  Problem P;
  P.m = 1 + pick(rng) % kRows;
  P.n = 1 + pick(rng) % kStructs;
  P.levels = 1 + pick(rng) % kLevels;
  const int kind = pick(rng) % 4;  // 0, 1 dense; 2 rows met in the box; 3 integer, repeated rows
  for (int j = 0; j < P.n; ++j) {
    P.lo[j] = round(-0.5 + 0.4 * U(rng));
    P.hi[j] = round(0.5 + 0.4 * U(rng));
    if (pick(rng) < 5) {
      P.hi[j] = P.lo[j];  // a fixed variable
    }
  }
  for (int i = 0; i < P.m; ++i) {
    for (int j = 0; j < P.n; ++j) {
      P.A[i][j] = round(kind == 3 ? static_cast<double>(pick(rng) % 3 - 1) : U(rng));
    }
    if (kind == 3 && i > 0 && pick(rng) < 30) {
      std::copy(P.A[i - 1], P.A[i - 1] + P.n, P.A[i]);
    }
    P.b[i] = round(3.0 * U(rng));
  }
  if (kind == 2) {  // b = A x0 with x0 in the box
    double x0[kStructs];
    for (int j = 0; j < P.n; ++j) {
      x0[j] = P.lo[j] + (0.5 + 0.5 * U(rng)) * (P.hi[j] - P.lo[j]);
    }
    for (int i = 0; i < P.m; ++i) {
      double v = 0.0;
      for (int j = 0; j < P.n; ++j) {
        v += P.A[i][j] * x0[j];
      }
      P.b[i] = round(v);
    }
  }
  for (int l = 0; l < P.levels; ++l) {
    const int what = (l == 0 && pick(rng) < 80) ? 0 : pick(rng) % 3;  // 0 rows, 1 costs, 2 both
    bool any = false;
    if (what != 1) {
      for (int i = 0; i < P.m; ++i) {
        if (pick(rng) < 60) {
          P.w[l][i] = pick(rng) < 50 ? 1.0 : round(0.1 + 1.9 * (0.5 + 0.5 * U(rng)));
          any = true;
        }
      }
    }
    if (what != 0) {
      for (int j = 0; j < P.n; ++j) {
        if (pick(rng) < 60) {
          P.c[l][j] = round(kind == 3 ? static_cast<double>(pick(rng) % 3 - 1) : U(rng));
          any = any || P.c[l][j] != 0.0;
        }
      }
    }
    if (!any) {
      P.w[l][pick(rng) % P.m] = 1.0;
    }
  }
  P.has_start = pick(rng) < 70;
  for (int j = 0; j < P.n; ++j) {
    P.start[j] = round(1.2 * U(rng));  // inside or outside the box
  }
  return P;
}

// The least value of each level in turn, by the tests' dense simplex in long double (a 64-bit
// mantissa, so that its own round-off stays far below what it judges). Columns: x' = x - lo with
// box rows x' + s = hi - lo, the elastic slacks p, q (the starting basis takes q_i or p_i by the
// sign of row i's residual at x = lo), and a slack t_l per held level. Once level k is minimized it
// is held, for the levels after it, at most at hold(k, its least value), plus 1e-15 (relative) of
// room for the solver's round-off: at the least value itself for the lexicographic optimum, or
// elsewhere.
template <typename Hold>
std::vector<double> textbookLevels(const Problem& P, Hold hold) {
  using Real = long double;
  const int m = P.m, n = P.n;
  const int cp = 2 * n, cq = 2 * n + m, ct = 2 * n + 2 * m;  // (x' from 0, s from n)
  const int cols = ct + P.levels;
  test::DenseSimplex<Real> lp(cols);
  for (int i = 0; i < m; ++i) {
    std::vector<Real> row(static_cast<size_t>(cols), 0);
    Real r = P.b[i];
    for (int j = 0; j < n; ++j) {
      row[static_cast<size_t>(j)] = P.A[i][j];
      r -= static_cast<Real>(P.A[i][j]) * P.lo[j];
    }
    row[static_cast<size_t>(cp + i)] = -1;
    row[static_cast<size_t>(cq + i)] = 1;
    lp.addRow(row, r, r >= 0 ? cq + i : cp + i);
  }
  for (int j = 0; j < n; ++j) {
    std::vector<Real> row(static_cast<size_t>(cols), 0);
    row[static_cast<size_t>(j)] = 1;
    row[static_cast<size_t>(n + j)] = 1;
    lp.addRow(row, static_cast<Real>(P.hi[j]) - P.lo[j], n + j);
  }
  std::vector<double> least;
  for (int k = 0; k < P.levels; ++k) {
    std::vector<Real> c(static_cast<size_t>(cols), 0);
    Real constant = 0;  // the level's costs at x = lo
    for (int j = 0; j < n; ++j) {
      c[static_cast<size_t>(j)] = P.c[k][j];
      constant += static_cast<Real>(P.c[k][j]) * P.lo[j];
    }
    for (int i = 0; i < m; ++i) {
      c[static_cast<size_t>(cp + i)] = P.w[k][i];
      c[static_cast<size_t>(cq + i)] = P.w[k][i];
    }
    least.push_back(static_cast<double>(lp.minimize(c) + constant));
    const Real held = hold(k, least.back());
    c[static_cast<size_t>(ct + k)] = 1;
    lp.addRow(c, held + 1e-15L * (1 + std::fabs(held)) - constant, ct + k);
  }
  return least;
}

// The library's answer on the first `levels` levels of P.
template <typename S>
typename LexicographicSimplex<S, kRows, kStructs, kLevels>::Status libraryAnswer(const Problem& P,
                                                                                 int levels,
                                                                                 double* x) {
  LexicographicSimplex<S, kRows, kStructs, kLevels> lp;
  return libraryAnswer(lp, P, levels, x);
}

// The same with a given solver (which keeps its last basis: a warm start when it is on).
template <typename S>
typename LexicographicSimplex<S, kRows, kStructs, kLevels>::Status libraryAnswer(
    LexicographicSimplex<S, kRows, kStructs, kLevels>& lp, const Problem& P, int levels,
    double* x) {
  lp.reset(P.m, P.n, levels);
  for (int i = 0; i < P.m; ++i) {
    for (int j = 0; j < P.n; ++j) {
      lp.setCoefficient(i, j, static_cast<S>(P.A[i][j]));
    }
    lp.setRhs(i, static_cast<S>(P.b[i]));
    for (int l = 0; l < levels; ++l) {
      lp.setWeight(l, i, static_cast<S>(P.w[l][i]));
    }
  }
  for (int j = 0; j < P.n; ++j) {
    lp.setBounds(j, static_cast<S>(P.lo[j]), static_cast<S>(P.hi[j]));
    for (int l = 0; l < levels; ++l) {
      lp.setCost(l, j, static_cast<S>(P.c[l][j]));
    }
    if (P.has_start) {
      lp.setStart(j, static_cast<S>(P.start[j]));
    }
  }
  const auto status = lp.solve(256);
  for (int j = 0; j < P.n; ++j) {
    x[j] = static_cast<double>(lp.x(j));
  }
  return status;
}

// Allowed difference in a level's value, relative to 1 + |value|. Float carries the solver's 1e-5
// cost tolerance (a column whose reduced cost is below it is not fixed, and may move by up to the
// box width afterwards) and single-precision data; double its 1e-11. Some random problems amplify
// an earlier level's slack a thousandfold in a later level's optimum. Over 100,000 problems per
// type the largest differences seen were 1.9e-5 (float) and 4e-11 (double).
template <typename S>
double levelTolerance(double value) {
  return (sizeof(S) == 4 ? 2e-4 : 1e-9) * (1.0 + std::fabs(value));
}

}  // namespace

// The oracle itself, on the hand-solved two-level example: level 0 (the row met) is 0, and level 1
// with it held is -(1 + 2 * 3) = -7; with the row's error allowed up to 2 it is -(3 + 2 * 3) = -9.
TEST(SimplexOracle, SolvesTheTwoLevelExample) {
  Problem P;
  P.m = 1;
  P.n = 2;
  P.levels = 2;
  P.A[0][0] = P.A[0][1] = 1.0;
  P.b[0] = 4.0;
  P.w[0][0] = 1.0;
  P.lo[0] = P.lo[1] = 0.0;
  P.hi[0] = P.hi[1] = 3.0;
  P.c[1][0] = -1.0;
  P.c[1][1] = -2.0;
  const std::vector<double> strict = textbookLevels(P, [](int, double least) { return least; });
  EXPECT_NEAR(strict[0], 0.0, 1e-12);
  EXPECT_NEAR(strict[1], -7.0, 1e-12);
  const std::vector<double> loose = textbookLevels(P, [](int, double) { return 2.0; });
  EXPECT_NEAR(loose[0], 0.0, 1e-12);
  EXPECT_NEAR(loose[1], -9.0, 1e-12);
}

// The library's answer x is lexicographically optimal, checked level by level against the oracle
// from two sides. From above: level k is no worse than the lexicographic optimum s_k (level k
// minimized with every earlier level held at its own optimum), so neither a poor level nor a level
// bought by giving up an earlier one passes. From below, a consistency check of both solvers: level
// k is no better than the least value g_k with the earlier levels held where the library left them
// (a set its answer lies in). Between the two, float's round-off on an earlier level, which a later
// level can amplify either way, is not counted against it. The answer lies in its box.
template <class S>
void expectOptimalOnEveryLevel(const Problem& P, const double* x, const std::string& what) {
  for (int j = 0; j < P.n; ++j) {
    ASSERT_GE(x[j], P.lo[j]) << what;
    ASSERT_LE(x[j], P.hi[j]) << what;
  }
  double reached[kLevels];
  for (int k = 0; k < P.levels; ++k) {
    reached[k] = P.objective(k, x);
  }
  std::vector<double> optimum, given_reached;
  try {
    optimum = textbookLevels(P, [](int, double least) { return least; });
    given_reached = textbookLevels(P, [&](int k, double) { return reached[k]; });
  } catch (const std::exception& e) {
    FAIL() << what << ": " << e.what();
  }
  for (int k = 0; k < P.levels; ++k) {
    const size_t kk = static_cast<size_t>(k);
    ASSERT_LE(reached[k], optimum[kk] + levelTolerance<S>(optimum[kk]))
        << what << " level " << k << " of " << P.levels;
    ASSERT_GE(reached[k], given_reached[kk] - levelTolerance<S>(given_reached[kk]))
        << what << " level " << k << " of " << P.levels;
  }
}

// Random problems, each solved cold (expectOptimalOnEveryLevel says what is checked).
TYPED_TEST(Simplex, RandomProblemsAreOptimalOnEveryLevelByTheOracle) {
  using S = TypeParam;
  std::mt19937 rng(sizeof(S) == 4 ? 11u : 12u);
  for (int trial = 0; trial < 3000; ++trial) {
    const Problem P = randomProblem<S>(rng);
    double x[kStructs];
    ASSERT_EQ(libraryAnswer<S>(P, P.levels, x), TestFixture::Lp::Status::Optimal) << trial;
    ASSERT_NO_FATAL_FAILURE(expectOptimalOnEveryLevel<S>(P, x, "trial " + std::to_string(trial)));
  }
}

// Solving more levels never makes an earlier one worse: level k's value after all levels is no
// worse than its value when the library solves levels 0..k only (where k is the last level).
TYPED_TEST(Simplex, LaterLevelsNeverWorsenAnEarlierOne) {
  using S = TypeParam;
  std::mt19937 rng(sizeof(S) == 4 ? 21u : 22u);
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Problem P = randomProblem<S>(rng);
    double all[kStructs];
    ASSERT_EQ(libraryAnswer<S>(P, P.levels, all), TestFixture::Lp::Status::Optimal) << trial;
    for (int k = 0; k + 1 < P.levels; ++k) {
      double prefix[kStructs];
      ASSERT_EQ(libraryAnswer<S>(P, k + 1, prefix), TestFixture::Lp::Status::Optimal) << trial;
      const double alone = P.objective(k, prefix);
      EXPECT_LE(P.objective(k, all), alone + levelTolerance<S>(alone))
          << "trial " << trial << " level " << k << " of " << P.levels;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3000);  // (about 1.5 earlier levels per problem)
}

// Warm starts on sequences of problems that change a little from one solve to the next (every
// coefficient, right-hand side and bound moved by up to 2 %, as a rate loop's demands do), and
// sometimes a lot: each answer is optimal on every level by the oracle, as a cold solve's is. Most
// warm solves keep the previous basis and need no pivot (the path that factors only the basis and
// prices with its dual solution); some need pivots from it (the tableau built on the first one).
TYPED_TEST(Simplex, WarmStartsOnChangingProblemsAreOptimalOnEveryLevelByTheOracle) {
  using S = TypeParam;
  std::mt19937 rng(sizeof(S) == 4 ? 31u : 32u);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto round = [](double v) { return static_cast<double>(static_cast<S>(v)); };
  int warm_no_pivot = 0;
  int warm_pivots = 0;
  int solves = 0;
  for (int trial = 0; trial < 600; ++trial) {
    Problem P = randomProblem<S>(rng);
    typename TestFixture::Lp lp;
    lp.setWarmStart(true);
    for (int step = 0; step < 10; ++step) {
      if (step > 0) {
        const double e = step % 5 == 0 ? 0.3 : 0.02;  // mostly small moves, now and then a jump
        for (int i = 0; i < P.m; ++i) {
          for (int j = 0; j < P.n; ++j) {
            P.A[i][j] = round(P.A[i][j] + e * U(rng));
          }
          P.b[i] = round(P.b[i] + 3.0 * e * U(rng));
        }
        for (int j = 0; j < P.n; ++j) {
          if (P.hi[j] > P.lo[j]) {
            P.lo[j] = round(P.lo[j] + 0.25 * e * U(rng));
            P.hi[j] = round(std::max(P.lo[j], P.hi[j] + 0.25 * e * U(rng)));
          }
        }
      }
      double x[kStructs];
      ASSERT_EQ(libraryAnswer<S>(lp, P, P.levels, x), TestFixture::Lp::Status::Optimal)
          << trial << " " << step;
      ++solves;
      if (lp.lastSolveWarm()) {
        warm_no_pivot += lp.iterations() == 0 ? 1 : 0;
        warm_pivots += lp.iterations() > 0 ? 1 : 0;
      }
      ASSERT_NO_FATAL_FAILURE(expectOptimalOnEveryLevel<S>(
          P, x, "trial " + std::to_string(trial) + " step " + std::to_string(step)));
    }
  }
  // Both warm paths are exercised (of 6000 solves, about 4600 warm without a pivot and 400 warm
  // with pivots).
  EXPECT_GT(warm_no_pivot, solves / 2);
  EXPECT_GT(warm_pivots, solves / 30);
}
