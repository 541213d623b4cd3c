#include "MavlinkServer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"

namespace fullact::sitl {

using namespace mavlink;

namespace {

constexpr double kEarthRadius = 6371000.0;  // m, mean radius
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// MAV_RESULT
constexpr uint8_t kAccepted = 0, kTemporarilyRejected = 1, kDenied = 2, kUnsupported = 3;
// MAV_MISSION_RESULT
constexpr uint8_t kMissionAccepted = 0, kMissionError = 1, kMissionUnsupportedFrame = 2,
                  kMissionUnsupported = 3, kMissionInvalidSequence = 13;
// MAV_PARAM_TYPE
constexpr uint8_t kParamInt32 = 6, kParamReal32 = 9;
// MAV_SEVERITY
constexpr uint8_t kSevCritical = 2, kSevWarning = 4, kSevInfo = 6;

// MAV_PROTOCOL_CAPABILITY bits advertised in AUTOPILOT_VERSION.
constexpr uint64_t kCapMissionInt = 1u << 2;
constexpr uint64_t kCapParamEncodeBytewise = 1u << 4;
constexpr uint64_t kCapCommandInt = 1u << 8;
constexpr uint64_t kCapSetAttitudeTarget = 1u << 7;
constexpr uint64_t kCapSetPositionTargetLocalNed = 1u << 9;
constexpr uint64_t kCapMavlink2 = 1u << 13;

template <size_t N>
std::string textOf(const std::array<char, N>& a) {
  size_t n = 0;
  while (n < N && a[n] != '\0') {
    ++n;
  }
  return std::string(a.data(), n);
}

template <size_t N>
void setText(std::array<char, N>& a, const std::string& s) {
  a.fill('\0');
  std::memcpy(a.data(), s.data(), std::min(N, s.size()));
}

float floatOrNaN(float v) { return std::isfinite(v) ? v : kNaN; }

}  // namespace

// ---- geodesy ------------------------------------------------------------------------------------
void GeoOrigin::toGlobal(const Vec3& ned, double& lat, double& lon, double& alt) const {
  lat = lat_deg + static_cast<double>(ned.x()) / kEarthRadius / kDegToRad;
  lon = lon_deg +
        static_cast<double>(ned.y()) / (kEarthRadius * std::cos(lat_deg * kDegToRad)) / kDegToRad;
  alt = alt_m - static_cast<double>(ned.z());
}

Vec3 GeoOrigin::toLocal(double lat, double lon, double alt) const {
  const double n = (lat - lat_deg) * kDegToRad * kEarthRadius;
  const double e = (lon - lon_deg) * kDegToRad * kEarthRadius * std::cos(lat_deg * kDegToRad);
  return Vec3(static_cast<float>(n), static_cast<float>(e), static_cast<float>(alt_m - alt));
}

// ---- sending ------------------------------------------------------------------------------------
MavlinkServer::MavlinkServer(SitlVehicle& vehicle, RunWriter& writer, std::vector<UdpLink*> links)
    : vehicle_(vehicle), modes_(vehicle), writer_(writer) {
  for (UdpLink* l : links) {
    Link link;
    link.udp = l;
    links_.push_back(std::move(link));
  }
  const ParameterStore& ps = vehicle_.parameters();
  origin_.lat_deg = static_cast<double>(ps.getFloat(ParamId::SIH_LOC_LAT0));
  origin_.lon_deg = static_cast<double>(ps.getFloat(ParamId::SIH_LOC_LON0));
  origin_.alt_m = static_cast<double>(ps.getFloat(ParamId::SIH_LOC_H0));
}

template <class M>
void MavlinkServer::send(Link& link, const M& m) {
  std::array<uint8_t, kMaxFrameLen> buf{};
  const size_t n = encode(m, FrameHeader{kSysId, kCompId, seq_++}, buf);
  link.udp->send(buf.data(), n);
}

template <class M>
void MavlinkServer::sendAll(const M& m) {
  std::array<uint8_t, kMaxFrameLen> buf{};
  const size_t n = encode(m, FrameHeader{kSysId, kCompId, seq_++}, buf);
  for (Link& l : links_) {
    l.udp->send(buf.data(), n);
  }
}

void MavlinkServer::statusText(uint8_t severity, const std::string& text) {
  Statustext st;
  st.severity = severity;
  setText(st.text, text);
  sendAll(st);
}

void MavlinkServer::ack(Link& link, uint16_t command, uint8_t result) {
  CommandAck a;
  a.command = command;
  a.result = result;
  send(link, a);
}

void MavlinkServer::sendHeartbeat(Link* link) {
  Heartbeat hb;
  const int rotors = vehicle_.simulator().rotorCount();
  hb.type = rotors == 4 ? 2 : (rotors == 6 ? 13 : (rotors == 8 ? 14 : 2));  // MAV_TYPE
  hb.autopilot = 12;                                                        // MAV_AUTOPILOT_PX4
  hb.custom_mode = modes_.customMode();
  const uint8_t main = static_cast<uint8_t>((hb.custom_mode >> 16) & 0xFF);
  // MAV_MODE_FLAG: custom mode enabled; stabilized in every mode we fly; guided/auto as PX4 says.
  hb.base_mode = 1 | 16;
  if (main == 4) {  // PX4 AUTO: auto, guided
    hb.base_mode |= 4 | 8;
  } else if (main == 6) {  // OFFBOARD: guided
    hb.base_mode |= 8;
  } else if (main == 2 || main == 3) {  // ALTCTL, POSCTL: manual input
    hb.base_mode |= 64;
  }
  if (modes_.armed()) {
    hb.base_mode |= 128;
  }
  hb.system_status = modes_.armed() ? 4 : 3;  // MAV_STATE_ACTIVE / STANDBY
  hb.mavlink_version = 3;
  if (link != nullptr) {
    send(*link, hb);
  } else {
    sendAll(hb);
  }
}

void MavlinkServer::sendAutopilotVersion(Link& link) {
  AutopilotVersion v;
  v.capabilities = kCapMavlink2 | kCapParamEncodeBytewise | kCapCommandInt | kCapMissionInt |
                   kCapSetPositionTargetLocalNed | kCapSetAttitudeTarget;
  v.flight_sw_version = (1u << 24) | (15u << 16) | 0xFFu;  // reported as PX4 v1.15 (release)
  v.vendor_id = 0;
  v.product_id = 0;
  v.uid = 0x46554c4c41435431ull;  // "FULLACT1"
  send(link, v);
}

void MavlinkServer::sendProtocolVersion(Link& link) {
  ProtocolVersion p;
  p.version = 200;
  p.min_version = 100;
  p.max_version = 200;
  send(link, p);
}

void MavlinkServer::sendHome(Link* link) {
  mavlink::HomePosition h;
  const Vec3 home = modes_.home();
  double lat = 0, lon = 0, alt = 0;
  origin_.toGlobal(home, lat, lon, alt);
  h.latitude = static_cast<int32_t>(std::llround(lat * 1e7));
  h.longitude = static_cast<int32_t>(std::llround(lon * 1e7));
  h.altitude = static_cast<int32_t>(std::llround(alt * 1e3));
  h.x = home.x();
  h.y = home.y();
  h.z = home.z();
  h.q = {1.f, 0.f, 0.f, 0.f};
  h.approach_x = kNaN;
  h.approach_y = kNaN;
  h.approach_z = kNaN;
  h.time_usec = vehicle_.timeUs();
  if (link != nullptr) {
    send(*link, h);
  } else {
    sendAll(h);
  }
}

void MavlinkServer::sendTelemetry(double t) {
  const sim::State& s = vehicle_.simulator().state();
  const auto ms = static_cast<uint32_t>(std::llround(t * 1e3));
  if (t >= next_1hz_) {
    next_1hz_ = t + 1.0;
    sendHeartbeat(nullptr);
    SysStatus ss;
    // MAV_SYS_STATUS_SENSOR: gyro, accel, mag, baro, GPS, rate/attitude/altitude/position control,
    // motor outputs: all present, enabled and healthy in the simulation.
    const uint32_t sensors =
        0x1 | 0x2 | 0x4 | 0x8 | 0x20 | 0x400 | 0x800 | 0x2000 | 0x4000 | 0x8000;
    ss.onboard_control_sensors_present = sensors;
    ss.onboard_control_sensors_enabled = sensors;
    ss.onboard_control_sensors_health = sensors;
    ss.voltage_battery = 16000;
    ss.current_battery = -1;
    ss.battery_remaining = 100;
    sendAll(ss);
    ExtendedSysState es;
    es.landed_state = modes_.landedState();
    sendAll(es);
    sendHome(nullptr);
    MissionCurrent mc;
    const int cur = modes_.missionCurrent();
    mc.seq = static_cast<uint16_t>(cur < 0 ? 0 : cur);
    mc.total = static_cast<uint16_t>(mission_items_.size());
    mc.mission_state =
        mission_items_.empty() ? 1 : (cur < 0 ? 2 : 3);  // NO_MISSION/NOT_STARTED/ACTIVE
    sendAll(mc);
  }
  if (t >= next_50hz_) {
    next_50hz_ = t + 0.02;
    const Quat q = s.attitude.cast<float>();
    const Vec3 e = eulerFromQuat(q);
    const Vec3 w = s.rates.cast<float>();
    Attitude a;
    a.time_boot_ms = ms;
    a.roll = e.x();
    a.pitch = e.y();
    a.yaw = e.z();
    a.rollspeed = w.x();
    a.pitchspeed = w.y();
    a.yawspeed = w.z();
    sendAll(a);
    AttitudeQuaternion aq;
    aq.time_boot_ms = ms;
    aq.q1 = q.w();
    aq.q2 = q.x();
    aq.q3 = q.y();
    aq.q4 = q.z();
    aq.rollspeed = w.x();
    aq.pitchspeed = w.y();
    aq.yawspeed = w.z();
    sendAll(aq);
    LocalPositionNed lp;
    lp.time_boot_ms = ms;
    lp.x = static_cast<float>(s.position.x());
    lp.y = static_cast<float>(s.position.y());
    lp.z = static_cast<float>(s.position.z());
    lp.vx = static_cast<float>(s.velocity.x());
    lp.vy = static_cast<float>(s.velocity.y());
    lp.vz = static_cast<float>(s.velocity.z());
    sendAll(lp);
  }
  if (t >= next_10hz_) {
    next_10hz_ = t + 0.1;
    GlobalPositionInt g;
    double lat = 0, lon = 0, alt = 0;
    origin_.toGlobal(s.position.cast<float>(), lat, lon, alt);
    g.time_boot_ms = ms;
    g.lat = static_cast<int32_t>(std::llround(lat * 1e7));
    g.lon = static_cast<int32_t>(std::llround(lon * 1e7));
    g.alt = static_cast<int32_t>(std::llround(alt * 1e3));
    g.relative_alt = static_cast<int32_t>(std::llround((modes_.home().z() - s.position.z()) * 1e3));
    g.vx = static_cast<int16_t>(std::lround(s.velocity.x() * 100.0));
    g.vy = static_cast<int16_t>(std::lround(s.velocity.y() * 100.0));
    g.vz = static_cast<int16_t>(std::lround(s.velocity.z() * 100.0));
    const double yaw_deg =
        static_cast<double>(rad2deg(eulerFromQuat(s.attitude.cast<float>()).z()));
    g.hdg = static_cast<uint16_t>(std::lround(std::fmod(yaw_deg + 360.0, 360.0) * 100.0) % 36000);
    sendAll(g);
  }
}

// ---- parameters ---------------------------------------------------------------------------------
void MavlinkServer::sendParam(Link* link, size_t index) {
  const ParamMeta& meta = kParamMeta[index];
  const auto id = static_cast<ParamId>(index);
  ParamValue pv;
  setText(pv.param_id, meta.name);
  if (meta.type == ParamType::Int32) {
    // PX4's bytewise encoding: the int's bytes in the float field, never converted.
    const int32_t v = vehicle_.parameters().getInt(id);
    std::memcpy(&pv.param_value, &v, sizeof(v));
    pv.param_type = kParamInt32;
  } else {
    pv.param_value = vehicle_.parameters().getFloat(id);
    pv.param_type = kParamReal32;
  }
  pv.param_count = static_cast<uint16_t>(kParamCount);
  pv.param_index = static_cast<uint16_t>(index);
  if (link != nullptr) {
    send(*link, pv);
  } else {
    sendAll(pv);
  }
}

void MavlinkServer::handleParamSet(Link& link, const ParamSet& m) {
  const std::string name = textOf(m.param_id);
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    statusText(kSevWarning, "PARAM_SET " + name + ": unknown parameter");
    return;  // PX4 does not answer an unknown name either
  }
  const size_t index = paramIndex(id);
  float value = m.param_value;
  if (paramMeta(id).type == ParamType::Int32 && m.param_type != kParamReal32) {
    int32_t v = 0;
    std::memcpy(&v, &m.param_value, sizeof(v));
    value = static_cast<float>(v);
  }
  ParameterStore trial = vehicle_.parameters();
  Result r = trial.set(id, value);
  if (r) {
    r = FlightController::checkParameters(trial);
  }
  if (!r) {
    sendParam(&link, index);  // the value in force
    statusText(kSevWarning, name + " refused: " + r.message);
    return;
  }
  if (!vehicle_.parameters().set(id, value)) {
    sendParam(&link, index);
    return;
  }
  std::string why;
  if (!writer_.parameterChanged(name, static_cast<double>(value), vehicle_.timeUs(), why)) {
    error_ = why;
  }
  sendParam(nullptr, index);
  // A strategy switch is reported when the controller flies it (watchEvents), not here.
}

