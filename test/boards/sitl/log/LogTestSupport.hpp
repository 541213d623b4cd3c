// Shared by the flight-log tests: synthetic samples, a CSV reader, and the table that says which
// CSV column each ULog field element must equal.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "log/FlightLog.hpp"

namespace log_test {

using fullact::sitl::LogSample;

// A sample whose every field varies with i, so a swapped or shifted field shows up.
inline LogSample synthetic(int i) {
  LogSample s;
  const double t = 0.01 * i;
  s.time_us = static_cast<uint64_t>(i) * 10000u;
  s.flying = i >= 5;
  s.position = {std::sin(t), 2.0 * std::cos(t), -1.0 - 0.1 * i};
  s.velocity = {std::cos(t), -2.0 * std::sin(t), -0.1};
  // A unit quaternion with roll, pitch and yaw all changing.
  const double r = 0.2 * std::sin(3 * t), p = 0.15 * std::cos(2 * t), y = 0.5 * t;
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2),
               sp = std::sin(p / 2), cy = std::cos(y / 2), sy = std::sin(y / 2);
  s.q = {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
         cr * cp * sy - sr * sp * cy};
  s.rates = {0.1 * i, -0.2 * i, 0.05};
  s.q_sp = {s.q[0], -s.q[1], s.q[2], -s.q[3]};
  s.roll_sp = -r;
  s.pitch_sp = p;
  s.yaw_sp = -y;
  s.thrust_sp_body = {0.01 * i, -0.02, -0.5 - 0.001 * i};
  s.torque_sp = {1e-3 * i, -2e-3 * i, 3e-4};
  s.motor_count = 6;
  for (int m = 0; m < 6; ++m) {
    s.motors[static_cast<size_t>(m)] = 0.1 * m + 0.001 * i;
  }
  s.att_strategy = i % 6;
  s.thr_strategy = i % 3;
  s.tilt = 0.01 * i;
  s.tilt_dir = -0.02 * i;
  s.tilt_sp = 0.03 * i;
  s.lat_bounded = (i % 2) == 0;
  s.saturated = (i % 5) == 0;
  s.lat_thrust = 0.004 * i;
  s.f_des = {0.1, -0.2 * t, -0.5};
  if (i % 4 != 0) {  // every 4th sample has no position setpoint (NaN = not controlled)
    s.pos_sp = {1.0, 2.0 + t, -3.0};
    s.pos_sp_yaw = 0.25;
  }
  s.waypoint_index = i / 10;
  s.wind = {3.0 + t, -1.0, 0.2};
  s.contact_force = {-t, 0.0, 1e-4 * i};
  return s;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, size_t> index;
  double value(size_t row, const std::string& col) const {
    const std::string& s = rows.at(row).at(index.at(col));
    return s == "nan" ? std::nan("") : std::stod(s);
  }
};

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    out.push_back(cell);
  }
  return out;
}

inline Csv readCsv(const std::string& path) {
  Csv c;
  std::ifstream f(path);
  std::string line;
  if (std::getline(f, line)) {
    c.header = split(line);
    for (size_t i = 0; i < c.header.size(); ++i) {
      c.index[c.header[i]] = i;
    }
  }
  while (std::getline(f, line)) {
    c.rows.push_back(split(line));
  }
  return c;
}

