// What the vehicle flies in: gravity, wind (steady + Dryden turbulence + discrete gusts), the
// ground, vertical walls, injected wrenches, rotor failures and the noise on the state the
// controller sees. Everything random comes from seeded generators, so a scenario and a seed fix the
// whole run.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "fullact_sim/Vehicle.hpp"

namespace fullact::sim {

// Normal deviates from std::mt19937_64 (whose output sequence the standard fixes) through our own
// Box-Muller transform, so the stream does not depend on the standard library's distributions.
class GaussianRng {
 public:
  explicit GaussianRng(uint64_t seed) : engine_(seed) {}
  double next();         // N(0, 1)
  double uniformOpen();  // U(0, 1), never 0 nor 1

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

// Derives independent stream seeds from one scenario seed (splitmix64 finaliser).
uint64_t deriveSeed(uint64_t seed, uint64_t stream);

// Dryden turbulence (MIL-F-8785C forms) as frozen turbulence carried past the vehicle at
// `airspeed`. Axes: u along the horizontal mean wind (north when there is none), v horizontal to
// its right, w down. Shaping filters: u  sigma_u sqrt(2 T_u) / (1 + T_u s),
//                          v,w sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2,  T = L / airspeed,
// driven by unit-intensity white noise. The continuous process is sampled exactly (no
// approximation of the filter), so each component's variance is sigma^2 at any time step.
struct DrydenTurbulence {
  Vec3d sigma{0.0, 0.0, 0.0};        // m/s, intensities (u, v, w); all zero = no turbulence
  Vec3d length{200.0, 200.0, 50.0};  // m, scale lengths L_u, L_v, L_w
  double airspeed{0.0};  // m/s carrying the turbulence; <= 0: |steady wind|, at least 1 m/s

  // MIL-F-8785C low-altitude model at height h [m] above ground with the wind speed w20 [m/s]
  // measured at 20 ft (6.1 m): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft),
  // sigma_w = 0.1 w20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4. h is clamped to
  // [3, 300] m, the range where the model is stated.
  static DrydenTurbulence lowAltitude(double height, double wind20);
};

// Discrete gust, 1-cosine pulse: v(t) = peak (1 - cos(2 pi (t - start) / duration)) / 2 for
// start <= t <= start + duration, else 0 (peak reached at mid-duration).
struct Gust {
  double start{0.0};          // s
  double duration{1.0};       // s
  Vec3d peak{0.0, 0.0, 0.0};  // m/s, NED
};

struct WindDesc {
  Vec3d steady{0.0, 0.0, 0.0};  // m/s, NED (wind velocity: air moving toward +x for x > 0)
  DrydenTurbulence turbulence;
  std::vector<Gust> gusts;
};

// Wind field at the vehicle. step() advances the turbulence by dt; velocity(t) adds the steady
// part, the turbulence held since the last step and the gusts evaluated at t.
class Wind {
 public:
  Wind(const WindDesc& desc, double dt, uint64_t seed);
  void step();
  Vec3d velocity(double t) const { return base_ + gusts(t); }
  Vec3d turbulence() const { return turbulence_; }  // NED
  Vec3d gusts(double t) const;
  static Vec3d gustVelocity(const Gust& gust, double t);

 private:
  void refreshBase();

  WindDesc desc_;
  GaussianRng rng_;
  Mat3d wind_to_ned_{Mat3d::Identity()};
  bool turbulent_{false};
  // u: first-order Gauss-Markov x' = a x + b n.
  double u_state_{0.0};
  double u_a_{0.0};
  double u_b_{0.0};
  // v and w: two-state filters x' = A x + L n (L lower Cholesky factor of the discrete noise).
  struct Filter2 {
    Eigen::Matrix2d a{Eigen::Matrix2d::Zero()};
    Eigen::Matrix2d l{Eigen::Matrix2d::Zero()};
    Eigen::RowVector2d c{Eigen::RowVector2d::Zero()};
    Eigen::Vector2d x{Eigen::Vector2d::Zero()};
  };
  Filter2 v_;
  Filter2 w_;
  Vec3d turbulence_{0.0, 0.0, 0.0};
  Vec3d base_{0.0, 0.0, 0.0};
};

// Vertical wall: the plane through `point` with horizontal unit `normal` pointing into the free
// side. Only the vehicle's contact point touches it: spring-damper normal force (never pulling) and
// Coulomb friction opposing the contact point's sliding velocity.
struct Wall {
  Vec3d point{0.0, 0.0, 0.0};    // m, NED
  Vec3d normal{-1.0, 0.0, 0.0};  // into the free side, horizontal
  double stiffness{5000.0};      // N/m
  double damping{50.0};          // N/(m/s)
  double friction{0.3};          // Coulomb coefficient mu
};

// Flat ground at z = height (NED, so the free side is z < height). The vehicle rests on it when the
// net force presses it down and lifts off when the force pulls it up (see docs/sitl_model.md).
// Impacts a multirotor does not survive are crashes (Simulator::impact()): a touchdown faster than
// `crash_speed`, or a tilt beyond `crash_tilt` with the centre of mass within `crash_clearance` of
// the ground (upside down, props first).
struct Ground {
  bool enabled{true};
  double height{0.0};       // m, NED z of the ground plane
  double crash_speed{3.0};  // m/s, vertical, at touchdown (a free fall from about 0.46 m)
  double crash_tilt{1.5707963267948966};  // rad, 90 deg
  double crash_clearance{0.3};            // m, about a propeller's reach below the arms
};

// The axes a vector is given in: NED, or the body's FRD axes (turning with the vehicle).
enum class Axes : uint8_t { Ned, Body };

// External wrench applied for start <= t < end: force at the centre of mass and torque, each in its
// axes (by default force in NED, torque in body).
struct WrenchInjection {
  double start{0.0};
  double end{0.0};
  Vec3d force{0.0, 0.0, 0.0};   // N
  Vec3d torque{0.0, 0.0, 0.0};  // N m
  Axes force_axes{Axes::Ned};
  Axes torque_axes{Axes::Body};
};

// From `time` on, rotor `rotor` produces `efficiency` times its thrust and drag torque (0 =
// stopped).
struct RotorFailure {
  int rotor{0};
  double time{0.0};
  double efficiency{0.0};
};

// Standard deviations of the Gaussian noise on the state the controller sees (per axis).
struct SensorNoise {
  double position{0.0};  // m
  double velocity{0.0};  // m/s
  double attitude{0.0};  // rad, small rotation applied in the body frame
  double rate{0.0};      // rad/s
};

struct EnvironmentDesc {
  double gravity{kGravity};  // m/s^2 along +z (down)
  WindDesc wind;
  Ground ground;
  std::vector<Wall> walls;
  std::vector<WrenchInjection> wrenches;
  std::vector<RotorFailure> failures;
  SensorNoise noise;
  uint64_t seed{1};
};

}  // namespace fullact::sim
