// 6-DoF multirotor plant for the SITL: rigid body with quaternion attitude integrated by RK4,
// rotors with first-order speed dynamics behind an ESC that linearises thrust, body drag in the
// wind, ground and wall contact, injected wrenches, rotor failures, sensor noise. Deterministic:
// the same description, seed and command sequence give bit-identical states.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fullact_sim/Environment.hpp"
#include "fullact_sim/Vehicle.hpp"

namespace fullact::sim {

using Quatd = Eigen::Quaterniond;
using Commands = std::array<double, kMaxRotors>;

// Rigid-body state: NED position and velocity of the centre of mass, attitude body -> NED
// (Hamilton), body rates FRD.
struct State {
  Vec3d position{0.0, 0.0, 0.0};
  Vec3d velocity{0.0, 0.0, 0.0};
  Quatd attitude{Quatd::Identity()};
  Vec3d rates{0.0, 0.0, 0.0};
};

// Breakdown of what acts on the body, evaluated at one instant.
struct Forces {
  Vec3d rotor_force{0.0, 0.0, 0.0};           // N, body: sum of rotor thrusts
  Vec3d rotor_torque{0.0, 0.0, 0.0};          // N m, body: thrust moments and drag torques
  Vec3d drag_force{0.0, 0.0, 0.0};            // N, NED
  Vec3d drag_torque{0.0, 0.0, 0.0};           // N m, body
  Vec3d contact_force{0.0, 0.0, 0.0};         // N, NED: walls
  Vec3d contact_torque{0.0, 0.0, 0.0};        // N m, body: walls
  Vec3d ground_force{0.0, 0.0, 0.0};          // N, NED: reaction holding a landed vehicle
  Vec3d external_force{0.0, 0.0, 0.0};        // N, NED: injected
  Vec3d external_torque{0.0, 0.0, 0.0};       // N m, body: injected
  Vec3d acceleration{0.0, 0.0, 0.0};          // m/s^2, NED, including gravity
  Vec3d angular_acceleration{0.0, 0.0, 0.0};  // rad/s^2, body
  Vec3d specific_force{0.0, 0.0, 0.0};        // m/s^2, body: what an accelerometer measures
  Vec3d wind{0.0, 0.0, 0.0};                  // m/s, NED air velocity at the vehicle
};

// The first crash of the flight (Ground's limits): when, and how the vehicle met the ground.
struct Impact {
  bool crashed{false};
  double time{0.0};            // s
  double vertical_speed{0.0};  // m/s, down positive, at that instant
  double tilt{0.0};            // rad, angle of the body's down axis from NED down
  double height{0.0};          // m, of the centre of mass above the ground
};

// Wall contact at one instant (the sum over walls; `wall` is the first wall touched, -1 for none).
struct ContactInfo {
  bool in_contact{false};
  int wall{-1};
  double penetration{0.0};              // m, deepest
  double normal_force{0.0};             // N, sum of normal force magnitudes
  Vec3d friction_force{0.0, 0.0, 0.0};  // N, NED
  Vec3d point{0.0, 0.0, 0.0};           // m, NED position of the contact point
};

class Simulator {
 public:
  // Not initialized: step() does nothing until init() succeeds.
  Simulator();

  // Takes the vehicle, the environment and the time step when checkSetup accepts them, and starts
  // at t = 0, at rest on the ground (or at the origin without ground), rotors stopped. Otherwise
  // false with the first problem in `why`, and the simulator is unchanged.
  [[nodiscard]] bool init(const VehicleDesc& vehicle, const EnvironmentDesc& environment, double dt,
                          std::string& why);
  bool initialized() const { return initialized_; }

  // Whether the combination can be simulated (checkVehicle, then the environment and the step; also
  // refuses walls too stiff or damped for the time step). false with the first problem in `why`.
  [[nodiscard]] static bool checkSetup(const VehicleDesc& vehicle,
                                       const EnvironmentDesc& environment, double dt,
                                       std::string& why);
  // The stiffest and the most damped wall the explicit integration keeps stable for `vehicle` (a
  // valid one) at the step `dt`: checkSetup refuses walls beyond them.
  static double maxWallStiffness(const VehicleDesc& vehicle, double dt);
  static double maxWallDamping(const VehicleDesc& vehicle, double dt);

  // Advances one time step with rotor commands u_i held: [0, 1] for normal rotors ([-1, 1]
  // bidirectional), values beyond are clamped, non-finite values and exact zero stop the rotor.
  // Entries past the rotor count are ignored. Does nothing before init().
  void step(const Commands& u);

  double time() const { return static_cast<double>(steps_) * dt_; }
  uint64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  const State& state() const { return state_; }
  const VehicleDesc& vehicle() const { return vehicle_; }
  const EnvironmentDesc& environment() const { return env_; }

