#include "fullact_sim/Simulator.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace fullact::sim {

namespace {

constexpr uint64_t kTurbulenceStream = 0;
constexpr uint64_t kNoiseStream = 1;
// Below this sliding speed Coulomb friction is smoothed into a steep viscous law (no stick state
// machine). The slope is also capped by the time step so the explicit integrator stays stable.
constexpr double kFrictionSlip = 1.0e-3;  // m/s

bool finite(double v) { return std::isfinite(v); }
bool finite(const Vec3d& v) { return v.allFinite(); }

// ESC: the commanded speed w_max sqrt(u) makes the steady thrust kf w^2 = CT u, the controller's
// linear model. Any nonzero command spins at least at w_min; zero or garbage stops the rotor.
double commandedSpeed(const RotorDesc& r, double u) {
  if (!std::isfinite(u) || u == 0.0) {
    return 0.0;
  }
  u = std::clamp(u, r.bidirectional ? -1.0 : 0.0, 1.0);
  if (u == 0.0) {
    return 0.0;
  }
  const double w = std::max(r.w_max * std::sqrt(std::fabs(u)), r.w_min);
  return u < 0.0 ? -w : w;
}

double yawOf(const Quatd& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// The rotation of q / |q| without the square root: the RK4 stages carry quaternions that are
// slightly off unit length, and R(q / |q|) = I + (2 / |q|^2) (w [v]x + [v]x^2) for q = (w, v).
Mat3d rotationOf(const Quatd& q) {
  const double s = 2.0 / q.squaredNorm();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  // Element by element: Eigen's comma initializer costs about twice the arithmetic here.
  Mat3d r;
  r(0, 0) = 1.0 - s * (y * y + z * z);
  r(0, 1) = s * (x * y - w * z);
  r(0, 2) = s * (x * z + w * y);
  r(1, 0) = s * (x * y + w * z);
  r(1, 1) = 1.0 - s * (x * x + z * z);
  r(1, 2) = s * (y * z - w * x);
  r(2, 0) = s * (x * z - w * y);
  r(2, 1) = s * (y * z + w * x);
  r(2, 2) = 1.0 - s * (x * x + y * y);
  return r;
}

State addScaled(const State& s, double h, const Vec3d& dp, const Vec3d& dv,
                const Eigen::Vector4d& dq, const Vec3d& dw) {
  State r;
  r.position = s.position + h * dp;
  r.velocity = s.velocity + h * dv;
  r.attitude = Quatd(s.attitude.w() + h * dq(0), s.attitude.x() + h * dq(1),
                     s.attitude.y() + h * dq(2), s.attitude.z() + h * dq(3));
  r.rates = s.rates + h * dw;
  return r;
}

}  // namespace

bool Simulator::checkSetup(const VehicleDesc& vehicle, const EnvironmentDesc& env, double dt,
                           std::string& why) {
  if (!checkVehicle(vehicle, why)) {
    return false;
  }
  if (!finite(dt) || dt <= 0.0 || dt > 0.02) {
    why = "time step must lie in (0, 0.02] s";
    return false;
  }
  if (!finite(env.gravity)) {
    why = "gravity must be finite";
    return false;
  }
  const DrydenTurbulence& t = env.wind.turbulence;
  if (!finite(env.wind.steady)) {
    why = "steady wind must be finite";
    return false;
  }
  if (!finite(t.sigma) || (t.sigma.array() < 0.0).any()) {
    why = "turbulence intensities must be finite and >= 0";
    return false;
  }
  if (!finite(t.length) || (t.length.array() <= 0.0).any()) {
    why = "turbulence scale lengths must be positive";
    return false;
  }
  if (!finite(t.airspeed)) {
    why = "turbulence airspeed must be finite";
    return false;
  }
  for (size_t i = 0; i < env.wind.gusts.size(); ++i) {
    const Gust& g = env.wind.gusts[i];
    if (!finite(g.start) || !finite(g.duration) || g.duration <= 0.0 || !finite(g.peak)) {
      why = "gust " + std::to_string(i) + ": start, duration > 0 and peak must be finite";
      return false;
    }
  }
  if (!finite(env.ground.height)) {
    why = "ground height must be finite";
    return false;
  }
  if (!(env.ground.crash_speed > 0.0) || !(env.ground.crash_tilt > 0.0) ||
      !(env.ground.crash_clearance >= 0.0) || !finite(env.ground.crash_clearance)) {
    why = "ground crash limits must be positive (speed, tilt) and finite (clearance)";
    return false;
  }
  const double k_max = maxWallStiffness(vehicle, dt);
  const double c_max = maxWallDamping(vehicle, dt);
  for (size_t i = 0; i < env.walls.size(); ++i) {
    const Wall& w = env.walls[i];
    const std::string name = "wall " + std::to_string(i) + ": ";
    if (!finite(w.point) || !finite(w.normal) || std::fabs(w.normal.norm() - 1.0) > 1e-6 ||
        std::fabs(w.normal.z()) > 1e-9) {
      why = name + "needs a finite point and a horizontal unit normal";
      return false;
    }
    if (!finite(w.stiffness) || w.stiffness < 0.0 || !finite(w.damping) || w.damping < 0.0 ||
        !finite(w.friction) || w.friction < 0.0) {
      why = name + "stiffness, damping and friction must be >= 0";
      return false;
    }
    if (w.stiffness > k_max || w.damping > c_max) {
      why = name + "too stiff or too damped for the time step (reduce k, c or dt)";
      return false;
    }
  }
  for (size_t i = 0; i < env.wrenches.size(); ++i) {
    const WrenchInjection& w = env.wrenches[i];
    if (!finite(w.start) || !finite(w.end) || w.end < w.start || !finite(w.force) ||
        !finite(w.torque)) {
      why = "wrench " + std::to_string(i) + ": needs finite values and end >= start";
      return false;
    }
  }
  for (size_t i = 0; i < env.failures.size(); ++i) {
    const RotorFailure& f = env.failures[i];
    if (f.rotor < 0 || f.rotor >= static_cast<int>(vehicle.rotors.size()) || !finite(f.time) ||
        !finite(f.efficiency) || f.efficiency < 0.0 || f.efficiency > 1.0) {
      why = "failure " + std::to_string(i) +
            ": needs an existing rotor, finite time, efficiency in [0, 1]";
      return false;
    }
  }
  const SensorNoise& n = env.noise;
  for (double s : {n.position, n.velocity, n.attitude, n.rate}) {
    if (!finite(s) || s < 0.0) {
      why = "sensor noise deviations must be finite and >= 0";
      return false;
    }
  }
  return true;
}

namespace {

// The largest 1 / effective mass at the contact point: the wall's spring and damper act on it.
double inverseContactMass(const VehicleDesc& vehicle) {
  const Eigen::SelfAdjointEigenSolver<Mat3d> eig(vehicle.inertia, Eigen::EigenvaluesOnly);
  return 1.0 / vehicle.mass + vehicle.contact_point.squaredNorm() / eig.eigenvalues().minCoeff();
}

}  // namespace

// Explicit integration of a spring-damper contact stays stable for sqrt(k / m) dt <= 1 and
// c dt / m <= 1.
double Simulator::maxWallStiffness(const VehicleDesc& vehicle, double dt) {
  return 1.0 / (inverseContactMass(vehicle) * dt * dt);
}

double Simulator::maxWallDamping(const VehicleDesc& vehicle, double dt) {
  return 1.0 / (inverseContactMass(vehicle) * dt);
}

Simulator::Simulator() : Simulator(VehicleDesc{}, EnvironmentDesc{}, 1.0e-3) {}

bool Simulator::init(const VehicleDesc& vehicle, const EnvironmentDesc& environment, double dt,
                     std::string& why) {
  if (!checkSetup(vehicle, environment, dt, why)) {
    return false;
  }
  *this = Simulator(vehicle, environment, dt);
  initialized_ = true;
  return true;
}

Simulator::Simulator(const VehicleDesc& vehicle, const EnvironmentDesc& environment, double dt)
    : vehicle_(vehicle),
      env_(environment),
      dt_(dt),
      wind_(environment.wind, dt, deriveSeed(environment.seed, kTurbulenceStream)),
      noise_rng_(deriveSeed(environment.seed, kNoiseStream)) {
  for (size_t i = 0; i < vehicle_.rotors.size(); ++i) {
    const RotorDesc& r = vehicle_.rotors[i];
    decay_up_full_[i] = std::exp(-dt_ / r.tau_up);
    decay_up_half_[i] = std::exp(-0.5 * dt_ / r.tau_up);
    decay_down_full_[i] = std::exp(-dt_ / r.tau_down);
    decay_down_half_[i] = std::exp(-0.5 * dt_ / r.tau_down);
    eff_[i] = 1.0;
    thrust_coeff_[i] = eff_[i] * r.kf;
    const Vec3d moment = r.position.cross(r.axis) - r.km * r.axis;
    rotor_wrench_[i] = {r.axis.x(), r.axis.y(), r.axis.z(), moment.x(), moment.y(), moment.z()};
  }
  inertia_inv_ = vehicle_.inertia.inverse();
  inv_mass_ = 1.0 / vehicle_.mass;
  inv_meff_max_ = inverseContactMass(vehicle_);
  State s;
  if (env_.ground.enabled) {
    s.position.z() = env_.ground.height;
  }
  setState(s);
}

bool Simulator::onGround(const State& s) const {
  return env_.ground.enabled && s.position.z() >= env_.ground.height;
}

void Simulator::setState(const State& s) {
  state_ = s;
  state_.attitude.normalize();
  landed_ = onGround(state_) && state_.velocity.z() >= 0.0;
  if (landed_) {
    state_.position.z() = env_.ground.height;
    state_.velocity.setZero();
    state_.rates.setZero();
  }
}

void Simulator::setRotorSpeeds(const std::array<double, kMaxRotors>& w) {
  for (size_t i = 0; i < vehicle_.rotors.size(); ++i) {
    const double lim = vehicle_.rotors[i].w_max;
    w_[i] = std::isfinite(w[i]) ? std::clamp(w[i], -lim, lim) : 0.0;
  }
  wrench_now_valid_ = false;
}

void Simulator::setExternalWrench(const Vec3d& force, const Vec3d& torque) {
  user_force_ = finite(force) ? force : Vec3d::Zero();
  user_torque_ = finite(torque) ? torque : Vec3d::Zero();
}

double Simulator::rotorThrust(int i) const {
  const size_t k = static_cast<size_t>(i);
  return eff_[k] * vehicle_.rotors[k].kf * w_[k] * std::fabs(w_[k]);
}

void Simulator::updateFailures(double t) {
  for (const RotorFailure& f : env_.failures) {
    const auto i = static_cast<size_t>(f.rotor);
    if (t >= f.time && eff_[i] != f.efficiency) {
      eff_[i] = f.efficiency;
      thrust_coeff_[i] = eff_[i] * vehicle_.rotors[i].kf;
      wrench_now_valid_ = false;
    }
  }
}

Simulator::ExternalWrench Simulator::externalWrench(double t) const {
  ExternalWrench e;
  e.force_ned = user_force_;
  e.torque_body = user_torque_;
  for (const WrenchInjection& w : env_.wrenches) {
    if (t >= w.start && t < w.end) {
      (w.force_axes == Axes::Body ? e.force_body : e.force_ned) += w.force;
      (w.torque_axes == Axes::Body ? e.torque_body : e.torque_ned) += w.torque;
      e.rotated = e.rotated || w.force_axes == Axes::Body || w.torque_axes == Axes::Ned;
    }
  }
  return e;
}

Simulator::BodyWrench Simulator::rotorWrench(const std::array<double, kMaxRotors>& w) const {
  std::array<double, 6> sum{};
  for (size_t i = 0; i < vehicle_.rotors.size(); ++i) {
    const double thrust = thrust_coeff_[i] * w[i] * std::fabs(w[i]);
    for (size_t k = 0; k < 6; ++k) {
      sum[k] += thrust * rotor_wrench_[i][k];
    }
  }
  BodyWrench out;
  out.force = Vec3d(sum[0], sum[1], sum[2]);
  out.torque = Vec3d(sum[3], sum[4], sum[5]);
  return out;
}

void Simulator::wallContact(const State& s, const Mat3d& rot, Vec3d* force, Vec3d* torque,
                            ContactInfo* contact) const {
  force->setZero();
  torque->setZero();
  if (contact != nullptr) {
    *contact = ContactInfo{};
  }
  if (env_.walls.empty()) {
    return;
  }
  const Vec3d& r_b = vehicle_.contact_point;
  const Vec3d tip = s.position + rot * r_b;
  const Vec3d tip_vel = s.velocity + rot * s.rates.cross(r_b);
  if (contact != nullptr) {
    contact->point = tip;
  }
  for (size_t j = 0; j < env_.walls.size(); ++j) {
    const Wall& w = env_.walls[j];
    const double dist = (tip - w.point).dot(w.normal);
    if (dist >= 0.0) {
      continue;
    }
    const double depth = -dist;
    const double vn = tip_vel.dot(w.normal);
    // The wall pushes but never pulls, even while the damper would (separating contact).
    const double normal = std::max(w.stiffness * depth - w.damping * vn, 0.0);
    const Vec3d vt = tip_vel - vn * w.normal;
    const double slip = std::max(kFrictionSlip, w.friction * normal * dt_ * inv_meff_max_);
    const Vec3d friction = (-w.friction * normal / std::max(vt.norm(), slip)) * vt;
    const Vec3d f = normal * w.normal + friction;
    *force += f;
    if (contact != nullptr) {
      if (!contact->in_contact) {
        contact->wall = static_cast<int>(j);
      }
      contact->in_contact = true;
      contact->penetration = std::max(contact->penetration, depth);
      contact->normal_force += normal;
      contact->friction_force += friction;
    }
  }
  *torque = r_b.cross(rot.transpose() * *force);
}

Simulator::Deriv Simulator::derivative(const State& s, const BodyWrench& rotors, const Vec3d& wind,
                                       const ExternalWrench& ext, Forces* forces,
                                       ContactInfo* contact) const {
  // RK4 stages carry a slightly non-unit quaternion; the rotation is that of its normalised value.
  const Mat3d rot = rotationOf(s.attitude);
  const Vec3d drag_f = -vehicle_.drag_linear * (s.velocity - wind);
  const Vec3d drag_t = -vehicle_.drag_angular * s.rates;
  Vec3d contact_f;
  Vec3d contact_t;
  wallContact(s, rot, &contact_f, &contact_t, contact);
  const Vec3d ext_f = ext.rotated ? Vec3d(ext.force_ned + rot * ext.force_body) : ext.force_ned;
  const Vec3d ext_t =
      ext.rotated ? Vec3d(ext.torque_body + rot.transpose() * ext.torque_ned) : ext.torque_body;
  const Vec3d force = rot * rotors.force + drag_f + contact_f + ext_f;
  const Vec3d torque = rotors.torque + drag_t + contact_t + ext_t;
  Deriv d;
  d.dp = s.velocity;
  d.dv = force * inv_mass_ + Vec3d(0.0, 0.0, env_.gravity);
  d.dw = inertia_inv_ * (torque - s.rates.cross(vehicle_.inertia * s.rates));
  // q' = q (x) (0, w) / 2
  const Quatd& q = s.attitude;
  const Vec3d& w = s.rates;
  d.dq(0) = -0.5 * (q.x() * w.x() + q.y() * w.y() + q.z() * w.z());
  d.dq(1) = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y());
  d.dq(2) = 0.5 * (q.w() * w.y() + q.z() * w.x() - q.x() * w.z());
  d.dq(3) = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  if (forces != nullptr) {
    forces->rotor_force = rotors.force;
    forces->rotor_torque = rotors.torque;
    forces->drag_force = drag_f;
    forces->drag_torque = drag_t;
    forces->contact_force = contact_f;
    forces->contact_torque = contact_t;
    forces->ground_force.setZero();
    forces->external_force = ext_f;
    forces->external_torque = ext_t;
    forces->acceleration = d.dv;
    forces->angular_acceleration = d.dw;
    forces->specific_force = rot.transpose() * (force * inv_mass_);
    forces->wind = wind;
  }
  return d;
}