// ---- commands -----------------------------------------------------------------------------------
bool MavlinkServer::requestMessage(Link& link, uint32_t id) {
  switch (id) {
    case AutopilotVersion::kId: sendAutopilotVersion(link); return true;
    case ProtocolVersion::kId: sendProtocolVersion(link); return true;
    case mavlink::HomePosition::kId: sendHome(&link); return true;
    case Heartbeat::kId: sendHeartbeat(&link); return true;
    default: return false;
  }
}

void MavlinkServer::handleCommand(Link& link, uint16_t command, const float (&p)[7], int32_t x,
                                  int32_t y, bool is_int, uint8_t frame) {
  auto answer = [&](const LinkResult& r) {
    if (!r.ok) {
      statusText(kSevWarning, r.why);
    }
    ack(link, command, r.ok ? kAccepted : kTemporarilyRejected);
  };
  // Latitude and longitude: COMMAND_INT carries degE7 in x / y, COMMAND_LONG degrees in param5/6.
  const double lat = is_int ? static_cast<double>(x) * 1e-7 : static_cast<double>(p[4]);
  const double lon = is_int ? static_cast<double>(y) * 1e-7 : static_cast<double>(p[5]);
  const bool has_latlon =
      is_int ? (x != 0 || y != 0) : (std::isfinite(p[4]) && std::isfinite(p[5]));
  switch (command) {
    case 400: {  // MAV_CMD_COMPONENT_ARM_DISARM
      const bool force = std::fabs(p[1] - 21196.f) < 0.5f;
      answer(p[0] > 0.5f ? modes_.arm() : modes_.disarm(force));
      return;
    }
    case 22: {  // MAV_CMD_NAV_TAKEOFF: param7 altitude AMSL
      float above_home = kNaN;
      if (std::isfinite(p[6])) {
        const double home_amsl = origin_.alt_m - static_cast<double>(modes_.home().z());
        above_home = static_cast<float>(static_cast<double>(p[6]) - home_amsl);
        if (above_home <= 0.f) {
          above_home = kNaN;  // a ground station's 0: the default altitude
        }
      }
      answer(modes_.takeoff(above_home));
      return;
    }
    case 21:  // MAV_CMD_NAV_LAND
      answer(modes_.land());
      return;
    case 20:  // MAV_CMD_NAV_RETURN_TO_LAUNCH
      answer(modes_.returnToLaunch());
      return;
    case 176: {  // MAV_CMD_DO_SET_MODE: param1 base mode, param2 main, param3 sub
      if ((static_cast<int>(p[0]) & 1) == 0) {
        ack(link, command, kUnsupported);  // only PX4 custom modes
        return;
      }
      const auto main = static_cast<uint8_t>(std::lround(p[1]));
      const auto sub = static_cast<uint8_t>(std::lround(std::isfinite(p[2]) ? p[2] : 0.f));
      answer(modes_.setMode(static_cast<uint32_t>(main) << 16 | static_cast<uint32_t>(sub) << 24));
      return;
    }
    case 192: {  // MAV_CMD_DO_REPOSITION: param4 yaw [deg], lat/lon, param7/z altitude AMSL
      Vec3 target(kNaN, kNaN, kNaN);
      if (has_latlon) {
        const Vec3 l = origin_.toLocal(lat, lon, origin_.alt_m);
        target.x() = l.x();
        target.y() = l.y();
      }
      if (std::isfinite(p[6])) {
        // COMMAND_INT in a relative-altitude frame: above home; otherwise AMSL.
        const bool relative = is_int && (frame == 3 || frame == 6);
        const double amsl =
            static_cast<double>(p[6]) +
            (relative ? origin_.alt_m - static_cast<double>(modes_.home().z()) : 0.0);
        target.z() = static_cast<float>(origin_.alt_m - amsl);
      }
      const float yaw = std::isfinite(p[3]) ? deg2rad(p[3]) : kNaN;
      answer(modes_.reposition(target, yaw));
      return;
    }
    case 512:  // MAV_CMD_REQUEST_MESSAGE
      ack(link, command,
          requestMessage(link, static_cast<uint32_t>(std::lround(p[0]))) ? kAccepted : kDenied);
      return;
    case 520:  // MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES (legacy)
      ack(link, command, kAccepted);
      sendAutopilotVersion(link);
      return;
    case 519:  // MAV_CMD_REQUEST_PROTOCOL_VERSION (legacy)
      ack(link, command, kAccepted);
      sendProtocolVersion(link);
      return;
    default: ack(link, command, kUnsupported); return;
  }
}

