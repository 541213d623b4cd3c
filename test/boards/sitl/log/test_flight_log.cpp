// FlightLog (CSV + ULog) and Summary: the ULog read back with the test's own reader equals the CSV,
// both files are byte-deterministic, bad input is refused, summary numbers are hand-computed.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "LogTestSupport.hpp"
#include "UlogReader.hpp"
#include "log/FlightLog.hpp"
#include "log/Summary.hpp"

using namespace fullact::sitl;
using log_test::synthetic;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::array<double, 4> quatFromEuler(double r, double p, double y) {
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2),
               sp = std::sin(p / 2), cy = std::cos(y / 2), sy = std::sin(y / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

}  // namespace

TEST(FlightLog, CsvHeaderAndRows) {
  const std::string dir = log_test::tempDir("csv");
  std::string err;
  ASSERT_TRUE(log_test::writeSyntheticLog(dir, 50, err)) << err;
  const log_test::Csv csv = log_test::readCsv(dir + "/log.csv");
  EXPECT_EQ(csv.header, FlightLog::csvColumns());
  ASSERT_EQ(csv.rows.size(), 50u);
  for (const auto& row : csv.rows) {
    EXPECT_EQ(row.size(), csv.header.size());
  }
  // Hand-checked cells of sample 7: t = 0.07 s, flying, x = sin(0.07).
  EXPECT_EQ(csv.rows[7][csv.index.at("time_us")], "70000");
  EXPECT_EQ(csv.rows[7][csv.index.at("t_s")], "0.07");
  EXPECT_EQ(csv.rows[7][csv.index.at("flying")], "1");
  EXPECT_EQ(csv.rows[4][csv.index.at("flying")], "0");
  EXPECT_NEAR(csv.value(7, "x"), std::sin(0.07), 1e-9);
  EXPECT_EQ(csv.rows[7][csv.index.at("motor_6")], "nan");   // motor_count = 6
  EXPECT_EQ(csv.rows[8][csv.index.at("pos_sp_x")], "nan");  // every 4th has no setpoint
  EXPECT_EQ(csv.rows[7][csv.index.at("att_mode")], "1");
  EXPECT_EQ(csv.rows[7][csv.index.at("wp_index")], "0");
  EXPECT_EQ(csv.rows[12][csv.index.at("wp_index")], "1");
  // Euler angles of the vehicle are derived from q: sample 7 has roll 0.2 sin(0.21).
  EXPECT_NEAR(csv.value(7, "roll"), 0.2 * std::sin(0.21), 1e-8);
  EXPECT_NEAR(csv.value(7, "pitch"), 0.15 * std::cos(0.14), 1e-8);
  EXPECT_NEAR(csv.value(7, "yaw"), 0.5 * 0.07, 1e-8);
}

TEST(FlightLog, CsvNumberFormatting) {
  LogSample s;
  s.velocity = {-0.0, 1e-12, 123456789.0};
  s.rates = {std::nan(""), -std::nan(""), -std::numeric_limits<double>::infinity()};
  s.waypoint_index = -1;
  const std::string row = FlightLog::csvRow(s);
  const auto cells = log_test::split(row);
  const auto cols = FlightLog::csvColumns();
  auto cell = [&](const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == name) return cells.at(i);
    }
    return std::string("?");
  };
  EXPECT_EQ(cell("vx"), "0");  // no "-0"
  EXPECT_EQ(cell("vy"), "1e-12");
  EXPECT_EQ(cell("vz"), "123456789");
  EXPECT_EQ(cell("rollspeed"), "nan");
  EXPECT_EQ(cell("pitchspeed"), "nan");  // sign of NaN dropped
  EXPECT_EQ(cell("yawspeed"), "-inf");
  EXPECT_EQ(cell("wp_index"), "-1");
  EXPECT_EQ(cells.size(), cols.size());
}

