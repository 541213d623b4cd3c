#include "fullact/control_allocation/AttainableThrust.hpp"

#include "LexicographicSimplexImpl.hpp"

namespace fullact {

namespace {

using Lp = LexicographicSimplex<float, 5, kMaxRotors, 2>;

// The L1 residual (normalized) below which a level-0 optimum counts as meeting its equality rows:
// float round-off of a few pivots on O(1) coefficients is far below it.
constexpr float kResidualTol = 2e-5f;

// Level 0: the equality rows hold exactly (L1 error of the rows). Level 1: maximize (c, s, 0) . F.
// Rows: torque (3) = 0; the force component along (-s, c, 0) = 0; along -z_B = normal. `start`
// (optional): the commands to start from; receives the solution. Returns the level-1 optimum, or
// a negative value when the rows cannot hold.
float solveZeroTorque(Lp& lp, const Effectiveness& eff, float c, float s, float normal,
                      float* start) {
  const int n = eff.rotorCount();
  const Effectiveness::Matrix& B = eff.matrix();
  lp.reset(5, n, 2);
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < 3; ++r) {
      lp.setCoefficient(r, j, B(r, j));
    }
    lp.setCoefficient(3, j, -s * B(3, j) + c * B(4, j));
    lp.setCoefficient(4, j, -B(5, j));
    lp.setBounds(j, eff.uMin()(j), eff.uMax()(j));
    lp.setCost(1, j, -(c * B(3, j) + s * B(4, j)));
    if (start != nullptr) {
      lp.setStart(j, start[j]);
    }
  }
  lp.setRhs(4, normal);
  for (int r = 0; r < 5; ++r) {
    lp.setWeight(0, r, 1.f);
  }
  // 60 pivots: Bland's rule from the 30th on ends the rare degenerate cycles early (9 pivots on
  // average over the paper hexarotor's table, 35 at most; the rebuild's worst update is that).
  if (lp.solve(60) != Lp::Status::Optimal) {
    return -1.f;
  }
  Eigen::Matrix<float, 6, 1> w = Eigen::Matrix<float, 6, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    const float x = lp.x(j);
    w += B.col(j) * x;
    if (start != nullptr) {
      start[j] = x;
    }
  }
  const float residual =
      w.head<3>().cwiseAbs().sum() + std::fabs(-s * w(3) + c * w(4)) + std::fabs(-w(5) - normal);
  return residual < kResidualTol ? c * w(3) + s * w(4) : -1.f;
}

float gridDirection(int i) {
  return 2.f * kPi * static_cast<float>(i) / static_cast<float>(LateralThrustLimit::kDirections);
}
float gridNormal(int j) {
  return LateralThrustLimit::kNormalMax * static_cast<float>(j) /
         static_cast<float>(LateralThrustLimit::kNormalLevels - 1);
}

}  // namespace

float attainableLateralThrust(const Effectiveness& eff, float direction, float normal) {
  if (!eff.valid() || !isFinite(direction) || !isFinite(normal)) {
    return 0.f;
  }
  Lp lp;
  const float v =
      solveZeroTorque(lp, eff, std::cos(direction), std::sin(direction), normal, nullptr);
  return v > 0.f ? v : 0.f;
}

float attainableNormalThrust(const Effectiveness& eff) {
  if (!eff.valid()) {
    return 0.f;
  }
  const Effectiveness::Matrix& B = eff.matrix();
  const int n = eff.rotorCount();
  // Rows: torque = 0, lateral force = 0; maximize the force along -z_B.
  Lp lp;
  lp.reset(5, n, 2);
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < 5; ++r) {
      lp.setCoefficient(r, j, B(r, j));
    }
    lp.setBounds(j, eff.uMin()(j), eff.uMax()(j));
    lp.setCost(1, j, B(5, j));
  }
  for (int r = 0; r < 5; ++r) {
    lp.setWeight(0, r, 1.f);
  }
  if (lp.solve(200) != Lp::Status::Optimal) {
    return 0.f;
  }
  Eigen::Matrix<float, 6, 1> w = Eigen::Matrix<float, 6, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    w += B.col(j) * lp.x(j);
  }
  if (w.head<5>().cwiseAbs().sum() > kResidualTol || !(-w(5) > 0.f)) {
    return 0.f;
  }
  return -w(5);
}

bool LateralLimitBuilder::step(const Effectiveness& eff, LateralThrustLimit& out, int cells) {
  if (done()) {
    return true;
  }
  const bool lps = eff.valid() && eff.fullyActuated();
  lp_.setWarmStart(true);
  // Without full actuation there is no lateral thrust: every cell is 0, no LP, all at once.
  for (int k = 0; (k < cells || !lps) && !done(); ++k, ++next_) {
    const int i = next_ / LateralThrustLimit::kNormalLevels;
    const int j = next_ % LateralThrustLimit::kNormalLevels;
    float v = 0.f;
    if (lps) {
      if (j == 0) {  // a new direction starts from the lower bounds
        for (int r = 0; r < kMaxRotors; ++r) {
          start_[r] = r < eff.rotorCount() ? eff.uMin()(r) : 0.f;
        }
      }
      const float dir = gridDirection(i);
      v = solveZeroTorque(lp_, eff, std::cos(dir), std::sin(dir), gridNormal(j), start_);
    }
    (void)out.setEntry(i, j, v > 0.f ? v : 0.f);  // (indices in range, value finite and >= 0)
  }
  return done();
}

Result computeLateralThrustLimit(const Effectiveness& eff, LateralThrustLimit& out) {
  if (!eff.valid()) {
    return Result::failure("effectiveness has no valid geometry");
  }
  LateralLimitBuilder builder;
  builder.start();
  (void)builder.step(eff, out, LateralLimitBuilder::kCells);
  out.useTable();
  return Result::success();
}

}  // namespace fullact
