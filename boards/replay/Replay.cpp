#include "Replay.hpp"

#include <cstring>

namespace fullact::replay {

namespace {

void stateToFloats(const VehicleState& s, float* f) {
  const float v[13] = {s.position.x(),  s.position.y(), s.position.z(),   s.velocity.x(),
                       s.velocity.y(),  s.velocity.z(), s.attitude.w(),   s.attitude.x(),
                       s.attitude.y(),  s.attitude.z(), s.body_rates.x(), s.body_rates.y(),
                       s.body_rates.z()};
  std::memcpy(f, v, sizeof(v));
}

VehicleState stateFromFloats(const float* f) {
  VehicleState s;
  s.position = Vec3(f[0], f[1], f[2]);
  s.velocity = Vec3(f[3], f[4], f[5]);
  s.attitude = Quat(f[6], f[7], f[8], f[9]);
  s.body_rates = Vec3(f[10], f[11], f[12]);
  return s;
}

}  // namespace

bool Writer::putKind(Kind k) {
  const auto b = static_cast<uint8_t>(k);
  return put(&b, 1);
}

bool Writer::putState(const VehicleState& s) {
  float f[13];
  stateToFloats(s, f);
  return put(f, sizeof(f));
}

bool Writer::header() { return put(kMagic, sizeof(kMagic)) && put(&kVersion, sizeof(kVersion)); }

bool Writer::parameter(const char* name, float value) {
  const size_t len = std::strlen(name);
  if (len > kParamNameMaxLen) {
    return false;
  }
  const auto n = static_cast<uint8_t>(len);
  return putKind(Kind::Parameter) && put(&n, 1) && put(name, len) && put(&value, sizeof(value));
}

bool Writer::command(Kind kind) { return putKind(kind); }

bool Writer::startInAir(const VehicleState& s) { return putKind(Kind::StartInAir) && putState(s); }

bool Writer::setpoint(const TrajectorySetpoint& sp) {
  const float f[15] = {
      sp.position.x(),     sp.position.y(), sp.position.z(),     sp.velocity.x(),
      sp.velocity.y(),     sp.velocity.z(), sp.acceleration.x(), sp.acceleration.y(),
      sp.acceleration.z(), sp.yaw,          sp.yawspeed,         sp.attitude.w(),
      sp.attitude.x(),     sp.attitude.y(), sp.attitude.z()};
  return putKind(Kind::Setpoint) && put(f, sizeof(f));
}

bool Writer::failedRotors(uint32_t mask) {
  return putKind(Kind::FailedRotors) && put(&mask, sizeof(mask));
}

bool Writer::update(uint64_t time_us, const VehicleState& s) {
  if (time_us < last_us_ || time_us - last_us_ > 0xFFFFFFFFull) {
    return false;
  }
  const auto dt = static_cast<uint32_t>(time_us - last_us_);
  last_us_ = time_us;
  return putKind(Kind::Update) && put(&dt, sizeof(dt)) && putState(s);
}

bool Reader::header() {
  char magic[8];
  uint32_t version = 0;
  return source_.read(magic, sizeof(magic)) && std::memcmp(magic, kMagic, sizeof(magic)) == 0 &&
         source_.read(&version, sizeof(version)) && version == kVersion;
}

bool Reader::getState(VehicleState& s) {
  float f[13];
  if (!source_.read(f, sizeof(f))) {
    return false;
  }
  s = stateFromFloats(f);
  return true;
}

bool Reader::next(Record& r, const char** why) {
  uint8_t kind = 0;
  if (!source_.read(&kind, 1)) {
    *why = "replay file ends without an end record";
    return false;
  }
  r.kind = static_cast<Kind>(kind);
  switch (r.kind) {
    case Kind::Parameter: {
      uint8_t n = 0;
      if (!source_.read(&n, 1) || n > kParamNameMaxLen || !source_.read(r.name, n) ||
          !source_.read(&r.value, sizeof(r.value))) {
        *why = "replay file: bad parameter record";
        return false;
      }
      r.name[n] = '\0';
      return true;
    }
    case Kind::Init:
    case Kind::Arm:
    case Kind::Takeoff:
    case Kind::Land:
    case Kind::Disarm:
    case Kind::End: return true;
    case Kind::StartInAir:
      if (!getState(r.state)) {
        *why = "replay file: truncated state";
        return false;
      }
      return true;
    case Kind::Setpoint: {
      float f[15];
      if (!source_.read(f, sizeof(f))) {
        *why = "replay file: truncated setpoint";
        return false;
      }
      r.setpoint.position = Vec3(f[0], f[1], f[2]);
      r.setpoint.velocity = Vec3(f[3], f[4], f[5]);
      r.setpoint.acceleration = Vec3(f[6], f[7], f[8]);
      r.setpoint.yaw = f[9];
      r.setpoint.yawspeed = f[10];
      r.setpoint.attitude = Quat(f[11], f[12], f[13], f[14]);
      return true;
    }
    case Kind::FailedRotors:
      if (!source_.read(&r.mask, sizeof(r.mask))) {
        *why = "replay file: truncated failure record";
        return false;
      }
      return true;
    case Kind::Update: {
      uint32_t dt = 0;
      if (!source_.read(&dt, sizeof(dt)) || !getState(r.state)) {
        *why = "replay file: truncated update";
        return false;
      }
      last_us_ += dt;
      r.time_us = last_us_;
      return true;
    }
    default: *why = "replay file: unknown record kind"; return false;
  }
}

bool apply(const Record& r, ParameterStore& store, FlightController& fc, const Forced* forced,
           const char** why) {
  Result res = Result::success();
  switch (r.kind) {
    case Kind::Parameter: {
      ParamId id;
      if (findParam(r.name, &id) && (forced == nullptr || id != forced->id)) {
        res = store.set(id, r.value);
      }
      break;
    }
    case Kind::Init:
      if (forced != nullptr) {
        res = store.set(forced->id, forced->value);
      }
      if (res) {
        res = fc.init();
      }
      break;
    case Kind::Arm: res = fc.arm(); break;
    case Kind::Takeoff: res = fc.takeoff(); break;
    case Kind::Land: res = fc.land(); break;
    case Kind::Disarm: fc.disarm(); break;
    case Kind::StartInAir: res = fc.startInAir(r.state); break;
    case Kind::Setpoint: fc.setSetpoint(r.setpoint); break;
    case Kind::FailedRotors: res = fc.setFailedRotors(r.mask); break;
    case Kind::Update:
    case Kind::End:
    default: break;
  }
  if (!res) {
    *why = res.message;
    return false;
  }
  return true;
}

bool writeOutput(ByteSink& sink, const FlightControllerOutput& out) {
  const auto n = static_cast<uint8_t>(out.count);
  return sink.write(&n, 1) && sink.write(out.u.data(), sizeof(float) * n) &&
         sink.write(&out.flags, sizeof(out.flags));
}

}  // namespace fullact::replay
