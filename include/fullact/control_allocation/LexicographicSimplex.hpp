// Small fixed-size linear program solver: bounded-variable primal simplex with several objectives
// optimized in strict priority order (preemptive / lexicographic LP).
//
//   Row i:   sum_j A(i,j) x_j  -  p_i  +  q_i  =  b_i            (p_i, q_i >= 0: elastic slacks)
//   Bounds:  lo_j <= x_j <= hi_j                                  (finite, for the structural x)
//   Minimize, level 0 first, then level 1 among the level-0 optima, ...:
//            f_l = sum_j c_l(j) x_j + sum_i w_l(i) (p_i + q_i)
//
// The elastic slacks make the all-slack basis feasible for any x at its bounds, so no phase 1 is
// needed: a hard equality is a row whose slacks carry weight at level 0 (infeasible if f_0 > 0 at the
// optimum). A structural variable may start anywhere inside its bounds (a warm start near the
// answer); such a non-basic variable may then move either way until it reaches a bound or enters.
// The prioritised allocation alternates two kinds of level: weights w = 1 on a priority level's rows
// (its L1 error), then a cost -1 on that level's scale variable (maximize it). Everything lives in fixed arrays (no heap); the number of
// pivots is capped, and the iterate stays primal feasible, so stopping early still returns bounded x.
#pragma once