  // Replaces the rigid-body state (the quaternion is normalised). Decides landed/airborne anew: a
  // state at or below the ground with no upward velocity is landed.
  void setState(const State& s);
  // Rotor speeds in rad/s (e.g. to start a test at hover); clamped to [-w_max, w_max].
  void setRotorSpeeds(const std::array<double, kMaxRotors>& w);
  // Extra wrench applied until changed (force NED at the centre of mass, torque body).
  void setExternalWrench(const Vec3d& force, const Vec3d& torque);

  int rotorCount() const { return static_cast<int>(vehicle_.rotors.size()); }
  double rotorSpeed(int i) const { return w_[static_cast<size_t>(i)]; }
  double rotorThrust(int i) const;  // N along the rotor axis, failures included
  double rotorEfficiency(int i) const { return eff_[static_cast<size_t>(i)]; }

  bool landed() const { return landed_; }
  double touchdownSpeed() const { return touchdown_speed_; }  // m/s, vertical, of the last landing
  // The first impact beyond Ground's crash limits, if any (the dynamics go on unchanged: what a
  // crash ends is the front end's decision).
  const Impact& impact() const { return impact_; }
  // Forces and contact at the start of the last step (zero before the first step).
  const Forces& forces() const { return forces_; }
  const ContactInfo& contact() const { return contact_; }
  // Forces and contact at the current state, time and rotor speeds, without stepping.
  Forces evaluate(ContactInfo* contact = nullptr) const;

  // The state the controller sees: the true state plus seeded Gaussian noise
  // (EnvironmentDesc::noise). Each call draws new noise from the noise stream.
  State measuredState();
  Vec3d windVelocity() const { return wind_.velocity(time()); }

 private:
  struct Deriv {
    Vec3d dp;
    Vec3d dv;
    Eigen::Vector4d dq;  // (w, x, y, z)
    Vec3d dw;
  };
  struct BodyWrench {
    Vec3d force{0.0, 0.0, 0.0};
    Vec3d torque{0.0, 0.0, 0.0};
  };
  // The external wrench of a step by axes: body parts turn with the attitude of each RK4 stage.
  struct ExternalWrench {
    Vec3d force_ned{0.0, 0.0, 0.0};
    Vec3d force_body{0.0, 0.0, 0.0};
    Vec3d torque_ned{0.0, 0.0, 0.0};
    Vec3d torque_body{0.0, 0.0, 0.0};
    bool rotated{false};  // some part must be turned (a body force or a NED torque)
  };

  // Builds from a setup checkSetup accepted (or the empty default one).
  Simulator(const VehicleDesc& vehicle, const EnvironmentDesc& environment, double dt);

  BodyWrench rotorWrench(const std::array<double, kMaxRotors>& w) const;
  Deriv derivative(const State& s, const BodyWrench& rotors, const Vec3d& wind,
                   const ExternalWrench& ext, Forces* forces, ContactInfo* contact) const;
  void wallContact(const State& s, const Eigen::Matrix3d& r, Vec3d* force, Vec3d* torque,
                   ContactInfo* contact) const;
  ExternalWrench externalWrench(double t) const;
  void checkImpact();
  void updateFailures(double t);
  bool onGround(const State& s) const;
  void land();

  bool initialized_{false};
  VehicleDesc vehicle_;
  EnvironmentDesc env_;
  double dt_;
  uint64_t steps_{0};
  State state_;
  std::array<double, kMaxRotors> w_{};
  std::array<double, kMaxRotors> eff_{};
  // Per rotor: eff kf (thrust per w |w|), then the body force and torque per N of thrust, the axis
  // a and the moment p x a - km a, packed for rotorWrench's loop.
  std::array<double, kMaxRotors> thrust_coeff_{};
  std::array<std::array<double, 6>, kMaxRotors> rotor_wrench_{};
  // rotorWrench(w_), kept from the step before (its last stage): valid until the speeds or an
  // efficiency change.
  BodyWrench wrench_now_;
  bool wrench_now_valid_{false};
  // exp(-dt/tau) and exp(-dt/(2 tau)) per rotor for tau_up and tau_down: exact motor response.
  std::array<double, kMaxRotors> decay_up_full_{};
  std::array<double, kMaxRotors> decay_up_half_{};
  std::array<double, kMaxRotors> decay_down_full_{};
  std::array<double, kMaxRotors> decay_down_half_{};
  Mat3d inertia_inv_{Mat3d::Identity()};
  double inv_mass_{1.0};
  double inv_meff_max_{1.0};  // largest 1/effective mass at the contact point (friction smoothing)
  Vec3d user_force_{0.0, 0.0, 0.0};
  Vec3d user_torque_{0.0, 0.0, 0.0};
  Wind wind_;
  GaussianRng noise_rng_;
  bool landed_{false};
  double touchdown_speed_{0.0};
  Impact impact_;
  Forces forces_;
  ContactInfo contact_;
};

}  // namespace fullact::sim
