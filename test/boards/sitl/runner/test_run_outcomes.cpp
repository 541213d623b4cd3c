// How a SITL run ends and what it reports: a crash or a divergence stops the flight with the time
// and an error, a parameter change the controller refuses or defers is not logged as applied, the
// command line refuses bad seeds and non-files, and the outputs are complete or absent (an
// interrupted run finishes its files, a failing disk leaves none).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <thread>

#include "SitlRunner.hpp"
#include "boards/sitl/log/UlogReader.hpp"

using namespace fullact::sitl;
namespace fs = std::filesystem;

namespace {

const std::string kScenarios = std::string(FULLACT_SOURCE_DIR) + "/boards/sitl/scenarios";

Scenario scenario(const std::string& text) {
  Scenario sc;
  std::string error;
  EXPECT_TRUE(
      parseScenario(text, "t.yaml", kScenarios, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR)))
      << error;
  return sc;
}

struct Flight {
  RunResult result;
  std::vector<LogSample> samples;
  std::vector<std::string> warnings;
};

Flight fly(const Scenario& sc, const std::string& out_dir = "") {
  Flight f;
  RunOptions opt;
  opt.out_dir = out_dir;
  opt.on_sample = [&f](const LogSample& s) { f.samples.push_back(s); };
  opt.on_warning = [&f](const std::string& w) { f.warnings.push_back(w); };
  f.result = runScenario(sc, nullptr, opt);
  return f;
}

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("fullact_outcomes_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

nlohmann::json summaryOf(const fs::path& dir) {
  return nlohmann::json::parse(readFile(dir / "summary.json"));
}

ulog_test::File ulogOf(const fs::path& dir) {
  ulog_test::File f;
  std::string err;
  const std::string bytes = readFile(dir / "flight.ulg");
  EXPECT_TRUE(ulog_test::parse(std::vector<uint8_t>(bytes.begin(), bytes.end()), f, err)) << err;
  return f;
}

int exitStatus(const std::string& command) {
  const int rc = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const std::string kHexaInAir =
    "airframe: ../../airframes/paper_hexa.params\n"
    "initial: {position: [0, 0, -5], in_air: true}\n";

}  // namespace

// A torque of 1000 N m (in range) spins the vehicle faster than the model integrates: the run
// stops there with an error, nothing non-finite or beyond the limit is logged, the summary says
// "diverged" and when (it used to fly on through 865 rows of NaN and report success).
TEST(RunOutcome, DivergenceStopsTheRunWithAnError) {
  const fs::path dir = freshDir("diverge");
  const Flight f = fly(scenario("name: diverge\nduration_s: 15\n" + kHexaInAir +
                                "external_forces:\n"
                                "  - {start_s: 2, duration_s: 5, torque_nm: [0, 0, 1000]}\n"),
                       dir.string());
  EXPECT_FALSE(f.result.ok);
  EXPECT_EQ(f.result.error.rfind("diverged at 2.", 0), 0u) << f.result.error;
  EXPECT_NE(f.result.error.find("more than the 1 ms step integrates"), std::string::npos);
  EXPECT_TRUE(f.result.files_complete);
  EXPECT_EQ(f.result.summary.outcome(), RunOutcome::Diverged);
  ASSERT_FALSE(f.samples.empty());
  EXPECT_LT(f.samples.back().time_us, 3'000'000u);
  for (const LogSample& s : f.samples) {
    ASSERT_TRUE(sampleFinite(s)) << s.time_us;
    EXPECT_LE(std::fabs(s.rates[2]), SitlVehicle::kMaxBodyRate);
  }
  const nlohmann::json j = summaryOf(dir);
  EXPECT_EQ(j["outcome"], "diverged");
  EXPECT_NEAR(j["outcome_s"].get<double>(), *f.result.summary.outcomeS(), 1e-12);
  EXPECT_FALSE(j["any_nonfinite"].get<bool>());
  EXPECT_TRUE(j["complete"].get<bool>());
}

// A quad that loses a rotor falls and hits the ground at 8.8 m/s: a crash, with its time, the last
// sample at the impact, a critical ULog message (it used to be reported as flown).
TEST(RunOutcome, AHardTouchdownIsACrash) {
  const fs::path dir = freshDir("crash");
  const Flight f = fly(scenario("name: crash\nduration_s: 15\n"
                                "airframe: ../../airframes/quad_x.params\n"
                                "initial: {position: [0, 0, -5], in_air: true}\n"
                                "failures: [{rotor: 0, time_s: 2}]\n"),
                       dir.string());
  EXPECT_FALSE(f.result.ok);
  EXPECT_EQ(f.result.summary.outcome(), RunOutcome::Crashed);
  const std::string& e = f.result.error;
  EXPECT_EQ(e.rfind("crashed at 3.1", 0), 0u) << e;
  EXPECT_NE(e.find("touchdown at 8.8"), std::string::npos) << e;
  ASSERT_TRUE(f.result.summary.outcomeS().has_value());
  const double t_crash = *f.result.summary.outcomeS();
  EXPECT_NEAR(f.samples.back().time_us * 1e-6, t_crash, 1e-3);  // the flight ends at the impact
  const ulog_test::File u = ulogOf(dir);
  ASSERT_FALSE(u.strings.empty());
  EXPECT_EQ(u.strings.back().level, '2');  // critical
  EXPECT_EQ(u.strings.back().text, e);
  EXPECT_EQ(summaryOf(dir)["outcome"], "crashed");
}

// A tumbling vehicle meeting the ground upside down is a crash even when slow; the ground model
// used to level it and let it take off again.
TEST(RunOutcome, UpsideDownNearTheGroundIsACrash) {
  const Flight f =
      fly(scenario("name: flip\nduration_s: 3\n"
                   "airframe: ../../airframes/paper_hexa.params\n"
                   "initial: {position: [0, 0, -0.25], in_air: true}\n"
                   "external_forces:\n"
                   "  - {start_s: 0, duration_s: 0.1, torque_nm: [100, 0, 0]}\n"));
  EXPECT_EQ(f.result.summary.outcome(), RunOutcome::Crashed);
  EXPECT_NE(f.result.error.find("tilted 9"), std::string::npos) << f.result.error;
  EXPECT_LT(*f.result.summary.outcomeS(), 0.2);
}

// A hop that lands normally is no crash: the limits leave ordinary flights alone.
TEST(RunOutcome, ANormalLandingIsNoCrash) {
  const Flight f =
      fly(scenario("name: hop\nduration_s: 20\n"
                   "airframe: ../../airframes/paper_hexa.params\n"
                   "takeoff_alt_m: 2\nland_at_end: true\n"
                   "waypoints: {points: [[0, 0, -2, 0]], hold_s: 1}\n"));
  EXPECT_TRUE(f.result.ok) << f.result.error;
  EXPECT_EQ(f.result.summary.outcome(), RunOutcome::Flown);
  EXPECT_FALSE(f.samples.back().flying);  // landed and disarmed
}

// MPC_THR_HOVER below MPC_THR_MIN: the controller would refuse the set, so the change is not made;
// the ULog keeps the value in force and says why, and the summary lists it (the ULog used to say
// 0.1 was set while the controller flew on with the old value).
TEST(RunOutcome, ARefusedParameterChangeIsNotLoggedAsApplied) {
  const fs::path dir = freshDir("refused");
  const Scenario sc = scenario("name: refused\nduration_s: 4\n" + kHexaInAir +
                               "parameter_changes:\n"
                               "  - {time_s: 1, name: MPC_THR_HOVER, value: 0.1}\n"
                               "  - {time_s: 2, name: MPC_XY_P, value: 1.25}\n");
  const Flight f = fly(sc, dir.string());
  ASSERT_TRUE(f.result.ok) << f.result.error;
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_EQ(f.warnings[0].rfind("t.yaml:6: MPC_THR_HOVER -> 0.1 refused (MPC_THR_HOVER: ", 0), 0u)
      << f.warnings[0];
  const auto& changes = f.result.summary.parameterChanges();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].result, "refused");
  EXPECT_FLOAT_EQ(static_cast<float>(changes[0].in_force), 0.5316f);  // the airframe's hover
  EXPECT_EQ(changes[1].result, "applied");
  EXPECT_FLOAT_EQ(static_cast<float>(changes[1].in_force), 1.25f);
  const ulog_test::File u = ulogOf(dir);
  int hover_params = 0;
  bool xy_changed = false;
  for (const auto& [name, p] : u.params) {
    if (name == "MPC_THR_HOVER") {
      ++hover_params;
      EXPECT_FLOAT_EQ(static_cast<float>(p.value), 0.5316f);
    }
    xy_changed = xy_changed || (name == "MPC_XY_P" && p.in_data_section && p.value == 1.25);
  }
  EXPECT_EQ(hover_params, 1);  // the initial set only
  EXPECT_TRUE(xy_changed);
  bool warned = false;
  for (const auto& s : u.strings) {
    warned = warned || (s.level == '4' && s.text == f.warnings[0]);
  }
  EXPECT_TRUE(warned);
  const nlohmann::json j = summaryOf(dir)["parameter_changes"];
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["result"], "refused");
  EXPECT_EQ(j[0]["name"], "MPC_THR_HOVER");
}

