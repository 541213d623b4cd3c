#include "fullact/control_allocation/ZeroTorqueThrust.hpp"

#include "LexicographicSimplexImpl.hpp"

namespace fullact {

Vec3 zeroTorqueThrust(const Effectiveness& eff, Effectiveness::RotorVector* u) {
  if (u != nullptr) {
    u->setZero();
  }
  if (!eff.valid()) {
    return Vec3::Zero();
  }
  const Effectiveness::Matrix& B = eff.matrix();
  const int n = eff.rotorCount();
  // Level 0: the torque rows hold (their L1 error); level 1: maximize the force along -z_B.
  LexicographicSimplex<float, 3, kMaxRotors, 2> lp;
  lp.reset(3, n, 2);
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < 3; ++r) {
      lp.setCoefficient(r, j, B(r, j));
    }
    lp.setBounds(j, eff.uMin()(j), eff.uMax()(j));
    lp.setCost(1, j, B(5, j));
  }
  for (int r = 0; r < 3; ++r) {
    lp.setWeight(0, r, 1.f);
  }
  if (lp.solve(100) != decltype(lp)::Status::Optimal) {
    return Vec3::Zero();
  }
  Eigen::Matrix<float, 6, 1> w = Eigen::Matrix<float, 6, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    w += B.col(j) * lp.x(j);
    if (u != nullptr) {
      (*u)(j) = lp.x(j);
    }
  }
  // The same residual allowance as the lateral table's LPs (a few pivots of float round-off).
  constexpr float kResidualTol = 2e-5f;
  if (w.head<3>().cwiseAbs().sum() > kResidualTol || !(-w(5) > 0.f)) {
    return Vec3::Zero();
  }
  return w.tail<3>();
}

}  // namespace fullact