Forces Simulator::evaluate(ContactInfo* contact) const {
  Forces f;
  ContactInfo c;
  derivative(state_, rotorWrench(w_), wind_.velocity(time()), externalWrench(time()), &f, &c);
  if (landed_ && f.acceleration.z() >= 0.0) {
    // Held by the ground: its reaction cancels everything else.
    f.ground_force = -vehicle_.mass * f.acceleration;
    f.specific_force += state_.attitude.conjugate() * (f.ground_force * inv_mass_);
    f.acceleration.setZero();
    f.angular_acceleration.setZero();
  }
  if (contact != nullptr) {
    *contact = c;
  }
  return f;
}

void Simulator::land() {
  touchdown_speed_ = state_.velocity.z();
  state_.position.z() = env_.ground.height;
  state_.velocity.setZero();
  state_.rates.setZero();
  // The landing gear levels the vehicle; it keeps its heading.
  state_.attitude = Quatd(Eigen::AngleAxisd(yawOf(state_.attitude), Vec3d::UnitZ()));
  landed_ = true;
}

void Simulator::step(const Commands& u) {
  if (!initialized_) {
    return;
  }
  const double t = time();
  const double h = dt_;
  updateFailures(t);

  // Rotor speeds at t, t + h/2 and t + h from the exact first-order response to the held command.
  std::array<double, kMaxRotors> w_half{};
  std::array<double, kMaxRotors> w_full{};
  for (size_t i = 0; i < vehicle_.rotors.size(); ++i) {
    const double cmd = commandedSpeed(vehicle_.rotors[i], u[i]);
    const double w0 = w_[i];
    const bool speeding_up = std::fabs(cmd) > std::fabs(w0) && cmd * w0 >= 0.0;
    const double e_half = speeding_up ? decay_up_half_[i] : decay_down_half_[i];
    const double e_full = speeding_up ? decay_up_full_[i] : decay_down_full_[i];
    w_half[i] = cmd + (w0 - cmd) * e_half;
    w_full[i] = cmd + (w0 - cmd) * e_full;
  }
  const BodyWrench r0 = wrench_now_valid_ ? wrench_now_ : rotorWrench(w_);
  const BodyWrench r_half = rotorWrench(w_half);
  const BodyWrench r1 = rotorWrench(w_full);
  const Vec3d wind0 = wind_.velocity(t);
  const Vec3d wind_half = wind_.velocity(t + 0.5 * h);
  const Vec3d wind1 = wind_.velocity(t + h);
  const ExternalWrench ext = externalWrench(t);

  const Deriv k1 = derivative(state_, r0, wind0, ext, &forces_, &contact_);
  bool airborne = true;
  if (landed_) {
    if (k1.dv.z() < 0.0) {
      landed_ = false;  // net force pulls up: lift off this step
    } else {
      airborne = false;
      forces_.ground_force = -vehicle_.mass * forces_.acceleration;
      forces_.specific_force += state_.attitude.conjugate() * (forces_.ground_force * inv_mass_);
      forces_.acceleration.setZero();
      forces_.angular_acceleration.setZero();
    }
  }
  if (airborne) {
    const State s2 = addScaled(state_, 0.5 * h, k1.dp, k1.dv, k1.dq, k1.dw);
    const Deriv k2 = derivative(s2, r_half, wind_half, ext, nullptr, nullptr);
    const State s3 = addScaled(state_, 0.5 * h, k2.dp, k2.dv, k2.dq, k2.dw);
    const Deriv k3 = derivative(s3, r_half, wind_half, ext, nullptr, nullptr);
    const State s4 = addScaled(state_, h, k3.dp, k3.dv, k3.dq, k3.dw);
    const Deriv k4 = derivative(s4, r1, wind1, ext, nullptr, nullptr);
    state_ = addScaled(state_, h / 6.0, k1.dp + 2.0 * (k2.dp + k3.dp) + k4.dp,
                       k1.dv + 2.0 * (k2.dv + k3.dv) + k4.dv, k1.dq + 2.0 * (k2.dq + k3.dq) + k4.dq,
                       k1.dw + 2.0 * (k2.dw + k3.dw) + k4.dw);
    state_.attitude.normalize();
  }
  w_ = w_full;
  wrench_now_ = r1;
  wrench_now_valid_ = true;
  ++steps_;
  wind_.step();
  if (airborne) {
    checkImpact();
    if (onGround(state_)) {
      land();
    }
  }
}