// A geometry change in flight waits for the next disarm: deferred (not logged as applied), then
// logged when the landed vehicle disarms and the controller takes it.
TEST(RunOutcome, AGeometryChangeInFlightIsDeferredToTheDisarm) {
  const fs::path dir = freshDir("deferred");
  const Flight f = fly(scenario("name: deferred\nduration_s: 20\n"
                                "airframe: ../../airframes/paper_hexa.params\n"
                                "takeoff_alt_m: 2\nland_at_end: true\n"
                                "waypoints: {points: [[0, 0, -2, 0]], hold_s: 1}\n"
                                "parameter_changes:\n"
                                "  - {time_s: 2, name: CA_ROTOR0_KM, value: -0.04}\n"),
                       dir.string());
  ASSERT_TRUE(f.result.ok) << f.result.error;
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("CA_ROTOR0_KM -> -0.04 deferred to the next disarm"),
            std::string::npos)
      << f.warnings[0];
  const auto& changes = f.result.summary.parameterChanges();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].result, "deferred");
  EXPECT_FLOAT_EQ(static_cast<float>(changes[0].in_force), -0.05f);  // the airframe's
  EXPECT_EQ(changes[1].result, "applied");
  EXPECT_EQ(changes[1].reason, "at disarm");
  EXPECT_GT(changes[1].time_s, changes[0].time_s);
  // In the ULog the new value appears once, at the disarm, after the vehicle stopped flying.
  const ulog_test::File u = ulogOf(dir);
  int in_data = 0;
  for (const auto& [name, p] : u.params) {
    if (name == "CA_ROTOR0_KM" && p.in_data_section) {
      ++in_data;
      EXPECT_FLOAT_EQ(static_cast<float>(p.value), -0.04f);
    }
  }
  EXPECT_EQ(in_data, 1);
}

