// A tiny ideal rigid body for closed-loop tests of the FlightController (not the SITL): rotor
// thrust is exactly CT * u (no motor lag), the wrench is the allocation's physical effectiveness
// times u, and a flat ground at z = 0 holds the vehicle (no bounce, no sliding). Double precision.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "fullact/flight_controller/FlightController.hpp"
#include "param_file.hpp"

namespace fullact::test {

// An airframe file of boards/airframes, read by the boards' .params loader (all or nothing).
inline bool loadAirframe(ParameterStore& p, const std::string& name) {
  return board::loadParamFile(p, std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/" + name).ok;
}

struct RigidBody {
  double mass{7.427};
  Eigen::Vector3d inertia{0.16729, 0.16729, 0.28793};
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d velocity{0, 0, 0};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d rates{0, 0, 0};
  Eigen::Vector3d wind_force{0, 0, 0};  // N, NED, constant disturbance

  void fromParameters(const ParameterStore& p) {
    float v = 0.f;
    if (p.getByName("SIH_MASS", &v)) mass = v;
    if (p.getByName("SIH_IXX", &v)) inertia.x() = v;
    if (p.getByName("SIH_IYY", &v)) inertia.y() = v;
    if (p.getByName("SIH_IZZ", &v)) inertia.z() = v;
  }

  VehicleState state() const {
    VehicleState s;
    s.position = position.cast<float>();
    s.velocity = velocity.cast<float>();
    s.attitude = attitude.cast<float>();
    s.body_rates = rates.cast<float>();
    return s;
  }

  void step(const Effectiveness& eff, const FlightControllerOutput& out, double dt) {
    Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < out.count; ++i) {
      wrench += eff.physicalMatrix().col(i).cast<double>() *
                static_cast<double>(out.u[static_cast<size_t>(i)]);
    }
    const Eigen::Vector3d torque = wrench.head<3>();
    const Eigen::Vector3d force_body = wrench.tail<3>();
    Eigen::Vector3d acc = attitude * force_body / mass + wind_force / mass +
                          Eigen::Vector3d(0, 0, static_cast<double>(kGravity));
    const bool on_ground = position.z() >= 0.0 && acc.z() >= 0.0;
    if (on_ground) {
      position.z() = 0.0;
      velocity.setZero();
      rates.setZero();
      return;
    }
    const Eigen::Vector3d w_dot =
        (torque - rates.cross(inertia.cwiseProduct(rates))).cwiseQuotient(inertia);
    rates += w_dot * dt;
    velocity += acc * dt;
    position += velocity * dt;
    const double angle = rates.norm() * dt;
    if (angle > 1e-12) {
      attitude = (attitude * Eigen::Quaterniond(Eigen::AngleAxisd(angle, rates.normalized())))
                     .normalized();
    }
    if (position.z() > 0.0) {
      position.z() = 0.0;
      velocity.z() = 0.0;
    }
  }
};

}  // namespace fullact::test
