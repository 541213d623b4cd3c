// Closed-loop flights of the shipped scenarios through the same runner as fullact_sitl, with the
// outcomes the paper reports asserted (section 5), plus determinism and the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "SitlRunner.hpp"
#include "flights.hpp"
#include "fullact/parameters/Parameters.hpp"
#include "param_file.hpp"

using namespace fullact::sitl;
namespace fs = std::filesystem;

namespace {

using test::Flight;
using test::fly;
Scenario shipped(const std::string& name) { return test::shippedScenario(name); }
const ScenarioVariant* variant(const Scenario& sc, const std::string& label) {
  return test::variantOf(sc, label);
}

constexpr double kRadToDeg = 57.29577951308232;

double wrapDeg(double a) {
  a = std::fmod(a + 180.0, 360.0);
  return (a < 0 ? a + 360.0 : a) - 180.0;
}

std::array<double, 3> euler(const LogSample& s) { return eulerZYX(s.q); }

void expectAllReached(const Summary& s) {
  for (size_t i = 0; i < s.waypointReachedS().size(); ++i) {
    EXPECT_TRUE(s.waypointReachedS()[i].has_value()) << "waypoint " << i << " never reached";
  }
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace

// Scenario 1: the two waypoints with each attitude strategy (paper Fig. 7).
class PaperWaypoints : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Scenario sc = shipped("paper_waypoints");
    for (const char* label :
         {"full_tilt", "min_tilt", "zero_tilt", "fixed_tilt", "fixed_attitude"}) {
      flights()[label] = fly(sc, variant(sc, label));
    }
  }
  static std::map<std::string, Flight>& flights() {
    static std::map<std::string, Flight> f;
    return f;
  }
};

TEST_F(PaperWaypoints, EveryStrategyReachesBothWaypoints) {
  for (const auto& [label, f] : flights()) {
    SCOPED_TRACE(label);
    expectAllReached(f.result.summary);
    const auto& last = f.samples.back();
    EXPECT_NEAR(last.position[0], 2.0, 0.3);
    EXPECT_NEAR(last.position[1], 6.0, 0.3);
    EXPECT_NEAR(last.position[2], -3.0, 0.3);
  }
}

TEST_F(PaperWaypoints, ZeroTiltKeepsRollAndPitchNearZero) {
  const Summary& s = flights()["zero_tilt"].result.summary;
  EXPECT_LT(s.maxAbsRollDeg(), 1.0);
  EXPECT_LT(s.maxAbsPitchDeg(), 1.0);
}

TEST_F(PaperWaypoints, MinimumTiltTiltsLessThanFullTiltInTheSameDirection) {
  const Flight& full = flights()["full_tilt"];
  const Flight& min = flights()["min_tilt"];
  EXPECT_LT(min.result.summary.maxTiltDeg(), full.result.summary.maxTiltDeg());
  EXPECT_GT(full.result.summary.maxTiltDeg(), 3.0);  // the path really asks for tilt
  // Where both lean noticeably, they lean the same way.
  size_t both = 0, same = 0;
  for (size_t i = 0; i < std::min(full.samples.size(), min.samples.size()); ++i) {
    if (full.samples[i].tilt * kRadToDeg > 1.0 && min.samples[i].tilt * kRadToDeg > 1.0) {
      ++both;
      same += std::fabs(wrapDeg((full.samples[i].tilt_dir - min.samples[i].tilt_dir) * kRadToDeg)) <
              45.0;
    }
  }
  ASSERT_GT(both, 20u);
  EXPECT_GT(static_cast<double>(same) / static_cast<double>(both), 0.9);
}

