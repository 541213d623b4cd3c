// Small fixed-size linear program solver: bounded-variable primal simplex with several objectives
// optimized in strict priority order (preemptive / lexicographic LP).
//
//   Row i:   sum_j A(i,j) x_j  -  p_i  +  q_i  =  b_i            (p_i, q_i >= 0: elastic slacks)
//   Bounds:  lo_j <= x_j <= hi_j                                  (finite, for the structural x)
//   Minimize, level 0 first, then level 1 among the level-0 optima, ...:
//            f_l = sum_j c_l(j) x_j + sum_i w_l(i) (p_i + q_i)
//
// The elastic slacks make the all-slack basis feasible for any x at its bounds, so no phase 1 is
// needed: a hard equality is a row whose slacks carry weight at level 0 (infeasible if f_0 > 0 at
// the optimum). A structural variable may start anywhere inside its bounds (a warm start near the
// answer); such a non-basic variable may then move either way until it reaches a bound or enters.
// Levels are optimized one after the other. A level usually ends with each of its cost variables
// non-basic at its best bound (an elastic slack at 0, a scale at its maximum): it then cannot do
// better, needs no pricing to prove it, and keeps its optimum exactly by fixing those variables.
// Otherwise, when pricing finds nothing that improves it, the non-basic columns with a significant
// reduced cost on it are fixed (their movement could only worsen it), so a later level never trades
// a finished one against float round-off. The prioritised allocation alternates two
// kinds of level: weights w = 1 on a priority level's rows (its L1 error), then a cost -1 on that
// level's scale variable (maximize it). Everything lives in fixed arrays (no heap); the number of
// pivots is capped, and the iterate stays primal feasible, so stopping early still returns bounded
// x.
//
// detail/: an implementation type of the control allocation, not public API. This header holds the
// class layout (an allocator embeds its LP, no heap) and the small setters; the solver's member
// functions are defined in src/control_allocation/LexicographicSimplexImpl.hpp, which only the
// translation units that solve LPs include.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

namespace fullact {

template <typename S>
struct SimplexTolerances;
template <>
struct SimplexTolerances<float> {
  static constexpr float cost = 1e-5f;
  static constexpr float pivot = 1e-5f;
};
template <>
struct SimplexTolerances<double> {
  static constexpr double cost = 1e-11;
  static constexpr double pivot = 1e-11;
};

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
class LexicographicSimplex {
 public:
  static constexpr int kMaxVars = kMaxStruct + 2 * kMaxRows;
  static constexpr int kMaxCols = kMaxStruct + kMaxRows;      // stored tableau columns
  static constexpr int kPricedVars = (kMaxVars + 3) / 4 * 4;  // pricing runs in four lanes
  enum class Status { Optimal, IterationLimit, Unbounded, BadInput };
  // Array bounds are sizes; the counts above are ints because every index in the solver is.
  static constexpr std::size_t dim(int n) { return static_cast<std::size_t>(n); }

  // Starts a new problem of `rows` rows, `structs` structural variables, `levels` objectives. All
  // coefficients, costs and weights are zero, bounds [0, 0], every x_j starts at its lower bound.
  // The last solve's basis is kept for a warm start when the dimensions stay the same.
  void reset(int rows, int structs, int levels) {
    if (rows != m_ || structs != n_) {
      has_basis_ = false;
    }
    m_ = rows;
    n_ = structs;
    const int used = (structs + rows + 3) / 4 * 4;  // (see width_)
    width_ = used < kMaxCols ? used : kMaxCols;
    levels_ = levels;
    A_.setZero();
    b_.setZero();
    c_.setZero();
    w_.setZero();
    lo_.setZero();
    hi_.setZero();
    start_.setZero();
    beta_.setZero();
    T_.setZero();  // the pivot works on full fixed-width rows; unused columns stay 0
    for (int j = 0; j < kPricedVars; ++j) {  // (pricing runs over every lane; unused ones stay 0)
      up_[j] = 0;
      inside_[j] = 0;
    }
    has_start_ = false;
    costs_changed_ = true;
  }
  bool dimensionsValid() const {
    return m_ > 0 && m_ <= kMaxRows && n_ >= 0 && n_ <= kMaxStruct && levels_ > 0 &&
           levels_ <= kMaxLevels;
  }

