// A dense textbook simplex, the tests' oracle for linear programs: minimize c.x subject to
// T x = rhs, x >= 0, with Bland's rule throughout and the reduced costs recomputed from the tableau
// at every step. It starts from a feasible basis given row by row (each row names its basic column,
// e.g. its own slack, and is divided by that column's coefficient), and rows may be appended after
// a solve, expressed in the current basis (how an earlier objective is held at its optimum while
// the next one is minimized). Independent of the library's bounded-variable lexicographic simplex:
// bounds are explicit rows, every objective is a separate solve, and nothing is fixed by reduced
// costs.
//
// Right-hand sides within kZero of 0 are set to 0 after each pivot, so that degenerate steps tie
// exactly and Bland's rule keeps its guarantee against cycling (round-off alone made it cycle on
// degenerate problems). Failures (an appended row infeasible in the current basis, an unbounded
// objective, no convergence) throw std::runtime_error: test code only.
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

namespace fullact::test {

template <typename Real>
struct DenseSimplexTolerances;
template <>
struct DenseSimplexTolerances<double> {
  static constexpr double cost = 1e-10;       // entering: reduced cost below -cost
  static constexpr double pivot = 1e-12;      // least usable pivot
  static constexpr double zero = 1e-14;       // a right-hand side this small is 0
  static constexpr double infeasible = 1e-9;  // an appended row may start this far below 0
};
template <>
struct DenseSimplexTolerances<long double> {
  static constexpr long double cost = 1e-15L;
  static constexpr long double pivot = 1e-12L;
  static constexpr long double zero = 1e-17L;
  static constexpr long double infeasible = 1e-12L;
};

template <typename Real>
class DenseSimplex {
 public:
  using Tol = DenseSimplexTolerances<Real>;

  explicit DenseSimplex(int cols) : n_(cols) {}

  void addRow(const std::vector<Real>& a, Real rhs, int basic_col) {
    std::vector<Real> row(a);
    row.push_back(rhs);
    for (size_t i = 0; i < T_.size(); ++i) {  // expressed in the current basis
      const Real f = row[static_cast<size_t>(basis_[i])];
      if (f != 0) {
        for (int j = 0; j <= n_; ++j) {
          row[static_cast<size_t>(j)] -= f * T_[i][static_cast<size_t>(j)];
        }
      }
    }
    const Real piv = row[static_cast<size_t>(basic_col)];
    for (Real& v : row) {
      v /= piv;
    }
    if (row[static_cast<size_t>(n_)] < -Tol::infeasible) {
      throw std::runtime_error("appended row is infeasible");
    }
    T_.push_back(row);
    basis_.push_back(basic_col);
  }

  // The least value of c.x; the basis stays at the optimum.
  Real minimize(const std::vector<Real>& c) {
    const size_t m = T_.size();
    for (int iter = 0; iter < 100000; ++iter) {
      int enter = -1;
      for (int j = 0; j < n_ && enter < 0; ++j) {
        Real rc = c[static_cast<size_t>(j)];
        for (size_t i = 0; i < m; ++i) {
          rc -= c[static_cast<size_t>(basis_[i])] * T_[i][static_cast<size_t>(j)];
        }
        if (rc < -Tol::cost) {
          enter = j;
        }
      }
      if (enter < 0) {
        Real f = 0;
        for (size_t i = 0; i < m; ++i) {
          f += c[static_cast<size_t>(basis_[i])] * T_[i][static_cast<size_t>(n_)];
        }
        return f;
      }
      int leave = -1;
      Real best = 0;
      for (size_t i = 0; i < m; ++i) {
        const Real a = T_[i][static_cast<size_t>(enter)];
        if (a > Tol::pivot) {
          const Real r = T_[i][static_cast<size_t>(n_)] / a;
          if (leave < 0 || r < best ||
              (r == best && basis_[i] < basis_[static_cast<size_t>(leave)])) {
            leave = static_cast<int>(i);
            best = r;
          }
        }
      }
      if (leave < 0) {
        throw std::runtime_error("unbounded");
      }
      pivot(static_cast<size_t>(leave), enter);
    }
    throw std::runtime_error("no convergence");
  }

  // Value of column j at the current basic solution.
  Real value(int j) const {
    for (size_t i = 0; i < T_.size(); ++i) {
      if (basis_[i] == j) {
        return T_[i][static_cast<size_t>(n_)];
      }
    }
    return 0;
  }

 private:
  void pivot(size_t leave, int enter) {
    auto& pr = T_[leave];
    const Real piv = pr[static_cast<size_t>(enter)];
    for (Real& v : pr) {
      v /= piv;
    }
    for (size_t i = 0; i < T_.size(); ++i) {
      if (i == leave) {
        continue;
      }
      const Real f = T_[i][static_cast<size_t>(enter)];
      if (f != 0) {
        for (int j = 0; j <= n_; ++j) {
          T_[i][static_cast<size_t>(j)] -= f * pr[static_cast<size_t>(j)];
        }
      }
      Real& rhs = T_[i][static_cast<size_t>(n_)];
      if (std::fabs(rhs) < Tol::zero) {
        rhs = 0;
      }
    }
    basis_[leave] = enter;
  }

  int n_;
  std::vector<std::vector<Real>> T_;
  std::vector<int> basis_;
};

}  // namespace fullact::test
