#include "fullact_sim/Vehicle.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace fullact::sim {

namespace {
bool finite(double v) { return std::isfinite(v); }
bool finite(const Vec3d& v) { return v.allFinite(); }
std::string rotorName(size_t i) { return "rotor " + std::to_string(i) + ": "; }
}  // namespace

bool checkVehicle(const VehicleDesc& v, std::string& why) {
  if (!finite(v.mass) || v.mass <= 0.0) {
    why = "mass must be positive and finite";
    return false;
  }
  if (!v.inertia.allFinite()) {
    why = "inertia must be finite";
    return false;
  }
  if ((v.inertia - v.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * v.inertia.norm()) {
    why = "inertia must be symmetric";
    return false;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3d> eig(v.inertia, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() <= 0.0) {
    why = "inertia must be positive definite";
    return false;
  }
  const Vec3d l = eig.eigenvalues();
  // A physical body's principal moments obey the triangle inequality (each <= sum of the others).
  if (l(0) + l(1) < l(2) * (1.0 - 1e-9) || l(0) + l(2) < l(1) * (1.0 - 1e-9) ||
      l(1) + l(2) < l(0) * (1.0 - 1e-9)) {
    why = "inertia violates the triangle inequality (no physical body has it)";
    return false;
  }
  if (!finite(v.drag_linear) || v.drag_linear < 0.0) {
    why = "drag_linear must be >= 0";
    return false;
  }
  if (!finite(v.drag_angular) || v.drag_angular < 0.0) {
    why = "drag_angular must be >= 0";
    return false;
  }
  if (!finite(v.contact_point)) {
    why = "contact_point must be finite";
    return false;
  }
  if (v.rotors.empty() || v.rotors.size() > static_cast<size_t>(kMaxRotors)) {
    why = "rotor count must be 1.." + std::to_string(kMaxRotors);
    return false;
  }
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const RotorDesc& r = v.rotors[i];
    if (!finite(r.position)) {
      why = rotorName(i) + "position must be finite";
      return false;
    }
    if (!finite(r.axis) || std::fabs(r.axis.norm() - 1.0) > 1e-6) {
      why = rotorName(i) + "axis must be a unit vector";
      return false;
    }
    if (!finite(r.kf) || r.kf <= 0.0) {
      why = rotorName(i) + "kf must be positive";
      return false;
    }
    if (!finite(r.km)) {
      why = rotorName(i) + "km must be finite";
      return false;
    }
    if (!finite(r.w_max) || r.w_max <= 0.0) {
      why = rotorName(i) + "w_max must be positive";
      return false;
    }
    if (!finite(r.w_min) || r.w_min < 0.0 || r.w_min > r.w_max) {
      why = rotorName(i) + "w_min must lie in [0, w_max]";
      return false;
    }
    if (!finite(r.tau_up) || r.tau_up <= 0.0 || !finite(r.tau_down) || r.tau_down <= 0.0) {
      why = rotorName(i) + "motor time constants must be positive";
      return false;
    }
  }
  return true;
}

Vec3d tiltedArmAxis(double arm_angle, double tilt) {
  // Rodrigues' rotation of (0, 0, -1) about the horizontal arm direction k: the k (k . v) term
  // vanishes, leaving v cos + (k x v) sin with k x v = (-sin arm, cos arm, 0).
  return Vec3d(-std::sin(arm_angle) * std::sin(tilt), std::cos(arm_angle) * std::sin(tilt),
               -std::cos(tilt));
}

VehicleDesc paperHexarotor() {
  VehicleDesc v;
  v.mass = 7.427;
  v.inertia = Vec3d(0.16729, 0.16729, 0.28793).asDiagonal();
  v.drag_linear = 0.5;
  v.drag_angular = 0.025;
  v.contact_point = Vec3d(0.6, 0.0, 0.0);
  constexpr double kf = 2.1621e-5;
  constexpr double w_max = 1104.27;
  for (int i = 0; i < 6; ++i) {
    const double arm = (30.0 + 60.0 * i) * kPi / 180.0;
    const double sign = (i % 2 == 0) ? -1.0 : 1.0;  // sideward -30, +30, ...; spin CW, CCW, ...
    RotorDesc r;
    r.position = 0.4 * Vec3d(std::cos(arm), std::sin(arm), 0.0);
    // The authors' MATLAB model turns the axis by the sideward angle about the arm's inward
    // direction, i.e. by minus that angle about the outward one (docs/allocation.md).
    r.axis = tiltedArmAxis(arm, -sign * 30.0 * kPi / 180.0);
    r.kf = kf;
    r.km = sign * 0.05;
    r.w_max = w_max;
    r.w_min = 0.15 * w_max;
    r.tau_up = 0.01;
    r.tau_down = 0.01;
    v.rotors.push_back(r);
  }
  return v;
}

}  // namespace fullact::sim