inline std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A fresh directory under the system temp dir, removed when the test process exits.
inline std::string tempDir(const std::string& name) {
  struct Cleanup {
    std::vector<std::filesystem::path> dirs;
    ~Cleanup() {
      for (const auto& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static Cleanup cleanup;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fullact_log_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cleanup.dirs.push_back(dir);
  return dir.string();
}

// One element of a ULog field and the CSV column it must equal ("" for a constant check).
struct FieldMap {
  const char* topic;
  const char* field;
  int element;
  const char* column;
};

inline const std::vector<FieldMap>& fieldMap() {
  static const std::vector<FieldMap> m = {
      {"vehicle_local_position", "timestamp", 0, "time_us"},
      {"vehicle_local_position", "timestamp_sample", 0, "time_us"},
      {"vehicle_local_position", "x", 0, "x"},
      {"vehicle_local_position", "y", 0, "y"},
      {"vehicle_local_position", "z", 0, "z"},
      {"vehicle_local_position", "vx", 0, "vx"},
      {"vehicle_local_position", "vy", 0, "vy"},
      {"vehicle_local_position", "vz", 0, "vz"},
      {"vehicle_local_position", "heading", 0, "yaw"},
      {"vehicle_attitude", "timestamp", 0, "time_us"},
      {"vehicle_attitude", "q", 0, "qw"},
      {"vehicle_attitude", "q", 1, "qx"},
      {"vehicle_attitude", "q", 2, "qy"},
      {"vehicle_attitude", "q", 3, "qz"},
      {"vehicle_angular_velocity", "xyz", 0, "rollspeed"},
      {"vehicle_angular_velocity", "xyz", 1, "pitchspeed"},
      {"vehicle_angular_velocity", "xyz", 2, "yawspeed"},
      {"vehicle_attitude_setpoint", "timestamp", 0, "time_us"},
      {"vehicle_attitude_setpoint", "roll_body", 0, "roll_sp"},
      {"vehicle_attitude_setpoint", "pitch_body", 0, "pitch_sp"},
      {"vehicle_attitude_setpoint", "yaw_body", 0, "yaw_sp"},
      {"vehicle_attitude_setpoint", "q_d", 0, "qd_w"},
      {"vehicle_attitude_setpoint", "q_d", 1, "qd_x"},
      {"vehicle_attitude_setpoint", "q_d", 2, "qd_y"},
      {"vehicle_attitude_setpoint", "q_d", 3, "qd_z"},
      {"vehicle_attitude_setpoint", "thrust_body", 0, "thrust_sp_x"},
      {"vehicle_attitude_setpoint", "thrust_body", 1, "thrust_sp_y"},
      {"vehicle_attitude_setpoint", "thrust_body", 2, "thrust_sp_z"},
      {"vehicle_thrust_setpoint", "xyz", 0, "thrust_sp_x"},
      {"vehicle_thrust_setpoint", "xyz", 1, "thrust_sp_y"},
      {"vehicle_thrust_setpoint", "xyz", 2, "thrust_sp_z"},
      {"vehicle_torque_setpoint", "xyz", 0, "torque_sp_x"},
      {"vehicle_torque_setpoint", "xyz", 1, "torque_sp_y"},
      {"vehicle_torque_setpoint", "xyz", 2, "torque_sp_z"},
      {"actuator_motors", "control", 0, "motor_0"},
      {"actuator_motors", "control", 1, "motor_1"},
      {"actuator_motors", "control", 2, "motor_2"},
      {"actuator_motors", "control", 3, "motor_3"},
      {"actuator_motors", "control", 4, "motor_4"},
      {"actuator_motors", "control", 5, "motor_5"},
      {"actuator_motors", "control", 6, "motor_6"},
      {"actuator_motors", "control", 11, "motor_11"},
      {"vehicle_local_position_setpoint", "x", 0, "pos_sp_x"},
      {"vehicle_local_position_setpoint", "y", 0, "pos_sp_y"},
      {"vehicle_local_position_setpoint", "z", 0, "pos_sp_z"},
      {"vehicle_local_position_setpoint", "yaw", 0, "pos_sp_yaw"},
      {"fullact_status", "timestamp", 0, "time_us"},
      {"fullact_status", "attitude_strategy", 0, "att_mode"},
      {"fullact_status", "thrust_strategy", 0, "thr_mode"},
      {"fullact_status", "tilt", 0, "tilt"},
      {"fullact_status", "tilt_direction", 0, "tilt_dir"},
      {"fullact_status", "tilt_setpoint", 0, "tilt_sp"},
      {"fullact_status", "lateral_thrust_bounded", 0, "lat_bounded"},
      {"fullact_status", "saturated", 0, "saturated"},
      {"fullact_status", "lateral_thrust", 0, "lat_thrust"},
      {"fullact_status", "f_des", 0, "f_des_x"},
      {"fullact_status", "f_des", 1, "f_des_y"},
      {"fullact_status", "f_des", 2, "f_des_z"},
      {"fullact_status", "waypoint_index", 0, "wp_index"},
      {"fullact_sim", "wind", 0, "wind_x"},
      {"fullact_sim", "wind", 1, "wind_y"},
      {"fullact_sim", "wind", 2, "wind_z"},
      {"fullact_sim", "contact_force", 0, "contact_fx"},
      {"fullact_sim", "contact_force", 1, "contact_fy"},
      {"fullact_sim", "contact_force", 2, "contact_fz"},
  };
  return m;
}

// The topics and their fields in file order (PX4 names), as docs/logs.md lists them.
inline const std::map<std::string, std::vector<std::string>>& expectedFields() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"vehicle_local_position",
       {"timestamp", "timestamp_sample", "x", "y", "z", "vx", "vy", "vz", "heading", "xy_valid",
        "z_valid", "v_xy_valid", "v_z_valid"}},
      {"vehicle_attitude", {"timestamp", "timestamp_sample", "q"}},
      {"vehicle_angular_velocity", {"timestamp", "timestamp_sample", "xyz"}},
      {"vehicle_attitude_setpoint",
       {"timestamp", "roll_body", "pitch_body", "yaw_body", "q_d", "thrust_body"}},
      {"vehicle_thrust_setpoint", {"timestamp", "timestamp_sample", "xyz"}},
      {"vehicle_torque_setpoint", {"timestamp", "timestamp_sample", "xyz"}},
      {"actuator_motors", {"timestamp", "timestamp_sample", "control", "reversible_flags"}},
      {"vehicle_local_position_setpoint", {"timestamp", "x", "y", "z", "yaw"}},
      {"fullact_status",
       {"timestamp", "f_des", "tilt", "tilt_direction", "tilt_setpoint", "lateral_thrust",
        "waypoint_index", "attitude_strategy", "thrust_strategy", "lateral_thrust_bounded",
        "saturated"}},
      {"fullact_sim", {"timestamp", "wind", "contact_force"}},
      {"fullact_envelope", {"timestamp", "guard_deviation", "guard_active", "push_limited"}},
  };
  return m;
}

