// Writes the MAVLink fuzz harness's seeds (fuzz_mavlink.cpp's input format: datagrams, each a
// 2-byte little-endian length and its bytes) into the folder given: short ground-station sessions
// built with the codec, so they stay valid when the message layouts change. The ctest
// fuzz_seeds_mavlink_current checks that test/fuzz/seeds/mavlink holds exactly what this writes.
//   make_mavlink_seeds DIR
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "Codec.hpp"

namespace {

using namespace fullact::mavlink;

class Session {
 public:
  template <class M>
  Session& add(const M& m) {
    std::array<uint8_t, kMaxFrameLen> frame{};
    const size_t n = encode(m, FrameHeader{255, 190, seq_++}, frame);  // QGroundControl's ids
    bytes_.push_back(static_cast<uint8_t>(n & 0xff));
    bytes_.push_back(static_cast<uint8_t>(n >> 8));
    bytes_.insert(bytes_.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(n));
    return *this;
  }
  bool write(const std::string& path) const {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      return false;
    }
    const bool ok = std::fwrite(bytes_.data(), 1, bytes_.size(), f) == bytes_.size();
    return std::fclose(f) == 0 && ok;
  }

 private:
  std::vector<uint8_t> bytes_;
  uint8_t seq_{0};
};

Heartbeat gcsHeartbeat() {
  Heartbeat h;
  h.type = 6;       // MAV_TYPE_GCS
  h.autopilot = 8;  // MAV_AUTOPILOT_INVALID
  h.mavlink_version = 3;
  return h;
}

CommandLong command(uint16_t id, float p1, float p2 = 0.f, float p7 = 0.f) {
  CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = id;
  c.param1 = p1;
  c.param2 = p2;
  c.param7 = p7;
  return c;
}

ParamSet paramSet(const char* name, float value) {
  ParamSet p;
  p.target_system = 1;
  p.target_component = 1;
  std::strncpy(p.param_id.data(), name, p.param_id.size());
  p.param_value = value;
  p.param_type = 9;  // MAV_PARAM_TYPE_REAL32
  return p;
}

MissionItemInt waypoint(uint16_t seq, uint16_t cmd, int32_t lat, int32_t lon, float alt) {
  MissionItemInt w;
  w.target_system = 1;
  w.target_component = 1;
  w.seq = seq;
  w.frame = 6;  // MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
  w.command = cmd;
  w.autocontinue = 1;
  w.x = lat;
  w.y = lon;
  w.z = alt;
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_mavlink_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  ParamRequestList list;
  list.target_system = 1;
  list.target_component = 1;
  ParamRequestRead read;
  read.target_system = 1;
  read.target_component = 1;
  read.param_index = 0;
  MissionCount count;
  count.target_system = 1;
  count.target_component = 1;
  count.count = 2;
  MissionRequestList mission_list;
  mission_list.target_system = 1;
  mission_list.target_component = 1;
  SetPositionTargetLocalNed offboard;
  offboard.target_system = 1;
  offboard.target_component = 1;
  offboard.coordinate_frame = 1;  // MAV_FRAME_LOCAL_NED
  offboard.type_mask = 0x0DF8;    // position and yaw only
  offboard.x = 2.f;
  offboard.z = -5.f;
  ManualControl sticks;
  sticks.target = 1;
  sticks.x = 500;
  sticks.z = 500;

  const float nan = std::nanf("");
  const bool ok =
      Session().add(gcsHeartbeat()).add(list).add(read).write(dir + "/parameters.bin") &&
      Session()
          .add(gcsHeartbeat())
          .add(command(400, 1.f))             // arm
          .add(command(22, 0.f, 0.f, 493.f))  // take off to 5 m over the SITL's home altitude
          .add(command(21, 0.f))              // land
          .write(dir + "/arm_takeoff_land.bin") &&
      Session()
          .add(paramSet("MPC_XY_VEL_MAX", nan))
          .add(paramSet("MC_ROLLRATE_P", 1e9f))
          .add(paramSet("FA_ATT_MODE", 3.f))
          .add(paramSet("NO_SUCH_PARAM", 1.f))
          .write(dir + "/param_set.bin") &&
      Session()
          .add(count)
          .add(waypoint(0, 22, 473977420, 85455940, 5.f))
          .add(waypoint(1, 16, 473977600, 85455940, 5.f))
          .add(mission_list)
          .add(command(300, 0.f))  // MAV_CMD_MISSION_START
          .write(dir + "/mission.bin") &&
      Session()
          .add(command(400, 1.f))
          .add(offboard)                // a setpoint first, as PX4 wants before offboard
          .add(command(176, 1.f, 6.f))  // DO_SET_MODE, custom main mode 6: offboard
          .add(offboard)
          .write(dir + "/offboard.bin") &&
      Session()
          .add(command(400, 1.f))
          .add(sticks)
          .add(command(176, 1.f, 3.f))  // position mode
          .add(sticks)
          .write(dir + "/manual.bin");
  if (!ok) {
    std::fprintf(stderr, "make_mavlink_seeds: cannot write into %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