TEST_F(PaperWaypoints, FixedTiltHoldsTiltWhileRollAndPitchFollowYaw) {
  const Flight& f = flights()["fixed_tilt"];
  double roll_min = 1e9, roll_max = -1e9;
  for (const auto& s : f.samples) {
    if (s.time_us < 3'000'000) {
      continue;  // bumpless switch into the fixed tilt at the start
    }
    EXPECT_NEAR(s.tilt * kRadToDeg, 5.0, 0.5) << "t = " << s.time_us * 1e-6;
    roll_min = std::min(roll_min, euler(s)[0]);
    roll_max = std::max(roll_max, euler(s)[0]);
  }
  // The yaw goes from 0 to 30 deg: with the tilt direction fixed, roll changes.
  EXPECT_GT((roll_max - roll_min) * kRadToDeg, 1.0);
}

TEST_F(PaperWaypoints, FixedAttitudeHoldsRollAndPitch) {
  for (const auto& s : flights()["fixed_attitude"].samples) {
    if (s.time_us < 3'000'000) {
      continue;
    }
    EXPECT_NEAR(euler(s)[0] * kRadToDeg, 3.0, 1.0);  // 0.7 deg transient at the 30 deg yaw step
    EXPECT_NEAR(euler(s)[1] * kRadToDeg, -3.0, 1.0);
  }
}

// Scenario 2: zero-tilt contact with a wall.
TEST(WallContact, ZeroTiltPushesWithoutTiltingAndLeaves) {
  const Flight f = fly(shipped("wall_contact"), nullptr);
  double max_force = 0.0, max_rp = 0.0;
  for (const auto& s : f.samples) {
    max_force = std::max(max_force, std::hypot(s.contact_force[0], s.contact_force[1]));
    const auto e = euler(s);
    if (s.flying) {
      max_rp = std::max({max_rp, std::fabs(e[0]) * kRadToDeg, std::fabs(e[1]) * kRadToDeg});
    }
  }
  EXPECT_GT(max_force, 5.0);  // it really pushed
  EXPECT_LT(max_rp, 1.5);     // and stayed level, the contact unmodelled
  const auto& wp = f.result.summary.waypointReachedS();
  ASSERT_EQ(wp.size(), 3u);
  EXPECT_TRUE(wp[0].has_value());
  EXPECT_TRUE(wp[2].has_value());  // left the wall again
  EXPECT_LT(f.samples.back().position[0], 2.0);
}

// Scenario 3: fixed-tilt 7.5 deg in strong gusty wind with aggressive yaw.
TEST(FixedTiltGusts, TiltStaysLockedRollAndPitchFollowYaw) {
  const Flight f = fly(shipped("fixed_tilt_gusts"), nullptr);
  double worst = 0.0;
  for (const auto& s : f.samples) {
    if (s.time_us > 3'000'000) {
      worst = std::max(worst, std::fabs(s.tilt * kRadToDeg - 7.5));
    }
  }
  EXPECT_LT(worst, 0.5);
  EXPECT_GT(f.result.summary.maxAbsRollDeg(), 5.0);
  EXPECT_GT(f.result.summary.maxAbsPitchDeg(), 5.0);
  expectAllReached(f.result.summary);
}

// Scenario 4: zero-tilt in gusts while flying around and turning aggressively.
TEST(ZeroTiltGusts, RollAndPitchStayNearZero) {
  const Flight f = fly(shipped("zero_tilt_gusts"), nullptr);
  EXPECT_LT(f.result.summary.maxAbsRollDeg(), 2.0);
  EXPECT_LT(f.result.summary.maxAbsPitchDeg(), 2.0);
  expectAllReached(f.result.summary);
}