void Simulator::checkImpact() {
  const Ground& g = env_.ground;
  if (!g.enabled || impact_.crashed) {
    return;
  }
  const double height = g.height - state_.position.z();
  if (height > g.crash_clearance) {
    return;
  }
  const Quatd& q = state_.attitude;
  const double down = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());  // R(2, 2)
  const double tilt = std::acos(std::clamp(down, -1.0, 1.0));
  const double vz = state_.velocity.z();
  if ((onGround(state_) && vz > g.crash_speed) || tilt > g.crash_tilt) {
    impact_ = {true, time(), vz, tilt, height};
  }
}

State Simulator::measuredState() {
  State m = state_;
  const SensorNoise& n = env_.noise;
  auto noise3 = [this](double sigma) {
    const double x = noise_rng_.next();
    const double y = noise_rng_.next();
    const double z = noise_rng_.next();
    return Vec3d(sigma * x, sigma * y, sigma * z);
  };
  if (n.position > 0.0) {
    m.position += noise3(n.position);
  }
  if (n.velocity > 0.0) {
    m.velocity += noise3(n.velocity);
  }
  if (n.attitude > 0.0) {
    const Vec3d e = noise3(n.attitude);
    const double angle = e.norm();
    if (angle > 0.0) {
      m.attitude = (m.attitude * Quatd(Eigen::AngleAxisd(angle, e / angle))).normalized();
    }
  }
  if (n.rate > 0.0) {
    m.rates += noise3(n.rate);
  }
  return m;
}

}  // namespace fullact::sim