// The body frame of external_forces applies to torques (it used to be ignored: `ned` and `body`
// flew byte-identical flights) and to forces (it used to be refused without a line).
TEST(RunOutcome, ExternalWrenchFramesBothApply) {
  auto flight = [](const std::string& what, const std::string& frame) {
    const Flight f =
        fly(scenario("name: frames\nduration_s: 3\n"
                     "airframe: ../../airframes/paper_hexa.params\n"
                     "initial: {position: [0, 0, -5], in_air: true, yaw_deg: 90}\n"
                     "external_forces:\n"
                     "  - {start_s: 1, duration_s: 1, " +
                     what + ": [4, 0, 0], frame: " + frame + "}\n"));
    EXPECT_TRUE(f.result.ok) << f.result.error;
    return f;
  };
  // Heading East, a force along body x pushes East; along NED x, North.
  const Flight fb = flight("force_n", "body");
  const Flight fn = flight("force_n", "ned");
  const LogSample& b = fb.samples[150];  // 0.5 s into the push
  const LogSample& n = fn.samples[150];
  EXPECT_GT(b.position[1], 0.005);
  EXPECT_LT(std::fabs(b.position[0]), 0.5 * b.position[1]);
  EXPECT_GT(n.position[0], 0.005);
  EXPECT_LT(std::fabs(n.position[1]), 0.5 * n.position[0]);
  // A torque about NED x (North) on a vehicle heading East is a torque about body -y: it pitches.
  const Flight tb = flight("torque_nm", "body");
  const Flight tn = flight("torque_nm", "ned");
  double roll_b = 0, pitch_b = 0, roll_n = 0, pitch_n = 0;
  for (size_t i = 100; i < 200; ++i) {
    roll_b = std::max(roll_b, std::fabs(tb.samples[i].rates[0]));
    pitch_b = std::max(pitch_b, std::fabs(tb.samples[i].rates[1]));
    roll_n = std::max(roll_n, std::fabs(tn.samples[i].rates[0]));
    pitch_n = std::max(pitch_n, std::fabs(tn.samples[i].rates[1]));
  }
  EXPECT_GT(roll_b, 3.0 * pitch_b);
  EXPECT_GT(pitch_n, 3.0 * roll_n);
}