// Scenario 5: thrust strategies against a demand beyond the lateral limit.
TEST(ThrustMethods, Method1KeepsAltitudeMethod2KeepsDirection) {
  const Scenario sc = shipped("thrust_methods");
  auto altitude_rms = [](const Flight& f) {
    double sum = 0.0;
    size_t n = 0;
    for (const auto& s : f.samples) {
      if (s.flying && s.waypoint_index == 0 && std::isfinite(s.pos_sp[2])) {
        // Altitude error against the straight line the position controller flies is not defined
        // for all strategies alike; the vertical velocity error is: climb as commanded or not.
        sum += (s.position[2] - s.pos_sp[2]) * (s.position[2] - s.pos_sp[2]);
        ++n;
      }
    }
    return n ? std::sqrt(sum / n) : 0.0;
  };
  const Flight rotate = fly(sc, variant(sc, "rotate_only"));
  const Flight m1 = fly(sc, variant(sc, "method1"));
  const Flight m2 = fly(sc, variant(sc, "method2"));
  // With the allocation users know (pseudo-inverse + clipping) the unbounded demand costs altitude.
  const Flight rotate_pinv = fly(sc, variant(sc, "rotate_only"), {{"CA_METHOD", 0}});
  const double e_rot = altitude_rms(rotate), e_m1 = altitude_rms(m1), e_m2 = altitude_rms(m2);
  const double e_pinv = altitude_rms(rotate_pinv);
  std::printf(
      "altitude rms error on the first leg: rotate %.3f m (pinv+clip %.3f m), method1 %.3f m, "
      "method2 %.3f m\n",
      e_rot, e_pinv, e_m1, e_m2);
  // Our allocation already protects body-z thrust, so rotate-only is close; Method 1 is still
  // better, and clearly so against clipping.
  EXPECT_LT(e_m1, e_rot);
  EXPECT_LT(e_m1, 0.9 * e_pinv);
  EXPECT_LT(m1.result.summary.saturationFraction(),
            0.5 * rotate.result.summary.saturationFraction());

  // Direction error: angle between the vehicle's acceleration (finite difference of the logged
  // velocity) and the commanded one, (F_des - F_hov) g / F_hov, where the command is above 1 m/s^2.
  fullact::ParameterStore airframe;
  ASSERT_TRUE(fullact::board::loadParamFile(airframe, sc.airframe).ok);
  const double hover = airframe.getFloat(fullact::ParamId::MPC_THR_HOVER);
  auto direction_error_deg = [hover](const Flight& f) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 1; i + 1 < f.samples.size(); ++i) {
      const LogSample& s = f.samples[i];
      if (s.waypoint_index != 0 || s.time_us < 200'000) continue;
      const double dt = (f.samples[i + 1].time_us - f.samples[i - 1].time_us) * 1e-6;
      double a[3], c[3], dot = 0, na = 0, nc = 0;
      for (int k = 0; k < 3; ++k) {
        a[k] = (f.samples[i + 1].velocity[k] - f.samples[i - 1].velocity[k]) / dt;
        c[k] = (s.f_des[k] + (k == 2 ? hover : 0.0)) * 9.80665 / hover;
        dot += a[k] * c[k];
        na += a[k] * a[k];
        nc += c[k] * c[k];
      }
      if (nc < 1.0 || na < 1e-12) continue;
      sum += std::acos(std::clamp(dot / std::sqrt(na * nc), -1.0, 1.0)) * kRadToDeg;
      ++n;
    }
    return n ? sum / n : 180.0;
  };
  const double d_rot = direction_error_deg(rotate), d_m1 = direction_error_deg(m1),
               d_m2 = direction_error_deg(m2);
  std::printf(
      "mean acceleration direction error: rotate %.1f deg, method1 %.1f deg, method2 %.1f deg\n",
      d_rot, d_m1, d_m2);
  EXPECT_LT(d_m2, 0.5 * d_m1);
  EXPECT_LT(d_m2, 0.5 * d_rot);
  // Clipping keeps lateral thrust by giving up vertical thrust where the lateral limit is low. The
  // first leg heads 26.6 deg (yaw 0), near the worst direction 0 deg (20.7 N at hover; clipping
  // then loses 3.6-4.6 N of vertical thrust), the return leg 206.6 deg, near a vertex (22.2 N, none
  // lost). So clipping climbs late on the first leg (its altitude error above) and reaches the
  // first waypoint last of all, later than Method 1 by more than Method 1's whole first leg.
  const auto& clip_reached = rotate_pinv.result.summary.waypointReachedS();
  ASSERT_TRUE(clip_reached[0].has_value());
  for (const Flight* f : {&rotate, &m1, &m2}) {
    ASSERT_TRUE(f->result.summary.waypointReachedS()[0].has_value());
    EXPECT_GT(*clip_reached[0], *f->result.summary.waypointReachedS()[0]);
  }
  EXPECT_GT(*clip_reached[0], 2.0 * *m1.result.summary.waypointReachedS()[0]);
  expectAllReached(m1.result.summary);
  expectAllReached(m2.result.summary);
  for (const Flight* f : {&m1, &m2}) {
    bool bounded = false;
    for (const auto& s : f->samples) {
      bounded = bounded || s.lat_bounded;
    }
    EXPECT_TRUE(bounded) << "the scenario must push beyond the lateral limit";
  }
}