// The CSV holds doubles at 9 significant digits, the ULog float32: equal within float rounding.
inline bool closeAsFloat(double ulog, double csv) {
  if (std::isnan(csv) || std::isnan(ulog)) {
    return std::isnan(csv) && std::isnan(ulog);
  }
  return std::fabs(ulog - csv) <= 1e-6 * std::fmax(1.0, std::fabs(csv));
}

// Writes the standard synthetic log (n samples, two parameters, one change, two strings) to dir.
inline bool writeSyntheticLog(const std::string& dir, int n, std::string& error) {
  fullact::sitl::FlightLog log;
  fullact::sitl::FlightLogOptions o;
  o.csv_path = dir + "/log.csv";
  o.ulog_path = dir + "/log.ulg";
  o.start_time_us = 0;
  o.info = {{"sys_name", "FullAct SITL test"}, {"ver_sw", "test"}};
  o.parameters = {{"FA_ATT_MODE", true, 2}, {"FA_TILT_ANG", false, 7.5}};
  if (!log.open(o, error)) {
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!log.write(synthetic(i), error)) {
      return false;
    }
    if (i == n / 2) {
      if (!log.parameterChanged({"FA_ATT_MODE", true, 3}, error) ||
          !log.message(fullact::sitl::UlogLevel::Info, synthetic(i).time_us, "FA_ATT_MODE -> 3",
                       error)) {
        return false;
      }
    }
  }
  if (!log.message(fullact::sitl::UlogLevel::Notice, synthetic(n - 1).time_us, "end", error)) {
    return false;
  }
  return log.close(error);
}

}  // namespace log_test