// ---- missions -----------------------------------------------------------------------------------
void MavlinkServer::sendMissionRequest(Link& link) {
  MissionRequestInt r;
  r.target_system = 255;
  r.target_component = 0;
  r.seq = link.upload_next;
  r.mission_type = 0;
  send(link, r);
}

void MavlinkServer::finishUpload(Link& link) {
  link.uploading = false;
  MissionAck a;
  a.target_system = 255;
  a.mission_type = 0;
  std::vector<LocalMissionItem> local;
  for (const MissionItemInt& it : link.upload_items) {
    LocalMissionItem li;
    li.command = it.command;
    li.yaw = std::isfinite(it.param4) ? deg2rad(it.param4) : kNaN;
    li.acceptance_radius = it.command == 16 ? it.param2 : 0.f;
    li.hold_time = it.command == 16 && std::isfinite(it.param1) ? it.param1 : 0.f;
    switch (it.frame) {
      case 0:    // MAV_FRAME_GLOBAL (AMSL)
      case 5:    // GLOBAL_INT
      case 3:    // GLOBAL_RELATIVE_ALT
      case 6: {  // GLOBAL_RELATIVE_ALT_INT
        const bool relative = it.frame == 3 || it.frame == 6;
        const double home_amsl = origin_.alt_m - static_cast<double>(modes_.home().z());
        const double alt = static_cast<double>(it.z) + (relative ? home_amsl : 0.0);
        const bool has_latlon = it.x != 0 || it.y != 0;
        li.position = origin_.toLocal(it.x * 1e-7, it.y * 1e-7, alt);
        if (!has_latlon) {
          li.position.x() = kNaN;
          li.position.y() = kNaN;
        }
        break;
      }
      case 1:  // MAV_FRAME_LOCAL_NED: x, y in 1e-4 m
        li.position =
            Vec3(static_cast<float>(it.x) * 1e-4f, static_cast<float>(it.y) * 1e-4f, it.z);
        break;
      default:
        a.type = kMissionUnsupportedFrame;
        send(link, a);
        statusText(kSevWarning, "mission refused: frame " + std::to_string(it.frame));
        return;
    }
    local.push_back(li);
  }
  const LinkResult r = modes_.setMission(local);
  if (!r.ok) {
    a.type = kMissionUnsupported;
    send(link, a);
    statusText(kSevWarning, r.why);
    return;
  }
  mission_items_ = link.upload_items;
  a.type = kMissionAccepted;
  send(link, a);
  statusText(kSevInfo, "mission uploaded: " + std::to_string(local.size()) + " items");
}

