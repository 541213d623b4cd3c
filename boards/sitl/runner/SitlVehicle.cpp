#include "SitlVehicle.hpp"

#include <array>
#include <cmath>
#include <cstdio>

#include "fullact_sim/FromParameters.hpp"

namespace fullact::sitl {

namespace {

sim::Vec3d toVec(const ScenarioVec3& a) { return sim::Vec3d(a[0], a[1], a[2]); }

}  // namespace

sim::EnvironmentDesc environmentOf(const Scenario& sc, uint64_t seed) {
  sim::EnvironmentDesc e;
  e.seed = seed;
  e.wind.steady = toVec(sc.wind.steady_mps);
  if (sc.wind.turbulence_mps > 0.0) {
    const double s = sc.wind.turbulence_mps;
    e.wind.turbulence.sigma = sim::Vec3d(s, s, s);
    const double l = sc.wind.turbulence_scale_m;
    e.wind.turbulence.length = sim::Vec3d(l, l, l);
  }
  for (const auto& g : sc.wind.gusts) {
    e.wind.gusts.push_back({g.start_s, g.duration_s, toVec(g.peak_mps)});
  }
  for (const auto& w : sc.walls) {
    sim::Wall wall;
    wall.point = toVec(w.point);
    wall.normal = toVec(w.normal).normalized();
    wall.stiffness = w.stiffness_npm;
    wall.damping = w.damping_nspm;
    wall.friction = w.friction;
    e.walls.push_back(wall);
  }
  for (const auto& f : sc.external_forces) {
    const sim::Axes axes = f.body_frame ? sim::Axes::Body : sim::Axes::Ned;
    e.wrenches.push_back(
        {f.start_s, f.start_s + f.duration_s, toVec(f.force_n), toVec(f.torque_nm), axes, axes});
  }
  for (const auto& f : sc.failures) {
    e.failures.push_back({f.rotor, f.time_s, f.efficiency});
  }
  e.noise.position = sc.sensor_noise.position_m;
  e.noise.velocity = sc.sensor_noise.velocity_mps;
  e.noise.attitude = degToRad(sc.sensor_noise.attitude_deg);
  e.noise.rate = degToRad(sc.sensor_noise.gyro_dps);
  return e;
}

bool checkEnvironment(const Scenario& sc, const sim::VehicleDesc& vehicle, std::string& why) {
  const double k_max = sim::Simulator::maxWallStiffness(vehicle, SitlVehicle::kDt);
  const double c_max = sim::Simulator::maxWallDamping(vehicle, SitlVehicle::kDt);
  auto at = [&sc](int line, const std::string& key) {
    return sc.path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + key + ": ";
  };
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return std::string(buf);
  };
  for (size_t i = 0; i < sc.walls.size(); ++i) {
    const ScenarioWall& w = sc.walls[i];
    const std::string key = "walls[" + std::to_string(i) + "].";
    if (w.stiffness_npm > k_max) {
      why = at(w.line, key + "stiffness_npm") + text(w.stiffness_npm) +
            " N/m is too stiff for this vehicle at the 1 ms step (at most " + text(k_max) + " N/m)";
      return false;
    }
    if (w.damping_nspm > c_max) {
      why = at(w.line, key + "damping_nspm") + text(w.damping_nspm) +
            " N s/m is too damped for this vehicle at the 1 ms step (at most " + text(c_max) +
            " N s/m)";
      return false;
    }
  }
  const int rotors = static_cast<int>(vehicle.rotors.size());
  for (size_t i = 0; i < sc.failures.size(); ++i) {
    const ScenarioRotorFailure& f = sc.failures[i];
    if (f.rotor >= rotors) {
      why = at(f.line, "failures[" + std::to_string(i) + "].rotor") + "rotor " +
            std::to_string(f.rotor) + ", but the airframe has " + std::to_string(rotors) +
            " rotors (0 to " + std::to_string(rotors - 1) + ")";
      return false;
    }
  }
  return true;
}

VehicleState estimateOf(const sim::State& s) {
  VehicleState v;
  v.position = s.position.cast<float>();
  v.velocity = s.velocity.cast<float>();
  v.attitude = s.attitude.cast<float>();
  v.body_rates = s.rates.cast<float>();
  return v;
}

