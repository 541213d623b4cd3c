// Shared set-ups for the SITL model tests.
#pragma once

#include <array>
#include <cmath>

#include "fullact_sim/Simulator.hpp"

namespace simtest {

using namespace fullact::sim;

// Environment without ground, wind or anything else: the body alone under gravity.
inline EnvironmentDesc emptySky() {
  EnvironmentDesc e;
  e.ground.enabled = false;
  return e;
}

inline Commands uniform(double u, int n) {
  Commands c{};
  for (int i = 0; i < n; ++i) {
    c[static_cast<size_t>(i)] = u;
  }
  return c;
}

// Collective command that hovers the vehicle when every rotor gets it: m g / sum(-CT_i a_z,i).
inline double hoverCommand(const VehicleDesc& v, double g = kGravity) {
  double fz = 0.0;
  for (const RotorDesc& r : v.rotors) {
    fz += -r.maxThrust() * r.axis.z();
  }
  return v.mass * g / fz;
}

// Puts the simulator in the air at `position` with every rotor spinning at the steady speed of u.
inline void startAt(Simulator& sim, const Vec3d& position, double u) {
  State s;
  s.position = position;
  sim.setState(s);
  std::array<double, kMaxRotors> w{};
  for (int i = 0; i < sim.rotorCount(); ++i) {
    w[static_cast<size_t>(i)] = sim.vehicle().rotors[static_cast<size_t>(i)].w_max * std::sqrt(u);
  }
  sim.setRotorSpeeds(w);
}

}  // namespace simtest