void MavlinkServer::handleMission(Link& link, const Frame& frame, double t) {
  MissionCount count;
  MissionRequestList list;
  MissionRequestInt req;
  MissionItemInt item;
  MissionClearAll clear;
  if (decode(frame, count)) {
    MissionAck a;
    a.target_system = frame.sysid;
    a.mission_type = count.mission_type;
    if (count.mission_type != 0) {
      a.type = count.count == 0 ? kMissionAccepted : kMissionUnsupported;  // no fence / rally
      send(link, a);
      return;
    }
    if (count.count == 0) {
      modes_.clearMission();
      mission_items_.clear();
      a.type = kMissionAccepted;
      send(link, a);
      return;
    }
    link.uploading = true;
    link.upload_count = count.count;
    link.upload_next = 0;
    link.upload_last_t = t;
    link.upload_items.clear();
    sendMissionRequest(link);
  } else if (decode(frame, item)) {
    if (!link.uploading || item.mission_type != 0) {
      return;
    }
    if (item.seq != link.upload_next) {
      if (item.seq > link.upload_next) {
        MissionAck a;
        a.type = kMissionInvalidSequence;
        send(link, a);
        link.uploading = false;
      }
      return;  // a repeat of one we have
    }
    link.upload_items.push_back(item);
    link.upload_last_t = t;
    ++link.upload_next;
    if (link.upload_next == link.upload_count) {
      finishUpload(link);
    } else {
      sendMissionRequest(link);
    }
  } else if (decode(frame, list)) {
    MissionCount c;
    c.target_system = frame.sysid;
    c.mission_type = list.mission_type;
    c.count = static_cast<uint16_t>(list.mission_type == 0 ? mission_items_.size() : 0);
    send(link, c);
  } else if (decode(frame, req)) {
    if (req.mission_type != 0 || req.seq >= mission_items_.size()) {
      MissionAck a;
      a.type = kMissionError;
      a.mission_type = req.mission_type;
      send(link, a);
      return;
    }
    MissionItemInt out = mission_items_[req.seq];
    out.target_system = frame.sysid;
    out.target_component = frame.compid;
    out.current = static_cast<uint8_t>(modes_.missionCurrent() == static_cast<int>(req.seq));
    send(link, out);
  } else if (decode(frame, clear)) {
    MissionAck a;
    a.mission_type = clear.mission_type;
    if (clear.mission_type == 0 || clear.mission_type == 255) {
      modes_.clearMission();
      mission_items_.clear();
    }
    a.type = kMissionAccepted;
    send(link, a);
  }
}