  void setCoefficient(int row, int col, S v) { A_(row, col) = v; }
  void setRhs(int row, S v) { b_(row) = v; }
  void setBounds(int col, S lo, S hi) {
    lo_(col) = lo;
    hi_(col) = hi;
  }
  void setCost(int level, int col, S c) {
    c_(level, col) = c;
    costs_changed_ = true;
  }
  void setWeight(int level, int row, S w) {
    w_(level, row) = w;
    costs_changed_ = true;
  }
  // Start x_j at `v` (clamped into its bounds; default: the lower bound). Any start is feasible.
  void setStart(int col, S v) {
    start_(col) = v;
    has_start_ = true;
  }

  // Warm start (off by default): solve() then starts from the basis the previous solve ended on,
  // refactored for the current coefficients, its non-basic variables where they were (at the same
  // bound, or at the same value inside new bounds). Successive problems that differ a little (a
  // rate loop's demands, neighbouring cells of a table) then need few pivots. When that basis is
  // singular or infeasible for the new problem, or there is none, the solve starts cold (all-slack
  // basis, x at setStart). Either way the optimum is the same problem's.
  void setWarmStart(bool on) { warm_ = on; }
  void forgetBasis() { has_basis_ = false; }
  bool lastSolveWarm() const { return last_warm_; }

  Status solve(int max_iterations);

  // Structural variable j at the current iterate (clamped into its bounds against round-off).
  S x(int j) const {
    S v = basic_[j] ? beta_(row_[j]) : value_(j);
    return v < lo_(j) ? lo_(j) : (v > hi_(j) ? hi_(j) : v);
  }
  int iterations() const { return iterations_; }

 private:
  // Variables: structural j < n, then p_i (index n + i), then q_i (index n + m + i). The columns of
  // p_i and q_i are -e_i and +e_i, so in every basis their tableau columns are opposite; only q's
  // is stored (storage column n + i), and p's reduced cost is 2 w(i) minus q's.
  S lowerOf(int j) const { return lo_v_[j]; }  // (filled by initialize)
  S upperOf(int j) const { return hi_v_[j]; }
  S costOf(int l, int j) const {
    return j < n_ ? c_(l, j) : w_(l, j < n_ + m_ ? j - n_ : j - n_ - m_);
  }
  S tableau(int i, int j) const {
    if (j < n_) {
      return T_(i, j);
    }
    return j < n_ + m_ ? -T_(i, j) : T_(i, j - m_);
  }
  // Rate of change of the level when candidate j moves the way it can: up from its lower bound
  // (+dj), down from its upper bound (-dj), or, inside its bounds, against dj (-|dj|), i.e.
  // up_ dj - inside_ |dj|, with the multipliers kept per variable (0 for a non-candidate) so that
  // pricing is branch-free and vectorizes, as it is most of the solver's time.
  void setRate(int j);
  bool isCandidate(int j) const { return up_[j] != 0 || inside_[j] != 0; }
  void clearRate(int j) {
    up_[j] = 0;
    inside_[j] = 0;
  }
  // The entering variable: Dantzig's rule (the least rate below -tol, the lowest index among equal
  // ones) or Bland's (the lowest index with a rate below -tol); -1 when none improves the level.
  // Fixed-width array expressions, which Eigen vectorizes where the target has SIMD.
  int price(bool bland) const;
  // Reduced cost of variable j on the level being optimized.
  S reducedCost(int j) const { return rc_[j]; }

  // Row leaving the basis when the entering variable moves by s (its tableau column `col`, 0 past
  // the last row), or -1 when its own bound, `own` away, comes first (ties go to the bound). Among
  // rows that block at the same step the largest pivot wins, then the lowest row. Every row's limit
  // is computed without branches, then they are compared.
  int ratioTest(S s, const S* col, S own);
  void setBasic(int row, int j) {
    basis_[row] = j;
    row_[j] = row;
    basic_[j] = true;
    basic_lo_[row] = lowerOf(j);
    basic_hi_[row] = upperOf(j);
  }

  void initialize();
  // The previous solve's basis for the current coefficients (see setWarmStart); false (nothing
  // usable) when it is singular or a basic variable would leave its bounds.
  bool initializeFromBasis();

  // The warm start factors only its basis (see initializeFromBasis); the tableau is built from it
  // when a pivot is needed, and until then a level's reduced costs come from the basis' dual
  // solution.
  void buildTableau();
  void dualReducedCosts(int l);

  // Fixes the candidates whose reduced cost on the finished level is significant: they are no
  // longer candidates (their multipliers become 0) until the end of the solve. Fixed-width array
  // expressions (a candidate has |up_| + inside_ = 1, anything else 0).
  void fixSignificant();

