#include "log/Summary.hpp"

#include <cmath>
#include <fstream>

namespace fullact::sitl {

namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

template <size_t N>
bool allFinite(const std::array<double, N>& a) {
  for (double v : a) {
    if (!std::isfinite(v)) {
      return false;
    }
  }
  return true;
}

// null for NaN (nlohmann would write null too, but being explicit keeps the intent visible).
nlohmann::ordered_json num(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

bool sampleFinite(const LogSample& s) {
  bool ok = allFinite(s.position) && allFinite(s.velocity) && allFinite(s.q) &&
            allFinite(s.rates) && allFinite(s.q_sp) && std::isfinite(s.roll_sp) &&
            std::isfinite(s.pitch_sp) && std::isfinite(s.yaw_sp) && allFinite(s.thrust_sp_body) &&
            allFinite(s.torque_sp) && std::isfinite(s.tilt) && std::isfinite(s.tilt_dir) &&
            std::isfinite(s.tilt_sp) && std::isfinite(s.lat_thrust) && allFinite(s.f_des) &&
            allFinite(s.wind) && allFinite(s.contact_force);
  for (int i = 0; i < s.motor_count && i < LogSample::kMaxMotors; ++i) {
    ok = ok && std::isfinite(s.motors[static_cast<size_t>(i)]);
  }
  // NaN is "not controlled" in a setpoint, but an infinity is never meaningful.
  for (double v : s.pos_sp) {
    ok = ok && !std::isinf(v);
  }
  return ok && !std::isinf(s.pos_sp_yaw);
}

void Summary::setWaypointCount(size_t n) { reached_.assign(n, std::nullopt); }

bool Summary::waypointReached(size_t index, double t_s) {
  if (index >= reached_.size()) {
    return false;
  }
  if (!reached_[index]) {
    reached_[index] = t_s;
  }
  return true;
}

void Summary::add(const LogSample& s) {
  ++samples_;
  sim_time_s_ = static_cast<double>(s.time_us) * 1e-6;
  final_pos_ = s.position;
  if (!sampleFinite(s)) {
    any_nonfinite_ = true;
  }
  if (!s.flying) {
    return;
  }
  if (!takeoff_s_) {
    takeoff_s_ = sim_time_s_;
  }
  ++flying_;
  const std::array<double, 3> e = eulerZYX(s.q);
  // fmax ignores a NaN argument: a non-finite sample is reported by any_nonfinite instead.
  max_tilt_deg_ = std::fmax(max_tilt_deg_, tiltAngle(s.q) * kRadToDeg);
  max_roll_deg_ = std::fmax(max_roll_deg_, std::fabs(e[0]) * kRadToDeg);
  max_pitch_deg_ = std::fmax(max_pitch_deg_, std::fabs(e[1]) * kRadToDeg);
  max_lat_ = std::fmax(max_lat_, s.lat_thrust);
  if (s.saturated) {
    ++saturated_;
  }
  guarded_ += s.guard_active ? 1u : 0u;
  push_limited_ += s.push_limited ? 1u : 0u;
  max_guard_deviation_deg_ = std::fmax(max_guard_deviation_deg_, s.guard_deviation * kRadToDeg);
  double sq = 0;
  bool any = false;
  for (size_t i = 0; i < 3; ++i) {
    if (std::isfinite(s.pos_sp[i]) && std::isfinite(s.position[i])) {
      const double d = s.position[i] - s.pos_sp[i];
      sq += d * d;
      any = true;
    }
  }
  if (any) {
    err_sq_sum_ += sq;
    ++err_count_;
  }
}

double Summary::rmsPosErr() const {
  return err_count_ > 0 ? std::sqrt(err_sq_sum_ / static_cast<double>(err_count_))
                        : LogSample::kNaN;
}

double Summary::saturationFraction() const {
  return flying_ > 0 ? static_cast<double>(saturated_) / static_cast<double>(flying_)
                     : LogSample::kNaN;
}

nlohmann::ordered_json Summary::toJson(const nlohmann::ordered_json& extra) const {
  using J = nlohmann::ordered_json;
  const bool flew = flying_ > 0;
  J j = J::object();
  j["max_tilt_deg"] = flew ? num(max_tilt_deg_) : J(nullptr);
  j["max_abs_roll_deg"] = flew ? num(max_roll_deg_) : J(nullptr);
  j["max_abs_pitch_deg"] = flew ? num(max_pitch_deg_) : J(nullptr);
  j["rms_pos_err_m"] = num(rmsPosErr());
  J reached = J::array();
  for (const auto& r : reached_) {
    reached.push_back(r ? num(*r) : J(nullptr));
  }
  j["waypoint_reached_s"] = reached;
  j["final_pos"] = J::array({num(final_pos_[0]), num(final_pos_[1]), num(final_pos_[2])});
  j["max_lateral_thrust"] = flew ? num(max_lat_) : J(nullptr);
  j["saturation_fraction"] = num(saturationFraction());
  // Flight envelope protection: how often and how far the guard turned a prescribed attitude, and
  // how often the bounded push held the thrust down.
  j["guard_fraction"] = flew ? num(guardFraction()) : J(nullptr);
  j["guard_max_deviation_deg"] = flew ? num(max_guard_deviation_deg_) : J(nullptr);
  j["push_limited_fraction"] = flew ? num(pushLimitedFraction()) : J(nullptr);
  j["any_nonfinite"] = any_nonfinite_;
  j["sim_time_s"] = num(sim_time_s_);
  j["wall_time_s"] = num(wall_time_s_);
  j["takeoff_s"] = takeoff_s_ ? num(*takeoff_s_) : J(nullptr);
  j["samples"] = samples_;
  j["flying_samples"] = flying_;
  if (extra.is_object()) {
    for (const auto& kv : extra.items()) {
      j[kv.key()] = kv.value();
    }
  }
  return j;
}

bool Summary::writeFile(const std::string& path, std::string& error,
                        const nlohmann::ordered_json& extra) const {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) {
    error = "cannot create " + path;
    return false;
  }
  // nlohmann::json refuses strings that are not UTF-8 (a scenario name, say) by throwing.
  try {
    f << toJson(extra).dump(2) << '\n';
  } catch (const nlohmann::json::exception& e) {
    error = path + ": " + e.what();
    return false;
  }
  f.flush();
  if (!f.good()) {
    error = "write failed: " + path;
    return false;
  }
  return true;
}

}  // namespace fullact::sitl