// An underactuated quad flies full-tilt whatever FA_ATT_MODE says: the summary reports both.
TEST(RunOutcome, SummaryReportsTheStrategyFlown) {
  const fs::path dir = freshDir("flown");
  const Flight f = fly(scenario("name: quad\nduration_s: 1\n"
                                "airframe: ../../airframes/quad_x.params\n"
                                "initial: {position: [0, 0, -5], in_air: true}\n"
                                "parameters: {FA_ATT_MODE: 2}\n"),
                       dir.string());
  ASSERT_TRUE(f.result.ok) << f.result.error;
  EXPECT_EQ(f.result.summary.attitudeStrategiesFlown(), std::vector<int>{0});
  // summary.json says both: the strategy asked for (FA_ATT_MODE, zero-tilt) and the one the
  // underactuated quad flew (full-tilt).
  const nlohmann::json j = summaryOf(dir);
  EXPECT_EQ(j["FA_ATT_MODE"], 2);
  EXPECT_EQ(j["att_modes_flown"], nlohmann::json::array({0}));
  // A fully actuated vehicle flies what it is asked.
  const fs::path hexa = freshDir("flown_hexa");
  const Flight g =
      fly(scenario("name: hexa\nduration_s: 1\n" + kHexaInAir + "parameters: {FA_ATT_MODE: 2}\n"),
          hexa.string());
  ASSERT_TRUE(g.result.ok) << g.result.error;
  EXPECT_EQ(summaryOf(hexa)["FA_ATT_MODE"], 2);
  EXPECT_EQ(summaryOf(hexa)["att_modes_flown"], nlohmann::json::array({2}));
  fs::remove_all(dir);
  fs::remove_all(hexa);
}

// The last step is logged whatever the rate: the log ends where the flight ends.
TEST(RunOutcome, TheLastStepIsLogged) {
  const Flight f = fly(scenario("name: tail\nduration_s: 1.005\nlog_rate_hz: 100\n" + kHexaInAir));
  ASSERT_TRUE(f.result.ok) << f.result.error;
  ASSERT_EQ(f.samples.size(), 102u);  // 0, 0.01, ... 1.00, then 1.005
  EXPECT_EQ(f.samples[100].time_us, 1'000'000u);
  EXPECT_EQ(f.samples.back().time_us, 1'005'000u);
  EXPECT_DOUBLE_EQ(f.result.summary.simTimeS(), 1.005);
}