bool SitlVehicle::setUp(const Scenario& sc, const ScenarioVariant* variant, const SetupOptions& opt,
                        std::string& why) {
  if (!layerParameters(sc, variant, opt.default_airframe, opt.overrides, store_, airframe_, why)) {
    return false;
  }
  std::string refused;
  sim::VehicleDesc vehicle;
  if (!sim::vehicleFromParameters(&ParameterStore::lookup, &store_, vehicle, refused)) {
    why = "vehicle model: " + refused;
    return false;
  }
  seed_ = opt.seed.value_or(sc.seed);
  const sim::EnvironmentDesc env = environmentOf(sc, seed_);
  if (!checkEnvironment(sc, vehicle, why)) {
    return false;
  }
  if (!sim_.init(vehicle, env, kDt, refused)) {
    why = "simulation setup: " + refused;
    return false;
  }
  if (const Result r = fc_.init(); !r) {
    why = std::string("flight controller: ") + r.message;
    return false;
  }
  reported_.clear();
  for (const auto& f : sc.failures) {
    if (f.detected && f.efficiency <= 0.0) {
      reported_.push_back({f.rotor, f.time_s});
    }
  }
  sim::State start;
  start.position = toVec(sc.initial_position);
  start.velocity = toVec(sc.initial_velocity);
  start.attitude = sim::Quatd(Eigen::AngleAxisd(degToRad(sc.initial_yaw_deg), sim::Vec3d::UnitZ()));
  sim_.setState(start);
  return true;
}

bool SitlVehicle::launch(bool in_air, bool take_off, std::string& why) {
  if (const Result r = fc_.arm(); !r) {
    why = std::string("arm: ") + r.message;
    return false;
  }
  if (!in_air) {
    if (!take_off) {
      return true;
    }
    if (const Result r = fc_.takeoff(); !r) {
      why = std::string("takeoff: ") + r.message;
      return false;
    }
    return true;
  }
  // Rotors at the speed of the hover command, so the first step already holds the weight.
  std::array<double, sim::kMaxRotors> w{};
  const double u_hover = store_.getFloat(ParamId::MPC_THR_HOVER);
  for (int i = 0; i < sim_.rotorCount(); ++i) {
    w[static_cast<size_t>(i)] =
        sim_.vehicle().rotors[static_cast<size_t>(i)].w_max * std::sqrt(u_hover);
  }
  sim_.setRotorSpeeds(w);
  if (const Result r = fc_.startInAir(estimateOf(sim_.state())); !r) {
    why = std::string("start in air: ") + r.message;
    return false;
  }
  return true;
}

PlantEvent SitlVehicle::advance() {
  last_finite_ = sim_.state();
  sim_.step(u_);
  const sim::State& s = sim_.state();
  if (!(s.position.allFinite() && s.velocity.allFinite() && s.attitude.coeffs().allFinite() &&
        s.rates.allFinite()) ||
      s.rates.cwiseAbs().maxCoeff() > kMaxBodyRate) {
    return PlantEvent::Diverged;
  }
  if (sim_.impact().crashed && !crash_reported_) {
    crash_reported_ = true;
    return PlantEvent::Crashed;
  }
  return PlantEvent::None;
}

// The step count times the whole-microsecond period: what rounding the time in seconds gives,
// without a library call per step.
static_assert(1e6 / kScenarioStepHz == 1000.0, "the lockstep period is 1000 us");

uint64_t SitlVehicle::timeUs() const { return sim_.steps() * 1000u; }

const FlightControllerOutput& SitlVehicle::control() {
  estimate_ = estimateOf(sim_.measuredState());
  uint32_t dead = 0;
  for (const Reported& f : reported_) {
    if (sim_.time() >= f.time_s) dead |= 1u << f.rotor;
  }
  fc_.reportRotorFailures(dead);
  const FlightControllerOutput& out = fc_.update(timeUs(), estimate_);
  for (int i = 0; i < sim::kMaxRotors; ++i) {
    u_[static_cast<size_t>(i)] = i < out.count ? out.u[static_cast<size_t>(i)] : 0.0;
  }
  return out;
}

}  // namespace fullact::sitl
