#include "SitlRunner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "fullact/flight_controller/FlightController.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "fullact_sim/FromParameters.hpp"
#include "fullact_sim/Simulator.hpp"
#include "log/FlightLog.hpp"
#include "param_file.hpp"

namespace fullact::sitl {

namespace {

namespace fs = std::filesystem;
using Vec3d = sim::Vec3;

double degToRad(double deg) { return deg * 3.14159265358979323846 / 180.0; }

Vec3d toVec(const std::array<double, 3>& a) { return Vec3d(a[0], a[1], a[2]); }
std::array<double, 3> toArr(const Vec3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 3> toArr(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 4> toArr(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
std::array<double, 4> toArr(const sim::Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Result setParam(ParameterStore& store, const std::string& name, double value, std::string& why) {
  const Result r = store.setByName(name.c_str(), static_cast<float>(value));
  if (!r) {
    why = name + ": " + r.message;
  }
  return r;
}

sim::EnvironmentDesc environmentOf(const Scenario& sc, uint64_t seed, std::string& why) {
  sim::EnvironmentDesc env;
  env.seed = seed;
  env.wind.steady = toVec(sc.wind.steady_mps);
  if (sc.wind.turbulence_mps > 0.0) {
    const double s = sc.wind.turbulence_mps;
    env.wind.turbulence.sigma = Vec3d(s, s, s);
    const double l = sc.wind.turbulence_scale_m;
    env.wind.turbulence.length = Vec3d(l, l, l);
  }
  for (const auto& g : sc.wind.gusts) {
    env.wind.gusts.push_back({g.start_s, g.duration_s, toVec(g.peak_mps)});
  }
  for (const auto& w : sc.walls) {
    sim::Wall wall;
    wall.point = toVec(w.point);
    wall.normal = toVec(w.normal).normalized();
    wall.stiffness = w.stiffness_npm;
    wall.damping = w.damping_nspm;
    wall.friction = w.friction;
    env.walls.push_back(wall);
  }
  for (const auto& f : sc.external_forces) {
    if (f.body_frame && toVec(f.force_n).norm() > 0.0) {
      why = "external_forces: a body-frame force is not supported by the model (give it in NED)";
    }
    env.wrenches.push_back(
        {f.start_s, f.start_s + f.duration_s, toVec(f.force_n), toVec(f.torque_nm)});
  }
  for (const auto& f : sc.failures) {
    env.failures.push_back({f.rotor, f.time_s, f.efficiency});
  }
  env.noise.position = sc.sensor_noise.position_m;
  env.noise.velocity = sc.sensor_noise.velocity_mps;
  env.noise.attitude = degToRad(sc.sensor_noise.attitude_deg);
  env.noise.rate = degToRad(sc.sensor_noise.gyro_dps);
  return env;
}

VehicleState estimateOf(const sim::State& s) {
  VehicleState v;
  v.position = s.position.cast<float>();
  v.velocity = s.velocity.cast<float>();
  v.attitude = s.attitude.cast<float>();
  v.body_rates = s.rates.cast<float>();
  return v;
}

std::vector<LogParam> logParams(const ParameterStore& store) {
  std::vector<LogParam> out;
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamMeta& m = kParamMeta[i];
    const auto id = static_cast<ParamId>(i);
    out.push_back({m.name, m.type == ParamType::Int32, static_cast<double>(store.getFloat(id))});
  }
  return out;
}

TrajectorySetpoint waypointSetpoint(const ScenarioWaypoint& wp) {
  TrajectorySetpoint sp;
  sp.position = toVec(wp.position).cast<float>();
  sp.yaw = deg2rad(static_cast<float>(wp.yaw_deg));
  if (wp.has_attitude) {
    sp.attitude = quatFromEuler(deg2rad(static_cast<float>(wp.roll_deg)),
                                deg2rad(static_cast<float>(wp.pitch_deg)), sp.yaw);
  }
  return sp;
}

}  // namespace

bool parseOverride(const std::string& text, std::pair<std::string, double>& out, std::string& why) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    why = "--set " + text + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "--set " + text + ": unknown parameter " + name;
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
    why = "--set " + text + ": value is not a number";
    return false;
  }
  ParameterStore scratch;
  const Result r = scratch.setByName(name.c_str(), static_cast<float>(v));
  if (!r) {
    why = "--set " + text + ": " + r.message;
    return false;
  }
  out = {name, v};
  return true;
}

ScenarioLoadOptions scenarioLoadOptions(const std::string& repo_root) {
  ScenarioLoadOptions o;
  o.repo_root = repo_root;
  o.check_parameter = [](const std::string& name, double value, std::string& why) {
    ParamId id;
    if (!findParam(name.c_str(), &id)) {
      why = "unknown parameter " + name;
      return false;
    }
    ParameterStore scratch;
    const Result r = scratch.setByName(name.c_str(), static_cast<float>(value));
    if (!r) {
      why = r.message;
      return false;
    }
    return true;
  };
  return o;
}

RunResult runScenario(const Scenario& sc, const ScenarioVariant* variant, const RunOptions& opt) {
  RunResult res;
  res.label = variant != nullptr ? variant->label : "";
  const auto wall_start = std::chrono::steady_clock::now();

  // ---- parameters: airframe, scenario, variant, --set (later ones win) --------------------------
  ParameterStore store;
  const std::string airframe = sc.airframe.empty() ? opt.default_airframe : sc.airframe;
  if (airframe.empty()) {
    res.error = "no airframe: the scenario names none and no default was given";
    return res;
  }
  const board::ParamFileResult af = board::loadParamFile(store, airframe);
  if (!af.ok) {
    res.error = "airframe " + af.message;
    return res;
  }
  std::string why;
  for (const auto& p : sc.parameters) {
    if (!setParam(store, p.name, p.value, why)) {
      res.error = sc.path + ":" + std::to_string(p.line) + ": " + why;
      return res;
    }
  }
  if (variant != nullptr) {
    for (const auto& p : variant->parameters) {
      if (!setParam(store, p.name, p.value, why)) {
        res.error =
            sc.path + ":" + std::to_string(p.line) + ": variant " + variant->label + ": " + why;
        return res;
      }
    }
  }
  for (const auto& [name, value] : opt.overrides) {
    if (!setParam(store, name, value, why)) {
      res.error = "--set " + why;
      return res;
    }
  }

  // ---- plant and controller ---------------------------------------------------------------------
  sim::VehicleDesc vehicle;
  why = sim::vehicleFromParameters(&ParameterStore::lookup, &store, &vehicle);
  if (!why.empty()) {
    res.error = "vehicle model: " + why;
    return res;
  }
  const uint64_t seed = opt.seed.value_or(sc.seed);
  const sim::EnvironmentDesc env = environmentOf(sc, seed, why);
  if (!why.empty()) {
    res.error = why;
    return res;
  }
  const double dt = 1.0e-3;
  why = sim::Simulator::checkSetup(vehicle, env, dt);
  if (!why.empty()) {
    res.error = "simulation setup: " + why;
    return res;
  }
  sim::Simulator sim(vehicle, env, dt);

  FlightController fc(store);
  if (const Result r = fc.init(); !r) {
    res.error = std::string("flight controller: ") + r.message;
    return res;
  }
  sim::State start;
  start.position = toVec(sc.initial_position);
  start.velocity = toVec(sc.initial_velocity);
  start.attitude = sim::Quat(Eigen::AngleAxisd(degToRad(sc.initial_yaw_deg), Vec3d::UnitZ()));
  sim.setState(start);
  if (const Result r = fc.arm(); !r) {
    res.error = std::string("arm: ") + r.message;
    return res;
  }
  if (sc.initial_in_air) {
    // Spin the rotors at the hover command and enter flight directly: the paper's flights start in
    // the air at the first point.
    std::array<double, sim::kMaxRotors> w{};
    const double u_hover = store.getFloat(ParamId::MPC_THR_HOVER);
    for (int i = 0; i < sim.rotorCount(); ++i) {
      w[static_cast<size_t>(i)] = vehicle.rotors[static_cast<size_t>(i)].w_max * std::sqrt(u_hover);
    }
    sim.setRotorSpeeds(w);
    if (const Result r = fc.startInAir(estimateOf(sim.state())); !r) {
      res.error = std::string("start in air: ") + r.message;
      return res;
    }
  } else if (const Result r = fc.takeoff(); !r) {
    res.error = std::string("takeoff: ") + r.message;
    return res;
  }

  // ---- outputs ----------------------------------------------------------------------------------
  FlightLog log;
  const bool write_files = !opt.out_dir.empty();
  if (write_files) {
    std::error_code ec;
    fs::create_directories(opt.out_dir, ec);
    if (ec) {
      res.error = "cannot create " + opt.out_dir + ": " + ec.message();
      return res;
    }
    FlightLogOptions lo;
    lo.csv_path = (fs::path(opt.out_dir) / "flight.csv").string();
    lo.ulog_path = (fs::path(opt.out_dir) / "flight.ulg").string();
    lo.info = {{"sys_name", "FullAct SITL"},
               {"ver_hw", "SITL"},
               {"fullact_scenario", sc.name},
               {"fullact_variant", res.label},
               {"fullact_airframe", fs::path(airframe).filename().string()}};
    lo.parameters = logParams(store);
    if (!log.open(lo, why)) {
      res.error = why;
      return res;
    }
    res.files = {lo.csv_path, lo.ulog_path};
  }
  res.summary.setWaypointCount(sc.waypoints.size());

  // ---- lockstep flight --------------------------------------------------------------------------
  const uint64_t steps = static_cast<uint64_t>(std::llround(sc.duration_s / dt));
  const uint64_t log_every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (sc.log_rate_hz * dt))));
  auto last_progress = wall_start;
  size_t wp = 0;
  double wp_started = -1.0;  // time the current waypoint became the setpoint
  double wp_reached = -1.0;  // time it was reached
  size_t next_change = 0;
  bool landing = false;
  sim::Commands u{};

  for (uint64_t k = 0; k <= steps; ++k) {
    const double t = sim.time();
    const uint64_t t_us = static_cast<uint64_t>(std::llround(t * 1e6));

    while (next_change < sc.parameter_changes.size() &&
           sc.parameter_changes[next_change].time_s <= t) {
      const auto& c = sc.parameter_changes[next_change++];
      if (!setParam(store, c.name, c.value, why)) {
        res.error = sc.path + ":" + std::to_string(c.line) + ": " + why;
        return res;
      }
      if (write_files) {
        ParamId id;
        findParam(c.name.c_str(), &id);
        log.parameterChanged({c.name, paramMeta(id).type == ParamType::Int32,
                              static_cast<double>(store.getFloat(id))},
                             why);
        log.message(UlogLevel::Info, t_us, c.name + " -> " + std::to_string(c.value), why);
      }
    }

    // Waypoint sequencing on the true position (the scenario's notion of "reached").
    if (fc.state() == FlightState::Flying && wp < sc.waypoints.size()) {
      const ScenarioWaypoint& w = sc.waypoints[wp];
      if (wp_started < 0.0) {
        wp_started = t;
        fc.setSetpoint(waypointSetpoint(w));
      }
      const double dist = (sim.state().position - toVec(w.position)).norm();
      if (wp_reached < 0.0 && dist < w.acceptance_m) {
        wp_reached = t;
        res.summary.waypointReached(wp, t);
        if (write_files) {
          log.message(UlogLevel::Info, t_us, "waypoint " + std::to_string(wp) + " reached", why);
        }
      }
      const bool held = wp_reached >= 0.0 && t - wp_reached >= w.hold_s;
      const bool timed_out = w.timeout_s > 0.0 && t - wp_started >= w.timeout_s;
      if (held || timed_out) {
        ++wp;
        wp_started = -1.0;
        wp_reached = -1.0;
      }
    } else if (sc.land_at_end && !landing && wp >= sc.waypoints.size() &&
               fc.state() == FlightState::Flying) {
      landing = fc.land().ok;
    }

    const sim::State measured = sim.measuredState();
    const FlightControllerOutput& out = fc.update(t_us, estimateOf(measured));
    for (int i = 0; i < sim::kMaxRotors; ++i) {
      u[static_cast<size_t>(i)] = i < out.count ? out.u[static_cast<size_t>(i)] : 0.0;
    }

    if (k % log_every == 0) {
      LogSample s;
      const sim::State& x = sim.state();
      s.time_us = t_us;
      s.flying = fc.state() == FlightState::Takeoff || fc.state() == FlightState::Flying ||
                 fc.state() == FlightState::Landing;
      s.position = toArr(x.position);
      s.velocity = toArr(x.velocity);
      s.q = toArr(x.attitude);
      s.rates = toArr(x.rates);
      s.q_sp = toArr(out.attitude_sp.q);
      const Vec3 e = out.attitude_sp.euler();
      s.roll_sp = e.x();
      s.pitch_sp = e.y();
      s.yaw_sp = e.z();
      s.thrust_sp_body = toArr(out.thrust_sp.thrust_body);
      s.torque_sp = toArr(out.torque_sp);
      for (int i = 0; i < LogSample::kMaxMotors; ++i) {
        s.motors[static_cast<size_t>(i)] =
            i < out.count ? out.u[static_cast<size_t>(i)] : LogSample::kNaN;
      }
      s.motor_count = out.count;
      s.att_strategy = static_cast<int>(out.attitude_sp.strategy);
      s.thr_strategy = static_cast<int>(out.thrust_sp.strategy);
      const Vec3d z_b = x.attitude * Vec3d::UnitZ();
      s.tilt = std::atan2(std::hypot(z_b.x(), z_b.y()), z_b.z());
      s.tilt_dir = std::hypot(z_b.x(), z_b.y()) > 1e-12 ? std::atan2(-z_b.y(), -z_b.x()) : 0.0;
      s.tilt_sp = out.attitude_sp.tilt().angle;
      s.lat_bounded = (out.thrust_sp.flags & kThrLateralBounded) != 0;
      bool sat = false;
      for (int i = 0; i < 6; ++i) {
        sat = sat || out.saturation_positive[static_cast<size_t>(i)] ||
              out.saturation_negative[static_cast<size_t>(i)];
      }
      s.saturated = sat;
      s.lat_thrust = out.thrust_sp.lateral;
      s.f_des = toArr(out.thrust_ned);
      if (!sc.waypoints.empty()) {  // after the last waypoint its setpoint stays in force
        const size_t i = std::min(wp, sc.waypoints.size() - 1);
        s.pos_sp = sc.waypoints[i].position;
        s.pos_sp_yaw = degToRad(sc.waypoints[i].yaw_deg);
        s.waypoint_index = static_cast<int>(i);
      }
      s.wind = toArr(sim.windVelocity());
      s.contact_force = toArr(sim.forces().contact_force);
      res.summary.add(s);
      if (opt.on_sample) {
        opt.on_sample(s);
      }
      if (write_files && !log.write(s, why)) {
        res.error = why;
        return res;
      }
    }

    if (k == steps) {
      break;
    }
    sim.step(u);

    // Progress only for runs long in wall time (realtime, or very long scenarios): every 2 s.
    if (opt.progress && k % 1000 == 0 &&
        std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      last_progress = std::chrono::steady_clock::now();
      std::fprintf(stderr, "  %s%s t = %.0f / %.0f s\n", sc.name.c_str(),
                   res.label.empty() ? "" : (" [" + res.label + "]").c_str(), t, sc.duration_s);
    }
    if (opt.realtime) {
      std::this_thread::sleep_until(wall_start + std::chrono::microseconds(t_us));
    }
  }

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  res.summary.setWallTime(wall);
  if (write_files) {
    if (!log.close(why)) {
      res.error = why;
      return res;
    }
    nlohmann::ordered_json extra;
    extra["scenario"] = sc.name;
    extra["variant"] = res.label;
    extra["seed"] = seed;
    extra["FA_ATT_MODE"] = store.getInt(ParamId::FA_ATT_MODE);
    extra["FA_THR_MODE"] = store.getInt(ParamId::FA_THR_MODE);
    const std::string summary_path = (fs::path(opt.out_dir) / "summary.json").string();
    if (!res.summary.writeFile(summary_path, why, extra)) {
      res.error = why;
      return res;
    }
    res.files.push_back(summary_path);
  }
  res.ok = true;
  return res;
}

}  // namespace fullact::sitl