// A folder holds one run's files: an earlier run's are removed when a run starts, so a run that
// fails cannot leave them beside its own summary. A run that cannot open its logs leaves nothing.
TEST(RunOutcome, OneRunsFilesPerFolder) {
  const fs::path dir = freshDir("folder");
  fs::create_directories(dir);
  for (const char* f : {"flight.csv", "flight.ulg", "summary.json", "flight.csv.part"}) {
    std::ofstream(dir / f) << "earlier run";
  }
  RunWriter w;
  std::string why;
  RunInfo info;
  info.scenario = std::string(70'000, 'a');  // too long for a ULog info message
  EXPECT_FALSE(w.open(dir.string(), info, fullact::ParameterStore{}, why));
  EXPECT_NE(why.find("too long"), std::string::npos) << why;
  EXPECT_TRUE(fs::is_empty(dir)) << "the earlier files and the new partial ones are gone";
}

// fullact_sitl refuses a seed outside [0, 2^53] (they used to wrap or clamp to 2^64 - 1) and a
// scenario path that is not a file (they used to run away or hang), before anything flies.
TEST(RunOutcome, CommandLineRefusesBadSeedsAndNonFiles) {
  const std::string bin = FULLACT_SITL_BIN;
  const fs::path dir = freshDir("cli");
  for (const char* seed :
       {"-1", "18446744073709551616", "18446744073709551615", "9007199254740993", "1e3", ""}) {
    EXPECT_EQ(exitStatus(bin + " --quiet --seed=" + seed + " --out " + (dir / "s").string()), 2)
        << seed;
  }
  EXPECT_FALSE(fs::exists(dir / "s"));
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& path : {std::string("/dev/zero"), fs::temp_directory_path().string()}) {
    EXPECT_EQ(exitStatus(bin + " --quiet --scenario " + path + " --out " + (dir / "z").string()), 2)
        << path;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  // 2^53 is the largest seed: taken, and written to the summary as given.
  const std::string tiny = (dir / "tiny.yaml").string();
  fs::create_directories(dir);
  std::ofstream(tiny) << "name: tiny\nduration_s: 0.2\nairframe: " << FULLACT_SOURCE_DIR
                      << "/boards/airframes/paper_hexa.params\n"
                         "initial: {position: [0, 0, -5], in_air: true}\n";
  ASSERT_EQ(exitStatus(bin + " --quiet --seed=9007199254740992 --scenario " + tiny + " --out " +
                       (dir / "big").string()),
            0);
  EXPECT_EQ(summaryOf(dir / "big")["seed"].get<uint64_t>(), 9007199254740992u);
}

// Ctrl-C (SIGINT) during a run: the run stops at the next step and finishes its files: complete,
// outcome "interrupted", the CSV ends with a whole row, nothing temporary left; exit 128 + 2.
TEST(RunOutcome, AnInterruptedRunFinishesItsFiles) {
  const fs::path dir = freshDir("sigint");
  const std::string bin = FULLACT_SITL_BIN;
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(bin.c_str(), bin.c_str(), "--quiet", "--realtime", "--out", dir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is under way (its temporary CSV exists), then interrupt it.
  for (int i = 0; i < 500 && !fs::exists(dir / "flight.csv.part"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  const nlohmann::json j = summaryOf(dir);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["outcome"], "interrupted");
  EXPECT_LT(j["sim_time_s"].get<double>(), 10.0);
  const std::string csv = readFile(dir / "flight.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')),
            1u + j["samples"].get<size_t>());
  EXPECT_TRUE(fs::exists(dir / "flight.ulg"));
  EXPECT_FALSE(fs::exists(dir / "flight.csv.part"));
  EXPECT_FALSE(fs::exists(dir / "flight.ulg.part"));
}

// A disk that fills up (here the process's file size limit) stops the run at the write that
// fails, not at the end: no log files stay, summary.json says "complete": false and when, exit 1.
TEST(RunOutcome, AFullDiskStopsTheRunAndLeavesNoPartialLogs) {
  const fs::path dir = freshDir("full");
  const std::string cmd = "sh -c \"trap '' XFSZ; ulimit -f 300; exec " +
                          std::string(FULLACT_SITL_BIN) + " --quiet --out " + dir.string() + "\"";
  EXPECT_EQ(exitStatus(cmd), 1);
  EXPECT_FALSE(fs::exists(dir / "flight.csv"));
  EXPECT_FALSE(fs::exists(dir / "flight.ulg"));
  EXPECT_FALSE(fs::exists(dir / "flight.csv.part"));
  EXPECT_FALSE(fs::exists(dir / "flight.ulg.part"));
  const nlohmann::json j = summaryOf(dir);
  EXPECT_FALSE(j["complete"].get<bool>());
  const std::string error = j["error"].get<std::string>();
  EXPECT_NE(error.find("write failed: File too large (at "), std::string::npos) << error;
  EXPECT_LT(j["sim_time_s"].get<double>(), 20.0);  // noticed long before the end of the 30 s
}