// ---- dispatch -----------------------------------------------------------------------------------
void MavlinkServer::handle(Link& link, const Frame& frame, double t) {
  switch (frame.msgid) {
    case ParamRequestList::kId: {
      ParamRequestList m;
      (void)decode(frame, m);
      if (m.target_system != kSysId && m.target_system != 0) {
        return;
      }
      link.param_queue.clear();
      for (size_t i = 0; i < kParamCount; ++i) {
        link.param_queue.push_back(static_cast<uint16_t>(i));
      }
      link.param_next = 0;
      return;
    }
    case ParamRequestRead::kId: {
      ParamRequestRead m;
      (void)decode(frame, m);
      if (m.target_system != kSysId && m.target_system != 0) {
        return;
      }
      if (m.param_index >= 0 && static_cast<size_t>(m.param_index) < kParamCount) {
        sendParam(&link, static_cast<size_t>(m.param_index));
        return;
      }
      ParamId id;
      if (findParam(textOf(m.param_id).c_str(), &id)) {
        sendParam(&link, paramIndex(id));
      }
      return;
    }
    case ParamSet::kId: {
      ParamSet m;
      (void)decode(frame, m);
      if (m.target_system == kSysId || m.target_system == 0) {
        handleParamSet(link, m);
      }
      return;
    }
    case CommandLong::kId: {
      CommandLong m;
      (void)decode(frame, m);
      if (m.target_system != kSysId && m.target_system != 0) {
        return;
      }
      const float p[7] = {m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7};
      handleCommand(link, m.command, p, 0, 0, false, 0);
      return;
    }
    case CommandInt::kId: {
      CommandInt m;
      (void)decode(frame, m);
      if (m.target_system != kSysId && m.target_system != 0) {
        return;
      }
      const float p[7] = {m.param1, m.param2, m.param3, m.param4, kNaN, kNaN, m.z};
      handleCommand(link, m.command, p, m.x, m.y, true, m.frame);
      return;
    }
    case SetMode::kId: {
      SetMode m;
      (void)decode(frame, m);
      if (m.target_system == kSysId && (m.base_mode & 1) != 0) {
        const LinkResult r = modes_.setMode(m.custom_mode);  // no ACK for SET_MODE
        if (!r.ok) {
          statusText(kSevWarning, r.why);
        }
      }
      return;
    }
    case SetPositionTargetLocalNed::kId: {
      SetPositionTargetLocalNed m;
      (void)decode(frame, m);
      if (m.target_system != kSysId || m.coordinate_frame != 1) {
        return;  // MAV_FRAME_LOCAL_NED only
      }
      const uint16_t ign = m.type_mask;
      auto pick = [ign](uint16_t bit, float v) { return (ign & bit) != 0 ? kNaN : floatOrNaN(v); };
      TrajectorySetpoint sp;
      sp.position = Vec3(pick(1, m.x), pick(2, m.y), pick(4, m.z));
      sp.velocity = Vec3(pick(8, m.vx), pick(16, m.vy), pick(32, m.vz));
      sp.acceleration = Vec3(pick(64, m.afx), pick(128, m.afy), pick(256, m.afz));
      sp.yaw = pick(1024, m.yaw);
      sp.yawspeed = pick(2048, m.yaw_rate);
      modes_.offboardSetpoint(sp, t);
      return;
    }
    case SetAttitudeTarget::kId: {
      SetAttitudeTarget m;
      (void)decode(frame, m);
      if (m.target_system != kSysId) {
        return;
      }
      if (vehicle_.parameters().getInt(ParamId::FA_ATT_MODE) != 5) {
        statusText(kSevWarning, "SET_ATTITUDE_TARGET needs FA_ATT_MODE 5 (full-pose): ignored");
        return;
      }
      if ((m.type_mask & 128) != 0) {
        return;  // attitude ignored: nothing we fly
      }
      // Full-pose: the attitude with the position held where the last offboard setpoint or the
      // vehicle is; the thrust comes from the position loop.
      TrajectorySetpoint sp;
      sp.position = modes_.offboardHoldPosition();
      sp.attitude = Quat(m.q[0], m.q[1], m.q[2], m.q[3]);
      sp.yaw = eulerFromQuat(sp.attitude.normalized()).z();
      modes_.offboardSetpoint(sp, t);
      return;
    }
    case ManualControl::kId: {
      ManualControl m;
      (void)decode(frame, m);
      if (m.target != kSysId) {
        return;
      }
      auto axis = [](int16_t v) {
        return v == INT16_MAX ? 0.f : clampf(static_cast<float>(v) / 1000.f, -1.f, 1.f);
      };
      // PX4: z in [0, 1000] is the throttle, 500 centred.
      const float throttle =
          m.z == INT16_MAX ? 0.f : clampf(static_cast<float>(m.z) / 500.f - 1.f, -1.f, 1.f);
      modes_.manualControl(axis(m.y), axis(m.x), axis(m.r), throttle, t);
      return;
    }
    case MissionCount::kId:
    case MissionItemInt::kId:
    case MissionRequestList::kId:
    case MissionRequestInt::kId:
    case MissionClearAll::kId: handleMission(link, frame, t); return;
    default: return;  // HEARTBEAT of the ground station, acks, ...: nothing to do
  }
}