  // The least value a level can take is reached when each of its cost variables sits at its best
  // bound (the lower one for a positive cost, the upper one for a negative cost, which a slack
  // never reaches): the level is then optimal without pricing. This is how a level usually ends:
  // its rows met exactly (elastic slacks at 0), or its scale at 1. Only non-basic variables count
  // (a basic one at its bound would be degenerate, and could drift off it along tiny pivots).
  bool atBestBounds(int l) const;
  // Holds those variables there from then on, so the level keeps its optimum exactly whatever the
  // later levels move (no reduced-cost fixing needed).
  void holdAtBestBounds(int l);

  // Moves to the next level with fresh reduced costs; false after the last one. A level on which no
  // basic variable has a cost has its raw costs as reduced costs; if none of those improves, it is
  // already optimal and is passed without pricing every column (typically a level whose rows are
  // already met, or whose scale is already at 1).
  bool nextLevel();

  // Reduced costs of level l from its costs and the current tableau.
  void refreshReducedCosts(int l);
  // rc -= f * (tableau row i), over every variable (p's tableau entries are minus q's).
  void subtractRow(S f, int i);

  // Pivot on row r, entering variable q whose tableau column is col.
  void pivot(int r, int q, const S* col);

  int m_{0};
  int n_{0};
  int width_{kMaxCols};  // stored tableau columns in use, rounded up to four (the pivot's width)
  int levels_{1};
  int iterations_{0};
  Eigen::Matrix<S, kMaxRows, kMaxStruct> A_;
  Eigen::Matrix<S, kMaxRows, 1> b_;
  Eigen::Matrix<S, kMaxLevels, kMaxStruct> c_;
  Eigen::Matrix<S, kMaxLevels, kMaxRows> w_;
  Eigen::Matrix<S, kMaxStruct, 1> lo_;
  Eigen::Matrix<S, kMaxStruct, 1> hi_;
  Eigen::Matrix<S, kMaxStruct, 1> start_;
  bool has_start_{false};
  bool warm_{false};
  bool has_basis_{false};  // basis_, state_ and value_ hold the end of a solve of these dimensions
  bool last_warm_{false};

  Eigen::Matrix<S, kMaxRows, kMaxCols, Eigen::RowMajor> T_;
  bool tableau_ready_{false};  // T_ holds the current basis' tableau
  // The warm start's factors: column c of lu_ is basic structural lu_col_[c], pivoted on row
  // lu_row_[c] (by row: U on and right of the pivots, L's multipliers on the rows pivoted later).
  S lu_[dim(kMaxRows)][dim(kMaxRows)]{};
  int lu_col_[dim(kMaxRows)]{};
  int lu_row_[dim(kMaxRows)]{};
  int nlu_{0};
  S slack_sign_[dim(kMaxRows)]{};  // +1 when a slack row's basic slack is q, -1 for p
  S rc_[dim(kPricedVars)]{};       // reduced costs on the level being optimized (0 past kMaxVars)
  S lo_v_[dim(kMaxVars)]{};        // bounds of every variable (elastic slacks: [0, inf))
  S hi_v_[dim(kMaxVars)]{};
  Eigen::Matrix<S, kMaxRows, 1> beta_;
  S basic_lo_[dim(kMaxRows)]{};  // bounds of the basic variables, by row
  S basic_hi_[dim(kMaxRows)]{};
  S limit_[dim(kMaxRows)]{};  // ratio test: the step at which each row's basic variable blocks
  Eigen::Matrix<S, kMaxVars, 1> value_;
  int basis_[dim(kMaxRows)]{};
  int row_[dim(kMaxVars)]{};  // row of each basic variable
  bool basic_[dim(kMaxVars)]{};
  S up_[dim(kPricedVars)]{};  // pricing multipliers by state (setRate), 0 unless a candidate
  S inside_[dim(kPricedVars)]{};
  // Per level, the variables with a non-zero cost (their costs: costOf), as small indices, with
  // kBestUpper set for a negative cost (the level's best is that variable's upper bound): the lists
  // are most of the solver's memory otherwise.
  static_assert(kMaxVars < 128, "variable indices must fit a byte with a flag");
  static constexpr int kBestUpper = 0x80;
  static constexpr int kVarMask = 0x7f;
  unsigned char cost_var_[dim(kMaxLevels)][dim(kMaxVars)]{};
  unsigned char ncost_[dim(kMaxLevels)]{};
  bool costs_changed_{true};  // cost_var_ must be rebuilt
  int level_{0};              // the level being optimized
  enum State : unsigned char { kAtLower, kAtUpper, kInterior };
  State state_[dim(kMaxVars)]{};
};

}  // namespace fullact