#include <cmath>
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
  static constexpr int kMaxCols = kMaxStruct + kMaxRows;  // stored tableau columns
  enum class Status { Optimal, IterationLimit, Unbounded, BadInput };

  // Starts a new problem of `rows` rows, `structs` structural variables, `levels` objectives. All
  // coefficients, costs and weights are zero, bounds [0, 0], every x_j starts at its lower bound.
  void reset(int rows, int structs, int levels) {
    m_ = rows;
    n_ = structs;
    levels_ = levels;
    A_.setZero();
    b_.setZero();
    c_.setZero();
    w_.setZero();
    lo_.setZero();
    hi_.setZero();
    start_.setZero();
    has_start_ = false;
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
  void setCost(int level, int col, S c) { c_(level, col) = c; }
  void setWeight(int level, int row, S w) { w_(level, row) = w; }
  // Start x_j at `v` (clamped into its bounds; default: the lower bound). Any start is feasible.
  void setStart(int col, S v) {
    start_(col) = v;
    has_start_ = true;
  }

  Status solve(int max_iterations) {
    iterations_ = 0;
    if (!dimensionsValid()) {
      return Status::BadInput;
    }
    for (int j = 0; j < n_; ++j) {
      if (!(lo_(j) <= hi_(j)) || !std::isfinite(lo_(j)) || !std::isfinite(hi_(j))) {
        return Status::BadInput;
      }
    }
    initialize();
    const S inf = std::numeric_limits<S>::infinity();
    const S tol = SimplexTolerances<S>::cost;
    const S ptol = SimplexTolerances<S>::pivot;
    const int nvars = n_ + 2 * m_;
    S col[kMaxRows];
    while (iterations_ < max_iterations) {
      // Pricing: an improving column lowers the first level on which its reduced cost is not zero.
      // Dantzig's rule on the highest level that can improve; Bland's (lowest index) once half the
      // budget is spent, which rules out cycling on degenerate vertices.
      const bool bland = iterations_ * 2 > max_iterations;
      int enter = -1;
      int enter_level = levels_;
      S enter_value = 0;
      S enter_dir = 1;
      for (int j = 0; j < nvars; ++j) {
        if (basic_[j] || upperOf(j) - lowerOf(j) <= 0) {
          continue;
        }
        for (int l = 0; l < levels_ && l <= enter_level; ++l) {
          const S dj = reducedCost(l, j);
          // Interior variables move against the first significant reduced cost.
          const S s = state_[j] == kAtUpper ? S(-1)
                      : state_[j] == kAtLower ? S(1)
                                              : (dj > 0 ? S(-1) : S(1));
          const S v = s * dj;
          if (v > tol) {
            break;
          }
          if (v < -tol) {
            if (l < enter_level || (!bland && v < enter_value)) {
              enter = j;
              enter_level = l;
              enter_value = v;
              enter_dir = s;
            }
            break;
          }
        }
      }
      if (enter < 0) {
        return Status::Optimal;
      }
      ++iterations_;

      // Ratio test: x_enter moves by s * delta; basic variable i moves by g_i * delta.
      const S s = enter_dir;
      for (int i = 0; i < m_; ++i) {
        col[i] = tableau(i, enter);
      }
      // Distance to the entering variable's own bound (inf for slacks).
      S best = s > 0 ? upperOf(enter) - value_(enter) : value_(enter) - lowerOf(enter);
      int leave_row = -1;
      S best_pivot = 0;
      for (int i = 0; i < m_; ++i) {
        const S g = -s * col[i];
        const int bv = basis_[i];
        S lim = inf;
        if (g < -ptol) {
          lim = (beta_(i) - lowerOf(bv)) / (-g);
        } else if (g > ptol && std::isfinite(upperOf(bv))) {
          lim = (upperOf(bv) - beta_(i)) / g;
        } else {
          continue;
        }
        lim = lim < 0 ? S(0) : lim;
        const S ag = std::fabs(g);
        if (lim < best || (lim == best && leave_row >= 0 && ag > best_pivot)) {
          best = lim;
          leave_row = i;
          best_pivot = ag;
        }
      }
      if (!std::isfinite(best)) {
        return Status::Unbounded;
      }
      for (int i = 0; i < m_; ++i) {
        beta_(i) += -s * col[i] * best;
      }
      const S entering_value = value_(enter) + s * best;
      if (leave_row < 0) {  // the entering variable reached its own bound, basis unchanged
        state_[enter] = s > 0 ? kAtUpper : kAtLower;
        value_(enter) = s > 0 ? upperOf(enter) : lowerOf(enter);
        continue;
      }
      const int leave = basis_[leave_row];
      const S g_leave = -s * col[leave_row];
      basic_[leave] = false;
      state_[leave] = g_leave > 0 ? kAtUpper : kAtLower;
      value_(leave) = g_leave > 0 ? upperOf(leave) : lowerOf(leave);
      pivot(leave_row, enter, col);
      basic_[enter] = true;
      basis_[leave_row] = enter;
      beta_(leave_row) = entering_value;
    }
    return Status::IterationLimit;
  }

  // Structural variable j at the current iterate (clamped into its bounds against round-off).
  S x(int j) const {
    S v = basic_[j] ? beta_(rowOf(j)) : value_(j);
    return v < lo_(j) ? lo_(j) : (v > hi_(j) ? hi_(j) : v);
  }
  int iterations() const { return iterations_; }

 private:
  // Variables: structural j < n, then p_i (index n + i), then q_i (index n + m + i). The columns of
  // p_i and q_i are -e_i and +e_i, so in every basis their tableau columns are opposite; only q's is
  // stored (storage column n + i), and p's reduced cost is 2 w(i) minus q's.
  S lowerOf(int j) const { return j < n_ ? lo_(j) : S(0); }
  S upperOf(int j) const { return j < n_ ? hi_(j) : std::numeric_limits<S>::infinity(); }
  S costOf(int l, int j) const { return j < n_ ? c_(l, j) : w_(l, (j - n_) % m_); }
  S tableau(int i, int j) const {
    if (j < n_) {
      return T_(i, j);
    }
    return j < n_ + m_ ? -T_(i, j) : T_(i, j - m_);
  }
  S reducedCost(int l, int j) const {
    if (j < n_) {
      return D_(l, j);
    }
    if (j < n_ + m_) {
      return S(2) * w_(l, j - n_) - D_(l, j);
    }
    return D_(l, j - m_);
  }
  int rowOf(int j) const {
    for (int i = 0; i < m_; ++i) {
      if (basis_[i] == j) {
        return i;
      }
    }
    return 0;
  }

  void initialize() {
    const int nvars = n_ + 2 * m_;
    const int ncols = n_ + m_;
    for (int j = 0; j < nvars; ++j) {
      basic_[j] = false;
      S v = lowerOf(j);
      if (j < n_ && has_start_) {
        v = start_(j) < lo_(j) ? lo_(j) : (start_(j) > hi_(j) ? hi_(j) : start_(j));
      }
      value_(j) = v;
      state_[j] = v <= lowerOf(j) ? kAtLower : (v >= upperOf(j) ? kAtUpper : kInterior);
    }
    for (int i = 0; i < m_; ++i) {
      S r = b_(i);
      for (int j = 0; j < n_; ++j) {
        r -= A_(i, j) * value_(j);
      }
      // Basic slack: q_i (column +e_i) for a non-negative residual, p_i (column -e_i) otherwise;
      // the tableau row is the original row divided by that column's coefficient.
      const S sign = r >= 0 ? S(1) : S(-1);
      for (int j = 0; j < n_; ++j) {
        T_(i, j) = sign * A_(i, j);
      }
      for (int k = 0; k < m_; ++k) {
        T_(i, n_ + k) = k == i ? sign : S(0);
      }
      basis_[i] = r >= 0 ? n_ + m_ + i : n_ + i;
      basic_[basis_[i]] = true;
      beta_(i) = sign * r;
    }
    for (int l = 0; l < levels_; ++l) {
      for (int j = 0; j < ncols; ++j) {
        const int var = j < n_ ? j : j + m_;  // storage column -> variable (q for elastic)
        S d = costOf(l, var);
        for (int i = 0; i < m_; ++i) {
          d -= costOf(l, basis_[i]) * T_(i, j);
        }
        D_(l, j) = d;
      }
    }
  }

  // Pivot on row r, entering variable q whose tableau column is col.
  void pivot(int r, int q, const S* col) {
    const int ncols = n_ + m_;
    const S inv = S(1) / col[r];
    for (int j = 0; j < ncols; ++j) {
      T_(r, j) *= inv;
    }
    for (int i = 0; i < m_; ++i) {
      const S f = col[i];
      if (i == r || f == 0) {
        continue;
      }
      for (int j = 0; j < ncols; ++j) {
        T_(i, j) -= f * T_(r, j);
      }
    }
    S dq[kMaxLevels];
    for (int l = 0; l < levels_; ++l) {
      dq[l] = reducedCost(l, q);
    }
    for (int l = 0; l < levels_; ++l) {
      const S f = dq[l];
      if (f == 0) {
        continue;
      }
      for (int j = 0; j < ncols; ++j) {
        D_(l, j) -= f * T_(r, j);
      }
    }
    // Exact unit column (and zero reduced cost) for the entering variable.
    const int sc = q < n_ ? q : (q < n_ + m_ ? q : q - m_);
    const S unit = (q >= n_ && q < n_ + m_) ? S(-1) : S(1);
    for (int i = 0; i < m_; ++i) {
      T_(i, sc) = i == r ? unit : S(0);
    }
    for (int l = 0; l < levels_; ++l) {
      D_(l, sc) = (q >= n_ && q < n_ + m_) ? S(2) * w_(l, q - n_) : S(0);
    }
  }

  int m_{0};
  int n_{0};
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

  Eigen::Matrix<S, kMaxRows, kMaxCols, Eigen::RowMajor> T_;
  Eigen::Matrix<S, kMaxLevels, kMaxCols, Eigen::RowMajor> D_;
  Eigen::Matrix<S, kMaxRows, 1> beta_;
  Eigen::Matrix<S, kMaxVars, 1> value_;
  int basis_[kMaxRows]{};
  bool basic_[kMaxVars]{};
  enum State : unsigned char { kAtLower, kAtUpper, kInterior };
  State state_[kMaxVars]{};
};

}  // namespace fullact
