#include "log/Summary.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "host_io.hpp"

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

const char* toString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::Flown: return "flown";
    case RunOutcome::Crashed: return "crashed";
    case RunOutcome::Diverged: return "diverged";
    case RunOutcome::Interrupted: return "interrupted";
  }
  return "?";
}

void Summary::setWaypointCount(size_t n) { reached_.assign(n, std::nullopt); }

void Summary::setOutcome(RunOutcome outcome, double t_s, const std::string& reason) {
  if (outcome_ == RunOutcome::Flown) {
    outcome_ = outcome;
    outcome_s_ = t_s;
    outcome_reason_ = reason;
  }
}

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
  if (std::find(att_flown_.begin(), att_flown_.end(), s.att_strategy) == att_flown_.end()) {
    att_flown_.push_back(s.att_strategy);
  }
  if (std::find(thr_flown_.begin(), thr_flown_.end(), s.thr_strategy) == thr_flown_.end()) {
    thr_flown_.push_back(s.thr_strategy);
  }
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

nlohmann::ordered_json Summary::toJson() const { return toJson(nlohmann::ordered_json::object()); }

bool Summary::writeFile(const std::string& path, std::string& error) const {
  return writeFile(path, error, nlohmann::ordered_json::object());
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
  j["outcome"] = toString(outcome_);
  j["outcome_s"] = outcome_s_ ? num(*outcome_s_) : J(nullptr);
  j["outcome_reason"] = outcome_reason_;
  j["att_modes_flown"] = att_flown_;
  j["thr_modes_flown"] = thr_flown_;
  J changes = J::array();
  for (const ParameterChangeRecord& c : changes_) {
    changes.push_back({{"time_s", num(c.time_s)},
                       {"name", c.name},
                       {"requested", num(c.requested)},
                       {"in_force", num(c.in_force)},
                       {"result", c.result},
                       {"reason", c.reason}});
  }
  j["parameter_changes"] = changes;
  if (extra.is_object()) {
    for (const auto& kv : extra.items()) {
      j[kv.key()] = kv.value();
    }
  }
  return j;
}

bool Summary::writeFile(const std::string& path, std::string& error,
                        const nlohmann::ordered_json& extra) const {
  // Bytes that are not UTF-8 (in a name given by the caller) are written as U+FFFD instead of
  // making nlohmann::json throw.
  const std::string text =
      toJson(extra).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  board::OutputFile f;
  return f.open(path, error) && f.write(text, error) && f.commit(error);
}

}  // namespace fullact::sitl
