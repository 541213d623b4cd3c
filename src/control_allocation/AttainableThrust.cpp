#include "fullact/control_allocation/AttainableThrust.hpp"

#include "LexicographicSimplexImpl.hpp"

namespace fullact {

namespace {

using Lp = LexicographicSimplex<double, 6, kMaxRotors, 2>;

// Level 0: the equality rows hold exactly (L1 error of the rows). Level 1: maximize c . F over the
// commands. Returns the level-1 optimum, or NaN when the rows cannot hold.
// Rows: torque (3) = 0; the force component along `perp` = 0; along -z_B = normal.
double solveZeroTorque(const Effectiveness& eff, const Eigen::Vector3d& maximize,
                       const Eigen::Vector3d& perp, double normal) {
  const int n = eff.rotorCount();
  const Eigen::Matrix<double, 6, kMaxRotors> B = eff.matrix().cast<double>();
  Lp lp;
  lp.reset(5, n, 2);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d f = B.block<3, 1>(3, j);
    for (int r = 0; r < 3; ++r) {
      lp.setCoefficient(r, j, B(r, j));
    }
    lp.setCoefficient(3, j, perp.dot(f));
    lp.setCoefficient(4, j, -f.z());
    lp.setBounds(j, static_cast<double>(eff.uMin()(j)), static_cast<double>(eff.uMax()(j)));
    lp.setCost(1, j, -maximize.dot(f));
  }
  lp.setRhs(4, normal);
  for (int r = 0; r < 5; ++r) {
    lp.setWeight(0, r, 1.0);
  }
  if (lp.solve(500) != Lp::Status::Optimal) {
    return std::nan("");
  }
  double residual = 0.0;
  double objective = 0.0;
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    w += B.col(j) * lp.x(j);
  }
  residual =
      w.head<3>().cwiseAbs().sum() + std::fabs(perp.dot(w.tail<3>())) + std::fabs(-w(5) - normal);
  objective = maximize.dot(w.tail<3>());
  return residual < 1e-9 ? objective : std::nan("");
}

}  // namespace

float attainableLateralThrust(const Effectiveness& eff, float direction, float normal) {
  if (!eff.valid() || !isFinite(direction) || !isFinite(normal)) {
    return 0.f;
  }
  const double c = std::cos(static_cast<double>(direction));
  const double s = std::sin(static_cast<double>(direction));
  const double v = solveZeroTorque(eff, Eigen::Vector3d(c, s, 0.0), Eigen::Vector3d(-s, c, 0.0),
                                   static_cast<double>(normal));
  return (std::isfinite(v) && v > 0.0) ? static_cast<float>(v) : 0.f;
}

float attainableNormalThrust(const Effectiveness& eff) {
  if (!eff.valid()) {
    return 0.f;
  }
  const Eigen::Matrix<double, 6, kMaxRotors> B = eff.matrix().cast<double>();
  const int n = eff.rotorCount();
  // Rows: torque = 0, lateral force = 0; maximize the force along -z_B.
  Lp lp;
  lp.reset(5, n, 2);
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < 5; ++r) {
      lp.setCoefficient(r, j, B(r, j));
    }
    lp.setBounds(j, static_cast<double>(eff.uMin()(j)), static_cast<double>(eff.uMax()(j)));
    lp.setCost(1, j, B(5, j));
  }
  for (int r = 0; r < 5; ++r) {
    lp.setWeight(0, r, 1.0);
  }
  if (lp.solve(500) != Lp::Status::Optimal) {
    return 0.f;
  }
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    w += B.col(j) * lp.x(j);
  }
  if (w.head<5>().cwiseAbs().sum() > 1e-9 || !(-w(5) > 0.0)) {
    return 0.f;
  }
  return static_cast<float>(-w(5));
}

Result computeLateralThrustLimit(const Effectiveness& eff, LateralThrustLimit& out) {
  if (!eff.valid()) {
    return Result::failure("effectiveness has no valid geometry");
  }
  LateralThrustLimit::Table table{};
  if (eff.fullyActuated()) {
    for (size_t i = 0; i < table.size(); ++i) {
      const float dir = 2.f * kPi * static_cast<float>(i) / static_cast<float>(table.size());
      for (size_t j = 0; j < table[i].size(); ++j) {
        const float normal = LateralThrustLimit::kNormalMax * static_cast<float>(j) /
                             static_cast<float>(table[i].size() - 1);
        table[i][j] = attainableLateralThrust(eff, dir, normal);
      }
    }
  }
  return out.setTable(table);
}

}  // namespace fullact