void MavlinkServer::poll(double t) {
  t_ = t;
  std::array<uint8_t, 2048> buf{};
  for (Link& link : links_) {
    for (int datagrams = 0; datagrams < 64; ++datagrams) {
      const size_t n = link.udp->receive(buf.data(), buf.size());
      if (n == 0) {
        break;
      }
      link.parser.parse(buf.data(), n, [&](const Frame& f) { handle(link, f, t); });
    }
  }
  for (Link& link : links_) {
    link.udp->flush();  // answers go out at once
  }
}

void MavlinkServer::beforeControl(double t) {
  const int reached = modes_.update(t);
  if (reached >= 0) {
    MissionItemReached r;
    r.seq = static_cast<uint16_t>(reached);
    sendAll(r);
    std::string why;
    if (!writer_.waypointReached(static_cast<size_t>(reached), vehicle_.timeUs(), why)) {
      error_ = why;
    }
  }
}

void MavlinkServer::watchEvents(const FlightControllerOutput& out) {
  const auto strategy = static_cast<uint8_t>(out.attitude_sp.strategy);
  const bool guard = (out.attitude_sp.flags & kAttGuardActive) != 0;
  const bool setpoint_invalid = (out.flags & kFcSetpointInvalid) != 0;
  const bool param_rejected = (out.flags & kFcParamRejected) != 0;
  if (events_init_ && strategy != last_strategy_) {
    statusText(kSevInfo,
               std::string("Attitude strategy switched to ") + toString(out.attitude_sp.strategy));
  }
  if (events_init_ && guard != last_guard_) {
    statusText(guard ? kSevWarning : kSevInfo,
               guard ? "Attitude guard active: prescribed attitude giving way"
                     : "Attitude guard released");
  }
  if (events_init_ && setpoint_invalid && !last_setpoint_invalid_) {
    statusText(kSevCritical, "Failsafe: setpoint refused, holding position");
  }
  if (events_init_ && out.failsafe != last_failsafe_) {
    statusText(out.failsafe != FailsafeReason::None ? kSevCritical : kSevInfo,
               out.failsafe != FailsafeReason::None
                   ? std::string("Failsafe: ") + toString(out.failsafe) + ", holding, then landing"
                   : std::string("Failsafe cleared"));
  }
  if (events_init_ && param_rejected && !last_param_rejected_) {
    statusText(kSevWarning, std::string("Parameters refused: ") + out.param_message);
  }
  events_init_ = true;
  last_strategy_ = strategy;
  last_guard_ = guard;
  last_setpoint_invalid_ = setpoint_invalid;
  last_param_rejected_ = param_rejected;
  last_failsafe_ = out.failsafe;
}

void MavlinkServer::afterControl(double t, const FlightControllerOutput& out) {
  watchEvents(out);
  sendTelemetry(t);
  // The parameter stream: two per millisecond on each link (PX4 streams them at the link's rate).
  for (Link& link : links_) {
    for (int k = 0; k < 2 && link.param_next < link.param_queue.size(); ++k) {
      sendParam(&link, link.param_queue[link.param_next++]);
    }
    // A mission upload the ground station stopped answering: ask again, give up after 5 s.
    if (link.uploading && t - link.upload_last_t > 0.5) {
      if (t - link.upload_last_t > 5.0) {
        link.uploading = false;
        MissionAck a;
        a.type = kMissionError;
        send(link, a);
      } else if (std::fmod(t - link.upload_last_t, 0.5) < 0.0011) {
        sendMissionRequest(link);
      }
    }
    link.udp->flush();
  }
}

}  // namespace fullact::sitl
