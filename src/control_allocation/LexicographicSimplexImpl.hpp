// Member functions of LexicographicSimplex (declared in
// fullact/control_allocation/detail/LexicographicSimplex.hpp, where the method is described).
// Included by the translation units that solve LPs, which instantiate the sizes they use.
#pragma once

#include <cmath>
#include <limits>

#include "fullact/control_allocation/detail/LexicographicSimplex.hpp"

namespace fullact {

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
typename LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::Status
LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::solve(int max_iterations) {
  iterations_ = 0;
  if (!dimensionsValid()) {
    return Status::BadInput;
  }
  for (int j = 0; j < n_; ++j) {
    if (!(lo_(j) <= hi_(j)) || !std::isfinite(lo_(j)) || !std::isfinite(hi_(j))) {
      return Status::BadInput;
    }
  }
  if (costs_changed_) {
    for (int l = 0; l < levels_; ++l) {
      ncost_[l] = 0;
      for (int j = 0; j < n_ + 2 * m_; ++j) {
        const S c = costOf(l, j);
        if (c != 0) {
          cost_var_[l][ncost_[l]++] = static_cast<unsigned char>(j | (c < 0 ? kBestUpper : 0));
        }
      }
    }
    costs_changed_ = false;
  }
  last_warm_ = warm_ && has_basis_ && initializeFromBasis();
  if (!last_warm_) {
    initialize();
  }
  has_basis_ = true;

  S col[dim(kMaxRows)];
  // One level at a time (preemptive LP): price on level `level_` only; when nothing improves it,
  // every non-basic column whose reduced cost on it is significant is fixed where it is, since
  // moving it off its value can only make that level worse. The later levels then never weigh a
  // finished level's round-off against its tolerance, which in float could re-open that level
  // and cycle. Candidates for entering (non-basic, not fixed, not fixed by their bounds) are the
  // variables with non-zero pricing multipliers (setRate).
  // (Past the variables in use the multipliers stay 0: reset() clears them.)
  for (int j = 0; j < n_ + 2 * m_; ++j) {  // the non-basic variables that can move
    if (!basic_[j] && upperOf(j) - lowerOf(j) > 0) {
      setRate(j);
    } else {
      clearRate(j);
    }
  }
  bool fresh = true;  // the level's reduced costs were just computed, not updated
  bool moved = true;  // the iterate changed since the level was last checked for its best bounds
  // Level 0's reduced costs are computed only when it is not already at its best bounds (nextLevel
  // computes those of the levels after it).
  bool first_pending = true;
  while (true) {
    if (moved) {
      moved = false;
      if (atBestBounds(level_)) {
        holdAtBestBounds(level_);
        first_pending = false;
        if (!nextLevel()) {
          return Status::Optimal;
        }
        fresh = true;
        continue;
      }
    }
    if (first_pending) {
      refreshReducedCosts(level_);
      first_pending = false;
    }
    if (iterations_ >= max_iterations) {
      return Status::IterationLimit;
    }
    // Dantzig's rule; Bland's (lowest index) once half the budget is spent, which rules out cycling
    // on degenerate vertices.
    const bool bland = iterations_ * 2 > max_iterations;
    const int enter = price(bland);
    if (enter < 0) {
      // The updated reduced costs carry the round-off of every pivot since the start; before the
      // level is declared optimal (and columns are fixed on its account), price it once more with
      // reduced costs recomputed from the current tableau.
      if (!fresh) {
        refreshReducedCosts(level_);
        fresh = true;
        continue;
      }
      if (level_ + 1 < levels_) {  // (nothing after the last level to protect it from)
        fixSignificant();
      }
      if (!nextLevel()) {
        return Status::Optimal;
      }
      continue;
    }
    if (!tableau_ready_) {
      // The warm start's first pivot: the tableau is built now (most warm solves need none), and
      // the level priced again on its reduced costs.
      buildTableau();
      refreshReducedCosts(level_);
      continue;
    }
    fresh = false;
    moved = true;
    ++iterations_;

    // Ratio test: x_enter moves by s * delta; basic variable i moves by g_i * delta.
    const S s = state_[enter] == kAtUpper   ? S(-1)
                : state_[enter] == kAtLower ? S(1)
                                            : (reducedCost(enter) > 0 ? S(-1) : S(1));
    for (int i = 0; i < kMaxRows; ++i) {
      col[i] = i < m_ ? tableau(i, enter) : S(0);
    }
    // Distance to the entering variable's own bound (inf for slacks).
    const S own = s > 0 ? upperOf(enter) - value_(enter) : value_(enter) - lowerOf(enter);
    const int leave_row = ratioTest(s, col, own);
    const S best = leave_row < 0 ? own : limit_[leave_row];
    if (!std::isfinite(best)) {
      return Status::Unbounded;
    }
    for (int i = 0; i < m_; ++i) {
      beta_(i) += -s * col[i] * best;
    }
    const S entering_value = value_(enter) + s * best;
    if (leave_row < 0) {  // the entering variable reached its own bound, basis unchanged
      state_[enter] = s > 0 ? kAtUpper : kAtLower;
      setRate(enter);
      value_(enter) = s > 0 ? upperOf(enter) : lowerOf(enter);
      continue;
    }
    const int leave = basis_[leave_row];
    const S g_leave = -s * col[leave_row];
    basic_[leave] = false;
    state_[leave] = g_leave > 0 ? kAtUpper : kAtLower;
    value_(leave) = g_leave > 0 ? upperOf(leave) : lowerOf(leave);
    pivot(leave_row, enter, col);
    clearRate(enter);  // (no longer a candidate)
    if (upperOf(leave) - lowerOf(leave) > 0) {
      setRate(leave);
    }
    setBasic(leave_row, enter);
    beta_(leave_row) = entering_value;
  }
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::setRate(int j) {
  static constexpr S kUp[3] = {S(1), S(-1), S(0)};  // by State
  static constexpr S kInside[3] = {S(0), S(0), S(1)};
  up_[j] = kUp[state_[j]];
  inside_[j] = kInside[state_[j]];
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
int LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::price(bool bland) const {
  using Row = Eigen::Array<S, kPricedVars, 1>;
  const S tol = SimplexTolerances<S>::cost;
  const Eigen::Map<const Row> rc(rc_);
  Row rate = Eigen::Map<const Row>(up_) * rc - Eigen::Map<const Row>(inside_) * rc.abs();
  if (bland) {
    for (int j = 0; j < kPricedVars; ++j) {
      if (rate[j] < -tol) {
        return j;
      }
    }
    return -1;
  }
  const S least = rate.minCoeff();
  if (!(least < -tol)) {
    return -1;
  }
  for (int j = 0; j < kPricedVars; ++j) {
    if (rate[j] == least) {
      return j;
    }
  }
  return -1;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
int LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::ratioTest(S s, const S* col, S own) {
  const S inf = std::numeric_limits<S>::infinity();
  const S ptol = SimplexTolerances<S>::pivot;
  S mag[dim(kMaxRows)];
  for (int i = 0; i < kMaxRows; ++i) {
    const S g = -s * col[i];
    const S ag = std::fabs(g);
    const bool blocks = ag > ptol;
    // Step to the lower bound (g < 0) or to the upper one (g > 0; inf for slacks): of the two
    // quotients the one toward the bound being approached is the non-negative one, so their
    // maximum is the step (clamped at 0 against round-off) without a branch on the sign.
    const S gs = blocks ? g : S(1);
    const S to_lower = (beta_(i) - basic_lo_[i]) / -gs;
    const S to_upper = (basic_hi_[i] - beta_(i)) / gs;
    const S lim = to_lower > to_upper ? to_lower : to_upper;
    limit_[i] = blocks ? (lim < 0 ? S(0) : lim) : inf;
    mag[i] = blocks ? ag : S(0);
  }
  // Selections without data-dependent branches (mispredicted ones cost more than the arithmetic):
  // the least limit, then among the rows at it the largest pivot.
  S least = inf;
  for (int i = 0; i < m_; ++i) {
    least = limit_[i] < least ? limit_[i] : least;
  }
  if (!(least < own)) {
    return -1;
  }
  int leave_row = 0;
  S best_pivot = -1;
  for (int i = 0; i < m_; ++i) {
    const S key = limit_[i] == least ? mag[i] : S(-1);
    leave_row = key > best_pivot ? i : leave_row;
    best_pivot = key > best_pivot ? key : best_pivot;
  }
  return leave_row;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::initialize() {
  for (int j = 0; j < kMaxVars; ++j) {
    basic_[j] = false;
  }
  for (int j = 0; j < n_; ++j) {
    const S lo = lo_(j);
    const S hi = hi_(j);
    lo_v_[j] = lo;
    hi_v_[j] = hi;
    const S start = has_start_ ? start_(j) : lo;
    const S v = start < lo ? lo : (start > hi ? hi : start);
    value_(j) = v;
    state_[j] = v <= lo ? kAtLower : (v >= hi ? kAtUpper : kInterior);
  }
  for (int j = n_; j < n_ + 2 * m_; ++j) {  // elastic slacks: [0, inf), at 0
    lo_v_[j] = 0;
    hi_v_[j] = std::numeric_limits<S>::infinity();
    value_(j) = 0;
    state_[j] = kAtLower;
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
    setBasic(i, r >= 0 ? n_ + m_ + i : n_ + i);
    beta_(i) = sign * r;
  }
  tableau_ready_ = true;
  level_ = 0;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
bool LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::initializeFromBasis() {
  const int m = m_;
  const int n = n_;
  // The old basic structurals (in basis order), and the rows whose own slack p_k or q_k was basic.
  bool slack_row[dim(kMaxRows)] = {};  // (fixed size: a few stores, not a memset call)
  int nlu = 0;
  for (int i = 0; i < m; ++i) {
    const int j = basis_[i];
    if (j < n) {
      lu_col_[nlu++] = j;
    } else {
      slack_row[j < n + m ? j - n : j - n - m] = true;
    }
  }
  for (int i = 0; i < m; ++i) {  // (basic_ marks exactly the old basis)
    basic_[basis_[i]] = false;
  }
  for (int c = 0; c < nlu; ++c) {
    basic_[lu_col_[c]] = true;  // (setBasic below fills the rest)
  }
  // Non-basic structurals where they were: at the same bound, or inside at the same value; those
  // away from 0 move the rows. (The elastic slacks' bounds are the same as in the last solve, and a
  // non-basic slack is always at 0.)
  int moved[dim(kMaxStruct)];
  int nmoved = 0;
  for (int j = 0; j < n; ++j) {
    const S lo = lo_(j);
    const S hi = hi_(j);
    lo_v_[j] = lo;
    hi_v_[j] = hi;
    if (basic_[j]) {
      continue;
    }
    const State st = state_[j];
    const S prev = st == kAtLower ? lo : (st == kAtUpper ? hi : value_(j));
    const S v = prev < lo ? lo : (prev > hi ? hi : prev);
    value_(j) = v;
    state_[j] = v <= lo ? kAtLower : (v >= hi ? kAtUpper : kInterior);
    moved[nmoved] = j;
    nmoved += v != 0 ? 1 : 0;
  }
  // A pivot this small means an ill-conditioned basis for the new coefficients: its tableau would
  // carry more round-off than a cold start's, so it is not used.
  const S kWarmPivot = S(1e-2);
  const S tol = S(0.1) * SimplexTolerances<S>::pivot;
  S rhs[dim(kMaxRows)];
  S xb[dim(kMaxRows)];
  int free_rows[dim(kMaxRows)];  // rows not yet pivoted on, without a basic slack
  int nfree = 0;
  // Only the basis is factored (Gaussian elimination with row pivoting on the rows whose slack is
  // not basic), not the whole tableau: a call that needs no pivot never uses the tableau, and its
  // reduced costs come from the basis' dual solution. The pivot rows are those Gauss-Jordan on the
  // tableau would choose: each column on the free row where its entry is largest. lu_ is held by
  // row: lu_[i][c] is row i's entry in column c (basic structural lu_col_[c]).
  for (int i = 0; i < m; ++i) {
    S r = b_(i);
    for (int k = 0; k < nmoved; ++k) {
      r -= A_(i, moved[k]) * value_(moved[k]);
    }
    rhs[i] = r;
    S* const row = lu_[i];
    for (int c = 0; c < kMaxRows; ++c) {  // (0 past the basis: the elimination runs full rows)
      const S a = A_(i, lu_col_[c]);
      row[c] = c < nlu ? a : S(0);
    }
    free_rows[nfree] = i;
    nfree += slack_row[i] ? 0 : 1;
  }
  for (int c = 0; c < nlu; ++c) {
    int at = -1;
    S best = kWarmPivot;
    for (int k = 0; k < nfree; ++k) {
      const S a = std::fabs(lu_[free_rows[k]][c]);
      at = a > best ? k : at;
      best = a > best ? a : best;
    }
    if (at < 0) {
      return false;  // singular or ill-conditioned for these coefficients
    }
    const int r = free_rows[at];
    free_rows[at] = free_rows[--nfree];
    lu_row_[c] = r;
    const S* const prow = lu_[r];
    const S inv = S(1) / prow[c];
    // The pivot row right of the pivot, 0 elsewhere: the update runs over full fixed-width rows
    // (no loop bounds to test, vectorized on the host) and leaves the multipliers stored left of
    // column c as they are.
    S right[dim(kMaxRows)];
    for (int cc = 0; cc < kMaxRows; ++cc) {
      right[cc] = cc > c ? prow[cc] : S(0);
    }
    for (int k = 0; k < nfree; ++k) {
      S* const row = lu_[free_rows[k]];
      const S f = row[c] * inv;
      for (int cc = 0; cc < kMaxRows; ++cc) {
        row[cc] -= f * right[cc];
      }
      row[c] = f;  // (the multiplier: L below the diagonal in pivot order)
      rhs[free_rows[k]] -= f * rhs[r];
    }
  }
  // Back substitution: the basic structurals' values.
  for (int c = nlu - 1; c >= 0; --c) {
    const S* const row = lu_[lu_row_[c]];
    S v = rhs[lu_row_[c]];
    for (int k = c + 1; k < nlu; ++k) {
      v -= row[k] * xb[k];
    }
    xb[c] = v / row[c];
    // A basic structural out of its bounds: this basis is not feasible here. (The tolerance is
    // round-off only: x() clamps into the bounds, which would break the rows by as much.)
    const int j = lu_col_[c];
    if (xb[c] < lo_(j) - tol || xb[c] > hi_(j) + tol) {
      return false;
    }
  }
  nlu_ = nlu;
  for (int c = 0; c < nlu; ++c) {
    setBasic(lu_row_[c], lu_col_[c]);
    beta_(lu_row_[c]) = xb[c];
  }
  // A slack row keeps the slack of the sign that is feasible (as in initialize): its value is the
  // row's residual.
  for (int i = 0; i < m; ++i) {
    if (!slack_row[i]) {
      continue;
    }
    S r = rhs[i];
    for (int c = 0; c < nlu; ++c) {
      r -= A_(i, lu_col_[c]) * xb[c];
    }
    const S sign = r >= 0 ? S(1) : S(-1);
    slack_sign_[i] = sign;
    setBasic(i, sign > 0 ? n + m + i : n + i);
    beta_(i) = sign * r;
  }
  tableau_ready_ = false;
  level_ = 0;
  return true;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::buildTableau() {
  // [A | I], then Gauss-Jordan on the basic structurals' columns at the rows the factorization
  // chose; a slack row is negated when its basic slack is p (column -e_i).
  const int used = n_ + m_;  // (the stored columns past these are 0)
  for (int i = 0; i < m_; ++i) {
    for (int j = 0; j < n_; ++j) {
      T_(i, j) = A_(i, j);
    }
    for (int k = 0; k < m_; ++k) {
      T_(i, n_ + k) = k == i ? S(1) : S(0);
    }
  }
  for (int c = 0; c < nlu_; ++c) {
    const int r = lu_row_[c];
    const int j = lu_col_[c];
    const S inv = S(1) / T_(r, j);
    S* const trow = T_.data() + r * kMaxCols;
    for (int k = 0; k < used; ++k) {
      trow[k] *= inv;
    }
    for (int i = 0; i < m_; ++i) {
      const S f = T_(i, j);
      if (i == r || f == 0) {
        continue;
      }
      S* const ti = T_.data() + i * kMaxCols;
      for (int k = 0; k < used; ++k) {
        ti[k] -= f * trow[k];
      }
      T_(i, j) = 0;
    }
    T_(r, j) = 1;
  }
  for (int i = 0; i < m_; ++i) {
    if (basis_[i] >= n_ && basis_[i] < n_ + m_) {  // p_i basic
      S* const ti = T_.data() + i * kMaxCols;
      for (int k = 0; k < used; ++k) {
        ti[k] = -ti[k];
      }
    }
  }
  tableau_ready_ = true;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::dualReducedCosts(int l) {
  // y solves B^T y = c_B: a basic slack of row k (column sign e_k) gives y_k = sign w_k; the
  // structural columns give M^T y_F = c_S - A(slack rows, S)^T y_slack on the factored rows F,
  // solved with the factors (U^T forward, then L^T backward, in pivot order).
  const int m = m_;
  const int n = n_;
  const int nlu = nlu_;
  S y[dim(kMaxRows)];
  int ys[dim(kMaxRows)];  // rows with a basic slack that has a weight on this level
  int nys = 0;
  for (int i = 0; i < m; ++i) {
    const bool slack = basis_[i] >= n;
    y[i] = slack ? slack_sign_[i] * w_(l, i) : S(0);
    ys[nys] = i;
    nys += slack && y[i] != 0 ? 1 : 0;
  }
  S z[dim(kMaxRows)];
  for (int c = 0; c < nlu; ++c) {
    const int j = lu_col_[c];
    S g = c_(l, j);
    for (int k = 0; k < nys; ++k) {
      g -= A_(ys[k], j) * y[ys[k]];
    }
    for (int k = 0; k < c; ++k) {
      g -= lu_[lu_row_[k]][c] * z[k];
    }
    z[c] = g / lu_[lu_row_[c]][c];
  }
  for (int c = nlu - 1; c >= 0; --c) {
    S v = z[c];
    for (int k = c + 1; k < nlu; ++k) {
      v -= lu_[lu_row_[k]][c] * y[lu_row_[k]];
    }
    y[lu_row_[c]] = v;
  }
  for (int j = 0; j < n; ++j) {  // (only a candidate's is used: 0 for the others)
    S r = 0;
    if (isCandidate(j)) {
      r = c_(l, j);
      for (int i = 0; i < m; ++i) {
        r -= y[i] * A_(i, j);
      }
    }
    rc_[j] = r;
  }
  S* const rp = rc_ + n;
  S* const rq = rc_ + n + m;
  for (int i = 0; i < m; ++i) {
    const S w = w_(l, i);
    rp[i] = w + y[i];
    rq[i] = w - y[i];
  }
  for (int i = 0; i < m; ++i) {  // (a basic slack's reduced cost is 0)
    const int j = basis_[i];
    rc_[j] = j >= n ? S(0) : rc_[j];
  }
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::fixSignificant() {
  using Row = Eigen::Array<S, kPricedVars, 1>;
  const S tol = SimplexTolerances<S>::cost;
  Eigen::Map<Row> up(up_);
  Eigen::Map<Row> inside(inside_);
  const Row keep = (Eigen::Map<const Row>(rc_).abs() <= tol).template cast<S>();
  up *= keep;
  inside *= keep;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
bool LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::atBestBounds(int l) const {
  for (int k = 0; k < ncost_[l]; ++k) {
    const int e = cost_var_[l][k];
    const int j = e & kVarMask;
    const S target = (e & kBestUpper) != 0 ? upperOf(j) : lowerOf(j);
    if (basic_[j] || value_(j) != target) {
      return false;
    }
  }
  return true;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::holdAtBestBounds(int l) {
  for (int k = 0; k < ncost_[l]; ++k) {
    const int j = cost_var_[l][k] & kVarMask;
    clearRate(j);
  }
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
bool LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::nextLevel() {
  const S tol = SimplexTolerances<S>::cost;
  while (level_ + 1 < levels_) {
    ++level_;
    const int l = level_;
    if (atBestBounds(l)) {
      holdAtBestBounds(l);
      continue;
    }
    bool basic_cost = false;
    bool improving = false;
    for (int k = 0; k < ncost_[l]; ++k) {
      const int j = cost_var_[l][k] & kVarMask;
      if (basic_[j]) {
        basic_cost = true;
        break;
      }
      if (!isCandidate(j)) {  // (fixed, or fixed by its bounds)
        continue;
      }
      const S c = costOf(l, j);
      const S v = state_[j] == kAtUpper ? -c : (state_[j] == kAtLower ? c : -std::fabs(c));
      improving = improving || v < -tol;
    }
    if (basic_cost || improving) {
      refreshReducedCosts(l);
      return true;
    }
    for (int k = 0; k < ncost_[l]; ++k) {
      const int j = cost_var_[l][k] & kVarMask;
      if (std::fabs(costOf(l, j)) > tol) {
        clearRate(j);
      }
    }
  }
  return false;
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::refreshReducedCosts(int l) {
  for (int j = 0; j < n_; ++j) {
    rc_[j] = c_(l, j);
  }
  for (int i = 0; i < m_; ++i) {  // an elastic pair's weight, on p and on q
    rc_[n_ + i] = w_(l, i);
    rc_[n_ + m_ + i] = w_(l, i);
  }
  for (int j = n_ + 2 * m_; j < kPricedVars; ++j) {
    rc_[j] = S(0);
  }
  bool basic_cost = false;
  for (int i = 0; i < m_; ++i) {
    basic_cost = basic_cost || costOf(l, basis_[i]) != 0;
  }
  if (!basic_cost) {
    return;  // (the raw costs)
  }
  if (!tableau_ready_) {
    dualReducedCosts(l);
    return;
  }
  // Usually few basic variables carry a cost on a given level.
  for (int i = 0; i < m_; ++i) {
    const S cb = costOf(l, basis_[i]);
    if (cb != 0) {
      subtractRow(cb, i);
    }
  }
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::subtractRow(S f, int i) {
  // The products first, over the row's stored width into a local array (vectorized, and not
  // aliasing rc_), then the same sums as element by element.
  const S* const ti = T_.data() + i * kMaxCols;
  const int width = width_;
  S t[dim(kMaxCols)];
  for (int j = 0; j < width; ++j) {
    t[j] = f * ti[j];
  }
  for (int j = 0; j < n_; ++j) {
    rc_[j] -= t[j];
  }
  // p's and q's entries (p's tableau entries are minus q's).
  S* const rp = rc_ + n_;
  S* const rq = rc_ + n_ + m_;
  const S* const ts = t + n_;
  for (int k = 0; k < m_; ++k) {
    rp[k] += ts[k];
    rq[k] -= ts[k];
  }
}

template <typename S, int kMaxRows, int kMaxStruct, int kMaxLevels>
void LexicographicSimplex<S, kMaxRows, kMaxStruct, kMaxLevels>::pivot(int r, int q, const S* col) {
  // Rows over their stored width (the columns in use rounded up to four; the unused ones are 0 and
  // stay 0), which the compiler vectorizes, with the same per-element arithmetic.
  const int width = width_;
  const S inv = S(1) / col[r];
  S* const trow = T_.data() + r * kMaxCols;
  S tr[dim(kMaxCols)];  // (a copy: provably not aliasing the rows updated below)
  for (int j = 0; j < width; ++j) {
    trow[j] *= inv;
    tr[j] = trow[j];
  }
  for (int i = 0; i < m_; ++i) {
    const S f = col[i];
    if (i == r || f == 0) {
      continue;
    }
    S* const ti = T_.data() + i * kMaxCols;
    for (int j = 0; j < width; ++j) {
      ti[j] -= f * tr[j];
    }
  }
  // Only the level being optimized is kept up to date: finished levels are no longer priced, and
  // a later level's reduced costs are computed afresh when its turn comes.
  const S f = rc_[q];
  if (f != 0) {
    subtractRow(f, r);
  }
  // Exact unit column (and zero reduced cost) for the entering variable; an elastic pair's
  // reduced costs always add up to twice its weight.
  const bool is_p = q >= n_ && q < n_ + m_;
  const int sc = q < n_ ? q : (is_p ? q : q - m_);
  const S unit = is_p ? S(-1) : S(1);
  for (int i = 0; i < m_; ++i) {
    T_(i, sc) = i == r ? unit : S(0);
  }
  rc_[q] = 0;
  if (q >= n_) {
    const int k = is_p ? q - n_ : q - n_ - m_;
    rc_[is_p ? n_ + m_ + k : n_ + k] = S(2) * w_(level_, k);
  }
}

}  // namespace fullact