TEST(FlightLog, UlogMatchesCsvThroughIndependentReader) {
  const std::string dir = log_test::tempDir("ulog");
  std::string err;
  const int n = 60;
  ASSERT_TRUE(log_test::writeSyntheticLog(dir, n, err)) << err;
  ulog_test::File f;
  ASSERT_TRUE(ulog_test::parse(ulog_test::readBytes(dir + "/log.ulg"), f, err)) << err;
  EXPECT_EQ(f.version, 1);

  // Topics and field names, in order.
  for (const auto& [topic, fields] : log_test::expectedFields()) {
    ASSERT_TRUE(f.formats.count(topic)) << topic;
    std::vector<std::string> names;
    for (const auto& fd : f.formats.at(topic).fields) {
      names.push_back(fd.name);
    }
    EXPECT_EQ(names, fields) << topic;
    EXPECT_EQ(f.data[topic].size(), static_cast<size_t>(n)) << topic;
  }
  EXPECT_EQ(f.formats.size(), log_test::expectedFields().size());
  EXPECT_EQ(f.formats.at("actuator_motors").fields[2].count, 12);
  EXPECT_EQ(f.formats.at("vehicle_attitude").fields[2].type, "float");

  // Every mapped element equals its CSV column.
  const log_test::Csv csv = log_test::readCsv(dir + "/log.csv");
  for (const auto& m : log_test::fieldMap()) {
    const auto& rows = f.data.at(m.topic);
    for (size_t i = 0; i < rows.size(); ++i) {
      const double u = rows[i].values.at(m.field).at(static_cast<size_t>(m.element));
      const double c = csv.value(i, m.column);
      ASSERT_TRUE(log_test::closeAsFloat(u, c))
          << m.topic << "." << m.field << "[" << m.element << "] row " << i << ": " << u << " vs "
          << m.column << " " << c;
    }
  }
  // Timestamps non-decreasing in every topic.
  for (const auto& [topic, rows] : f.data) {
    for (size_t i = 1; i < rows.size(); ++i) {
      EXPECT_GE(rows[i].timestamp, rows[i - 1].timestamp) << topic;
    }
  }

  // Info, initial parameters in the definitions, the change in the data section, strings.
  EXPECT_EQ(f.info.at("sys_name"), "FullAct SITL test");
  EXPECT_EQ(f.info.at("ver_hw"), "SITL");  // default filled in
  EXPECT_EQ(f.info.at("ver_sw"), "test");
  ASSERT_EQ(f.params.size(), 3u);
  EXPECT_EQ(f.params[0].first, "FA_ATT_MODE");
  EXPECT_EQ(f.params[0].second.type, "int32_t");
  EXPECT_EQ(f.params[0].second.value, 2);
  EXPECT_FALSE(f.params[0].second.in_data_section);
  EXPECT_EQ(f.params[1].second.type, "float");
  EXPECT_EQ(f.params[1].second.value, 7.5);
  EXPECT_EQ(f.params[2].first, "FA_ATT_MODE");
  EXPECT_EQ(f.params[2].second.value, 3);
  EXPECT_TRUE(f.params[2].second.in_data_section);
  // After sample n/2 = 30: 31 samples of 11 topics each were written before it.
  EXPECT_EQ(f.params[2].second.data_rows_before, 31u * 11u);
  ASSERT_EQ(f.strings.size(), 2u);
  EXPECT_EQ(f.strings[0].text, "FA_ATT_MODE -> 3");
  EXPECT_EQ(f.strings[0].level, '6');
  EXPECT_EQ(f.strings[0].timestamp, 300000u);
  EXPECT_EQ(f.strings[1].level, '5');
}

