// Control effectiveness of a rotor airframe: the 6 x N matrix from rotor commands to body wrench.
//
// Rows as PX4's ActuatorEffectiveness: 0..2 torque (roll, pitch, yaw), 3..5 thrust (x, y, z), body
// FRD. Column i (physical): torque ct_i (p_i x a_i) - ct_i km_i a_i [N m], force ct_i a_i [N].
// Normalized (what the allocator and the controllers use, docs/allocation.md):
//   force rows  / F_max        with F_max the largest collective thrust along -z_B [N]
//   torque rows / (F_max * L)  with L the mean horizontal distance of the rotors from the z axis
//   [m]
// so a normalized thrust of 1 is full collective thrust and a normalized torque of 1 is full
// collective thrust acting on a lever of one arm length. Unused columns (i >= count) are zero.
#pragma once

#include "fullact/control_allocation/AirframeGeometry.hpp"

namespace fullact {

class Effectiveness {
 public:
  using Matrix = Eigen::Matrix<float, 6, kMaxRotors>;
  using PseudoInverse = Eigen::Matrix<float, kMaxRotors, 6>;
  using RotorVector = Eigen::Matrix<float, kMaxRotors, 1>;

  // Validates and computes everything; leaves the object unchanged on failure. An underactuated
  // geometry (rank < 6) is accepted: check fullyActuated(). No rotor failed.
  Result setGeometry(const AirframeGeometry& geometry);

  // Rotor failures (bit i: rotor i failed; bits past the rotor count are refused). A failed rotor's
  // column and command range become zero, so an allocation never uses it; the pseudo-inverse and
  // the rank are those of the remaining rotors. The units (F_max, L) stay the intact airframe's, so
  // a setpoint means the same force before and after a failure. 0 restores every rotor. While a
  // rotor is out, the others' lower limit is min(their CA_ROTORn_MIN, failed_min) (FA_FAIL_MIN:
  // zero torque may need a rotor stopped; reversible rotors keep -1).
  Result setFailedRotors(uint32_t mask, float failed_min = 1.f);
  uint32_t failedRotors() const { return failed_; }

  bool valid() const { return count_ > 0; }
  int rotorCount() const { return count_; }
  const AirframeGeometry& geometry() const { return geometry_; }

  const Matrix& matrix() const { return normalized_; }  // normalized units
  Matrix physicalMatrix() const;  // N m and N (computed from the geometry: not kept in RAM)
  const PseudoInverse& pseudoInverse() const { return pinv_; }  // Moore-Penrose, of matrix()

  // matrix() u and pseudoInverse() w over the configured rotors only (the other columns and rows
  // are 0; entries >= rotorCount() of the result are 0): half the products of the 12-rotor
  // maximum for a hexarotor, in the allocator's per-call path.
  using Wrench = Eigen::Matrix<float, 6, 1>;
  Wrench wrenchOf(const RotorVector& u) const;
  RotorVector pseudoInverseTimes(const Wrench& w) const;

  // Command bounds per rotor; unused rotors have [0, 0].
  const RotorVector& uMin() const { return u_min_; }
  const RotorVector& uMax() const { return u_max_; }

  float maxThrust() const { return f_max_; }           // F_max [N]
  float armLength() const { return arm_; }             // L [m]
  float torqueScale() const { return f_max_ * arm_; }  // N m per normalized torque unit

  int rank() const { return rank_; }
  bool fullyActuated() const { return rank_ == 6; }
  // Why the airframe is not fully actuated, or "" when it is. Controllers that need 6-D wrenches
  // fall back to the full-tilt (underactuated) attitude strategy and report this message.
  const char* actuationMessage() const;

 private:
  AirframeGeometry geometry_{};
  int count_{0};
  Matrix normalized_{Matrix::Zero()};
  PseudoInverse pinv_{PseudoInverse::Zero()};
  RotorVector u_min_{RotorVector::Zero()};
  RotorVector u_max_{RotorVector::Zero()};
  float f_max_{0.f};
  float arm_{1.f};
  int rank_{0};
  uint32_t failed_{0};
  float failed_min_{1.f};
};

}  // namespace fullact
