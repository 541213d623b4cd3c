// Description of the simulated vehicle: rigid body and rotors, in double precision (host code).
// Conventions as the flight library (docs/design.md, "Conventions"): body FRD, positions from the
// centre of mass.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fullact::sim {

// Double precision, named apart from the flight library's float Vec3 / Mat3 / Quat: the runner uses
// both in one file.
using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;

// PX4's CA_ROTOR_COUNT limit; commands arrive as std::array<double, 12>. The same as the flight
// library's fullact::kMaxRotors, which this model does not include: a static_assert ties the two
// where both are seen (boards/sitl/runner/SitlVehicle.hpp).
constexpr int kMaxRotors = 12;
constexpr double kGravity = 9.80665;  // m/s^2, the controller's value
constexpr double kPi = 3.14159265358979323846;

// One rotor. Thrust T = kf w|w| along `axis`, drag torque -km T axis: the same signs as the
// controller's effectiveness column ct (p x a) - ct km a (PX4 CA_ROTORn_KM, km > 0 for a rotor
// spinning counter-clockwise seen from above, whose reaction yaws the body clockwise = +z in FRD).
struct RotorDesc {
  Vec3d position{0.0, 0.0, 0.0};  // m, body FRD
  Vec3d axis{0.0, 0.0, -1.0};     // thrust direction, body FRD, unit length
  double kf{0.0};                 // N/(rad/s)^2
  double km{0.0};                 // m, drag torque per newton of thrust, sign = spin direction
  double w_max{0.0};              // rad/s at command 1
  double w_min{0.0};              // rad/s, idle speed for any nonzero command (0 for none)
  double tau_up{0.01};            // s, first-order time constant while speeding up
  double tau_down{0.01};          // s, while slowing down
  bool bidirectional{false};      // commands in [-1, 1], reverse thrust for negative ones

  // Steady thrust at command 1: the controller's CA_ROTORn_CT.
  double maxThrust() const { return kf * w_max * w_max; }
  // Smallest nonzero command that changes the thrust, (w_min / w_max)^2.
  double minCommand() const { return w_max > 0.0 ? (w_min / w_max) * (w_min / w_max) : 0.0; }
};

struct VehicleDesc {
  double mass{1.0};                    // kg
  Mat3d inertia{Mat3d::Identity()};    // kg m^2, body frame about the centre of mass
  double drag_linear{0.0};             // N/(m/s), force -k (v - v_wind)
  double drag_angular{0.0};            // N m/(rad/s), torque -k w
  Vec3d contact_point{0.0, 0.0, 0.0};  // m, body FRD: the point that touches walls (rod tip)
  std::vector<RotorDesc> rotors;
};

// Whether the description can be simulated; false with the first problem found in `why`.
[[nodiscard]] bool checkVehicle(const VehicleDesc& vehicle, std::string& why);

// The paper's hexarotor as the authors' MATLAB simulator models it: arms at 30 + 60 i deg, 0.4 m,
// sideward angle -30/+30 deg alternately (about the arm's inward direction: rotor 0's axis is
// (-0.25, 0.433, -0.866)), spin CW/CCW alternately, kf = 2.1621e-5, km = 0.05,
// w_max = 1104.27 rad/s, w_min = 15 % of it, motor time constant 0.01 s; rod tip at (0.6, 0, 0) m.
VehicleDesc paperHexarotor();

// Unit thrust axis of a rotor on an arm at `arm_angle` (from +x toward +y) whose axis is tilted by
// `tilt` about the arm direction, starting from straight up (0, 0, -1). Radians.
Vec3d tiltedArmAxis(double arm_angle, double tilt);

}  // namespace fullact::sim