// The file reuses a column's text while its value repeats: every row must still be the row of its
// own sample, through values that repeat, change sign of zero or of NaN, and come back.
TEST(FlightLog, RepeatedValuesGiveTheSameTextAsFreshRows) {
  const std::string dir = log_test::tempDir("csv_cells");
  FlightLogOptions o;
  o.csv_path = dir + "/log.csv";
  std::string err;
  FlightLog log;
  ASSERT_TRUE(log.open(o, err)) << err;
  const double values[] = {0.0, -0.0, 1.5, 1.5, std::nan(""), -std::nan(""), 1.5, 1e300, 3.0};
  std::string expected;
  for (const std::string& name : FlightLog::csvColumns()) {
    expected += (expected.empty() ? "" : ",") + name;
  }
  expected += "\n";
  std::mt19937 rng(7);
  for (int i = 0; i < 400; ++i) {
    LogSample s = synthetic(i / 3);  // each sample three times: whole rows repeat too
    s.time_us = static_cast<uint64_t>(i) * 1000u;
    s.velocity[1] = values[rng() % 9];
    s.tilt = values[rng() % 9];
    s.thrust_sp_body[2] = values[rng() % 9];
    s.waypoint_index = static_cast<int>(rng() % 3) - 1;
    ASSERT_TRUE(log.write(s, err)) << err;
    expected += FlightLog::csvRow(s) + "\n";
  }
  ASSERT_TRUE(log.close(err)) << err;
  EXPECT_EQ(log_test::readText(o.csv_path), expected);
}

TEST(FlightLog, SameSamplesGiveByteIdenticalFiles) {
  const std::string a = log_test::tempDir("det_a");
  const std::string b = log_test::tempDir("det_b");
  std::string err;
  ASSERT_TRUE(log_test::writeSyntheticLog(a, 40, err)) << err;
  ASSERT_TRUE(log_test::writeSyntheticLog(b, 40, err)) << err;
  const std::string ua = log_test::readText(a + "/log.ulg");
  EXPECT_GT(ua.size(), 40u * 10u * 10u);
  EXPECT_EQ(ua, log_test::readText(b + "/log.ulg"));
  EXPECT_EQ(log_test::readText(a + "/log.csv"), log_test::readText(b + "/log.csv"));
  // A different sample changes the file (the comparison is not vacuous).
  const std::string c = log_test::tempDir("det_c");
  ASSERT_TRUE(log_test::writeSyntheticLog(c, 41, err)) << err;
  EXPECT_NE(ua, log_test::readText(c + "/log.ulg"));
}