TEST(SitlDeterminism, SameSeedSameBytesOtherSeedOtherBytes) {
  const Scenario sc = shipped("zero_tilt_gusts");
  const fs::path dir = fs::path(::testing::TempDir()) / "fullact_determinism";
  auto run = [&](const std::string& sub, uint64_t seed) {
    RunOptions opt;
    opt.out_dir = (dir / sub).string();
    opt.seed = seed;
    Scenario shortened = sc;
    shortened.duration_s = 8.0;
    const RunResult r = runScenario(shortened, nullptr, opt);
    EXPECT_TRUE(r.ok) << r.error;
  };
  run("a", 7);
  run("b", 7);
  run("c", 8);
  for (const char* file : {"flight.csv", "flight.ulg"}) {
    const std::string a = readFile((dir / "a" / file).string());
    ASSERT_GT(a.size(), 1000u);
    EXPECT_EQ(a, readFile((dir / "b" / file).string())) << file;
    EXPECT_NE(a, readFile((dir / "c" / file).string())) << file;
  }
  // summary.json too, but for the wall-clock time.
  auto summary = [&](const char* sub) {
    std::string s = readFile((dir / sub / "summary.json").string());
    const size_t at = s.find("\"wall_time_s\"");
    const size_t end = s.find('\n', at);
    EXPECT_NE(at, std::string::npos);
    return s.erase(at, end - at);
  };
  EXPECT_EQ(summary("a"), summary("b"));
  EXPECT_NE(summary("a"), summary("c"));
}

TEST(SitlCommandLine, RejectsBadInputBeforeFlying) {
  const std::string bin = FULLACT_SITL_BIN;
  const fs::path dir = fs::path(::testing::TempDir()) / "fullact_cli";
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "name: bad\nduration_s: -3\n";
  auto status = [](const std::string& cmd) {
    const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  EXPECT_EQ(status(bin + " --scenario " + bad.string() + " --out " + (dir / "o1").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "o1"));
  EXPECT_EQ(status(bin + " --set NOT_A_PARAM=1 --out " + (dir / "o2").string()), 2);
  EXPECT_EQ(status(bin + " --set FA_ATT_MODE=9 --out " + (dir / "o3").string()), 2);
  EXPECT_EQ(status(bin + " --set FA_ATT_MODE --out " + (dir / "o4").string()), 2);
}

TEST(SitlCommandLine, DefaultRunWritesLogsAndSummary) {
  const fs::path dir = fs::path(::testing::TempDir()) / "fullact_cli_default";
  const std::string cmd = std::string(FULLACT_SITL_BIN) + " --quiet --set FA_ATT_MODE=2 --out " +
                          dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* file : {"flight.csv", "flight.ulg", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const std::string summary = readFile((dir / "summary.json").string());
  for (const char* key : {"max_tilt_deg", "max_abs_roll_deg", "max_abs_pitch_deg", "rms_pos_err_m",
                          "waypoint_reached_s", "final_pos", "max_lateral_thrust",
                          "saturation_fraction", "any_nonfinite", "sim_time_s", "wall_time_s"}) {
    EXPECT_NE(summary.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
}