TEST(FlightLog, RefusesBadInput) {
  const std::string dir = log_test::tempDir("bad");
  FlightLog log;
  std::string err;
  EXPECT_FALSE(log.write(synthetic(0), err));
  EXPECT_NE(err.find("not open"), std::string::npos);
  FlightLogOptions o;
  o.csv_path = dir + "/no/such/dir/log.csv";
  EXPECT_FALSE(log.open(o, err));
  EXPECT_NE(err.find("cannot create"), std::string::npos);
  EXPECT_FALSE(log.isOpen());

  o.csv_path = dir + "/log.csv";
  o.ulog_path = dir + "/log.ulg";
  ASSERT_TRUE(log.open(o, err)) << err;
  EXPECT_FALSE(log.open(o, err));
  ASSERT_TRUE(log.write(synthetic(3), err)) << err;
  EXPECT_FALSE(log.write(synthetic(2), err));  // time went backwards
  EXPECT_NE(err.find("before the previous"), std::string::npos) << err;
  LogSample s = synthetic(4);
  s.motor_count = 13;
  EXPECT_FALSE(log.write(s, err));
  EXPECT_NE(err.find("motor_count"), std::string::npos);
  s.motor_count = -1;
  EXPECT_FALSE(log.write(s, err));
  EXPECT_FALSE(log.parameterChanged({"BAD-NAME", false, 1}, err));
  EXPECT_FALSE(log.message(UlogLevel::Info, 1, std::string(70'000, 'x'), err));
  EXPECT_NE(err.find("too long"), std::string::npos) << err;
  EXPECT_EQ(log.sampleCount(), 1u);
  ASSERT_TRUE(log.close(err)) << err;
  // Refused samples left nothing behind: one CSV row, one row per topic.
  EXPECT_EQ(log_test::readCsv(dir + "/log.csv").rows.size(), 1u);
  ulog_test::File f;
  ASSERT_TRUE(ulog_test::parse(ulog_test::readBytes(dir + "/log.ulg"), f, err)) << err;
  EXPECT_EQ(f.data["vehicle_attitude"].size(), 1u);
  EXPECT_FALSE(log.close(err));
}

TEST(FlightLog, CsvOnlyAndUlogOnly) {
  const std::string dir = log_test::tempDir("one");
  std::string err;
  {
    FlightLog log;
    FlightLogOptions o;
    o.csv_path = dir + "/only.csv";
    ASSERT_TRUE(log.open(o, err)) << err;
    ASSERT_TRUE(log.write(synthetic(1), err)) << err;
    EXPECT_TRUE(log.parameterChanged({"X", false, 1}, err));  // nothing to write to: fine
    ASSERT_TRUE(log.close(err));
  }
  {
    FlightLog log;
    FlightLogOptions o;
    o.ulog_path = dir + "/only.ulg";
    ASSERT_TRUE(log.open(o, err)) << err;
    ASSERT_TRUE(log.write(synthetic(1), err)) << err;
    ASSERT_TRUE(log.close(err));
  }
  EXPECT_EQ(log_test::readCsv(dir + "/only.csv").rows.size(), 1u);
  ulog_test::File f;
  ASSERT_TRUE(ulog_test::parse(ulog_test::readBytes(dir + "/only.ulg"), f, err)) << err;
  EXPECT_EQ(f.info.at("sys_name"), "FullAct SITL");
}

// The CSV is written by its own thread (FlightLog.hpp): every row arrives, in order, however many
// batches and however the thread is scheduled, and the last partial batch too.
TEST(FlightLog, CsvThreadWritesEveryRowInOrder) {
  const std::string dir = log_test::tempDir("thread");
  for (const int n : {0, 1, 63, 64, 65, 3000}) {
    std::string err;
    FlightLog log;
    FlightLogOptions o;
    o.csv_path = dir + "/rows.csv";
    ASSERT_TRUE(log.open(o, err)) << err;
    std::string expected;
    for (int i = 0; i < n; ++i) {
      LogSample s = synthetic(i % 50);
      s.time_us = static_cast<uint64_t>(i) * 10'000u;
      ASSERT_TRUE(log.write(s, err)) << err;
      expected += FlightLog::csvRow(s) + '\n';
    }
    ASSERT_TRUE(log.close(err)) << err;
    const std::string text = log_test::readText(o.csv_path);
    ASSERT_GE(text.size(), expected.size());
    EXPECT_EQ(text.substr(text.size() - expected.size()), expected) << n << " rows";
    EXPECT_EQ(log_test::readCsv(o.csv_path).rows.size(), static_cast<size_t>(n));
  }
}

// The ULog's parameter changes and logged strings go to the writer thread with the samples: each
// lands exactly where it was written among the data rows, at batch boundaries (64 samples), before
// the first sample, back to back and after the last.
TEST(FlightLog, UlogEventsKeepTheirPlaceAmongTheSamples) {
  const std::string dir = log_test::tempDir("events");
  std::string err;
  FlightLog log;
  FlightLogOptions o;
  o.ulog_path = dir + "/events.ulg";
  ASSERT_TRUE(log.open(o, err)) << err;
  const int n = 300;
  const std::vector<int> at = {0, 1, 63, 64, 65, 127, 128, 129, 200, 200, 300};
  size_t next = 0;
  for (int i = 0; i <= n; ++i) {
    for (; next < at.size() && at[next] == i; ++next) {
      ASSERT_TRUE(log.parameterChanged({"MPC_XY_P", false, static_cast<double>(next)}, err)) << err;
      ASSERT_TRUE(log.message(UlogLevel::Info, static_cast<uint64_t>(i) * 10'000u,
                              "event " + std::to_string(next), err))
          << err;
    }
    if (i < n) {
      LogSample s = synthetic(i % 50);
      s.time_us = static_cast<uint64_t>(i) * 10'000u;
      ASSERT_TRUE(log.write(s, err)) << err;
    }
  }
  ASSERT_TRUE(log.close(err)) << err;
  ulog_test::File f;
  ASSERT_TRUE(ulog_test::parse(ulog_test::readBytes(o.ulog_path), f, err)) << err;
  ASSERT_EQ(f.params.size(), at.size());
  ASSERT_EQ(f.strings.size(), at.size());
  for (size_t k = 0; k < at.size(); ++k) {
    EXPECT_EQ(f.params[k].second.value, static_cast<double>(k));
    EXPECT_EQ(f.params[k].second.data_rows_before, static_cast<size_t>(at[k]) * 11u) << k;
    EXPECT_EQ(f.strings[k].text, "event " + std::to_string(k));
  }
  EXPECT_EQ(f.data["vehicle_attitude"].size(), static_cast<size_t>(n));
}

// A CSV that cannot grow (the process's file size limit, as a full disk): a later write() and
// close() say so with the file named, and no file is left. In a child process (the limit is the
// process's). CSV only: with a ULog the limit may stop the ULog first, which is reported where
// it happens.
[[noreturn]] void logBeyondTheFileSizeLimit(const std::string& dir) {
  std::signal(SIGXFSZ, SIG_IGN);  // the write then fails with EFBIG instead of a signal
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = 200'000;
  setrlimit(RLIMIT_FSIZE, &limit);
  FlightLog log;
  FlightLogOptions o;
  o.csv_path = dir + "/full.csv";
  std::string err;
  if (!log.open(o, err)) std::_Exit(2);
  int written = 0;
  for (; written < 100'000; ++written) {
    LogSample s = synthetic(written % 50);
    s.time_us = static_cast<uint64_t>(written) * 10'000u;
    if (!log.write(s, err)) break;
  }
  // About 700 bytes a row: the limit is near row 290; the thread's queue and the file's buffer
  // hold at most about 1200 rows more before the owner hears of it.
  const bool early = written < 3000;
  const bool named =
      err.find(o.csv_path) != std::string::npos && err.find("File too large") != std::string::npos;
  std::string close_err;
  const bool refused = !log.close(close_err) && !close_err.empty();
  namespace fs = std::filesystem;
  const bool gone = !fs::exists(o.csv_path) && !fs::exists(o.csv_path + ".part");
  std::_Exit(early && named && refused && gone ? 0 : 1);
}

TEST(FlightLog, ACsvWriteErrorStopsTheLogAndLeavesNoFile) {
  const std::string dir = log_test::tempDir("full");
  EXPECT_EXIT(logBeyondTheFileSizeLimit(dir), ::testing::ExitedWithCode(0), "");
}

TEST(Summary, HandComputedValues) {
  Summary sum;
  sum.setWaypointCount(2);
  LogSample s;
  s.time_us = 0;
  s.q = quatFromEuler(80 * kDeg, 0, 0);  // on the ground (not flying): ignored for angles
  s.pos_sp = {100, 100, 100};
  sum.add(s);

  s.flying = true;
  s.time_us = 1000000;
  s.q = quatFromEuler(10 * kDeg, 0, 0.3);
  s.position = {3, 4, 0};
  s.pos_sp = {0, 0, 0};  // error 5
  s.lat_thrust = 0.2;
  sum.add(s);

  s.time_us = 2000000;
  s.q = quatFromEuler(-30 * kDeg, 40 * kDeg, -1.0);  // tilt acos(cos30 cos40) = 48.44 deg
  s.position = {1, 1, -1};
  s.pos_sp = {1, 1, -1};  // error 0
  s.saturated = true;
  s.lat_thrust = 0.1;
  sum.add(s);

  s.time_us = 2500000;
  s.q = quatFromEuler(0, -20 * kDeg, 0);
  s.position = {7, 8, 9};
  s.pos_sp = {LogSample::kNaN, LogSample::kNaN, LogSample::kNaN};  // not counted in the error
  s.saturated = false;
  sum.add(s);

  EXPECT_TRUE(sum.waypointReached(0, 4.5));
  EXPECT_TRUE(sum.waypointReached(0, 6.0));  // later report ignored
  EXPECT_FALSE(sum.waypointReached(2, 1.0));
  sum.setWallTime(0.25);

  const double tilt = std::acos(std::cos(30 * kDeg) * std::cos(40 * kDeg)) / kDeg;
  EXPECT_NEAR(tilt, 48.44, 0.01);
  EXPECT_NEAR(sum.maxTiltDeg(), tilt, 1e-9);
  EXPECT_NEAR(sum.maxAbsRollDeg(), 30, 1e-9);
  EXPECT_NEAR(sum.maxAbsPitchDeg(), 40, 1e-9);
  EXPECT_NEAR(sum.rmsPosErr(), std::sqrt(25.0 / 2.0), 1e-12);
  EXPECT_NEAR(sum.saturationFraction(), 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(sum.maxLateralThrust(), 0.2);
  EXPECT_FALSE(sum.anyNonfinite());
  EXPECT_EQ(sum.flyingSamples(), 3u);
  EXPECT_DOUBLE_EQ(*sum.takeoffS(), 1.0);

  const auto j = sum.toJson({{"scenario", "x"}});
  std::vector<std::string> keys;
  for (const auto& kv : j.items()) {
    keys.push_back(kv.key());
  }
  const std::vector<std::string> expect_keys = {"max_tilt_deg",
                                                "max_abs_roll_deg",
                                                "max_abs_pitch_deg",
                                                "rms_pos_err_m",
                                                "waypoint_reached_s",
                                                "final_pos",
                                                "max_lateral_thrust",
                                                "saturation_fraction",
                                                "guard_fraction",
                                                "guard_max_deviation_deg",
                                                "push_limited_fraction",
                                                "any_nonfinite",
                                                "sim_time_s",
                                                "wall_time_s",
                                                "takeoff_s",
                                                "samples",
                                                "flying_samples",
                                                "outcome",
                                                "outcome_s",
                                                "outcome_reason",
                                                "att_modes_flown",
                                                "thr_modes_flown",
                                                "parameter_changes",
                                                "scenario"};
  EXPECT_EQ(keys, expect_keys);
  EXPECT_EQ(j["waypoint_reached_s"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["waypoint_reached_s"][0].get<double>(), 4.5);
  EXPECT_TRUE(j["waypoint_reached_s"][1].is_null());
  EXPECT_EQ(j["final_pos"], nlohmann::ordered_json::array({7.0, 8.0, 9.0}));
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(j["wall_time_s"].get<double>(), 0.25);
  EXPECT_EQ(j["samples"].get<int>(), 4);
  EXPECT_FALSE(j["any_nonfinite"].get<bool>());
}

TEST(Summary, NonfiniteAndNothingFlown) {
  Summary sum;
  LogSample s;
  s.pos_sp = {LogSample::kNaN, 0, 0};  // NaN setpoint = not controlled: still finite
  s.motor_count = 2;
  s.motors[5] = LogSample::kNaN;  // past motor_count: ignored
  sum.add(s);
  EXPECT_FALSE(sum.anyNonfinite());
  auto j = sum.toJson();
  EXPECT_TRUE(j["max_tilt_deg"].is_null());
  EXPECT_TRUE(j["rms_pos_err_m"].is_null());
  EXPECT_TRUE(j["saturation_fraction"].is_null());
  EXPECT_TRUE(j["waypoint_reached_s"].empty());

  // Each field set to NaN or inf alone trips the flag.
  const auto fields = std::vector<std::function<void(LogSample&, double)>>{
      [](LogSample& x, double v) { x.position[1] = v; },
      [](LogSample& x, double v) { x.velocity[2] = v; },
      [](LogSample& x, double v) { x.q[0] = v; },
      [](LogSample& x, double v) { x.rates[0] = v; },
      [](LogSample& x, double v) { x.q_sp[3] = v; },
      [](LogSample& x, double v) { x.thrust_sp_body[2] = v; },
      [](LogSample& x, double v) { x.torque_sp[1] = v; },
      [](LogSample& x, double v) { x.motors[1] = v; },
      [](LogSample& x, double v) { x.tilt = v; },
      [](LogSample& x, double v) { x.lat_thrust = v; },
      [](LogSample& x, double v) { x.f_des[0] = v; },
      [](LogSample& x, double v) { x.wind[2] = v; },
      [](LogSample& x, double v) { x.contact_force[0] = v; },
      [](LogSample& x, double v) { x.yaw_sp = v; },
  };
  for (size_t i = 0; i < fields.size(); ++i) {
    for (double bad : {LogSample::kNaN, std::numeric_limits<double>::infinity()}) {
      LogSample t;
      t.motor_count = 2;
      fields[i](t, bad);
      EXPECT_FALSE(sampleFinite(t)) << "field " << i;
    }
  }
  LogSample inf_sp;
  inf_sp.pos_sp[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(sampleFinite(inf_sp));
  s.flying = true;
  s.velocity[0] = LogSample::kNaN;
  sum.add(s);
  EXPECT_TRUE(sum.anyNonfinite());
  EXPECT_TRUE(sum.toJson()["any_nonfinite"].get<bool>());
}

TEST(Summary, WritesJsonFile) {
  const std::string dir = log_test::tempDir("sum");
  Summary sum;
  sum.setWaypointCount(1);
  std::string err;
  ASSERT_TRUE(sum.writeFile(dir + "/summary.json", err)) << err;
  const auto j = nlohmann::json::parse(log_test::readText(dir + "/summary.json"));
  EXPECT_TRUE(j.contains("max_lateral_thrust"));
  EXPECT_FALSE(sum.writeFile(dir + "/missing/summary.json", err));
  EXPECT_NE(err.find("cannot create"), std::string::npos);
  // Text that is not UTF-8 never makes the JSON writer throw: the byte is written as U+FFFD.
  nlohmann::ordered_json extra;
  extra["scenario"] = std::string("bad \xff name");
  ASSERT_TRUE(sum.writeFile(dir + "/bad.json", err, extra)) << err;
  const auto bad = nlohmann::json::parse(log_test::readText(dir + "/bad.json"));
  EXPECT_EQ(bad["scenario"].get<std::string>(), "bad \xef\xbf\xbd name");
}

TEST(EulerHelpers, MatchHandComputedAngles) {
  // Random attitudes away from the pitch singularity: the angles come back.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 5000; ++i) {
    const double r = 3.1 * u(rng), p = 1.5 * u(rng), y = 3.1 * u(rng);
    const auto q = quatFromEuler(r, p, y);
    const auto e = eulerZYX(q);
    ASSERT_NEAR(e[0], r, 1e-9);
    ASSERT_NEAR(e[1], p, 1e-9);
    ASSERT_NEAR(e[2], y, 1e-9);
    ASSERT_NEAR(tiltAngle(q), std::acos(std::cos(r) * std::cos(p)), 1e-7);
    // A scaled quaternion has the same tilt.
    const std::array<double, 4> q2 = {2 * q[0], 2 * q[1], 2 * q[2], 2 * q[3]};
    ASSERT_NEAR(tiltAngle(q2), tiltAngle(q), 1e-9);
  }
  // At pitch +90 deg roll is set to zero and the rotation goes into yaw.
  const auto e = eulerZYX(quatFromEuler(0.3, 90 * kDeg, 0.5));
  EXPECT_NEAR(e[0], 0, 1e-12);
  EXPECT_NEAR(e[1], 90 * kDeg, 1e-6);
  EXPECT_NEAR(e[2], 0.5 - 0.3, 1e-6);
}
