// fullact_sitl: flies a scenario against the rigid-body model, lockstep, and writes flight.csv,
// flight.ulg and summary.json. Without arguments: the paper's two-waypoint scenario, default
// strategy. Exit status: 0 every run flown to its end, 1 a run failed (setup refused, a file could
// not be written, a crash, a divergence), 2 bad input (command line, scenario file, --set, --seed)
// before anything flew, 128 + N when signal N (SIGINT, SIGTERM) stopped it: the run in progress
// still finishes its files (outcome "interrupted"). With --mavlink: an open-ended session flown
// from a ground station (MavlinkSession.hpp, docs/mavlink.md) until SIGINT or SIGTERM.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "MavlinkSession.hpp"
#include "SitlRunner.hpp"
#include "StopSignal.hpp"

namespace fs = std::filesystem;
using namespace fullact::sitl;

namespace {

// fullact_sitl --mavlink: exit 0 after a clean end (signal or --duration), 1 when the session
// failed, 2 for a refused scenario.
int runMavlink(const std::string& scenario_path, const std::string& airframe,
               const std::string& out_dir, const RunOptions& run, SessionOptions session) {
  Scenario sc;
  sc.name = "mavlink";
  if (!scenario_path.empty()) {
    std::string error;
    if (!loadScenario(scenario_path, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR))) {
      std::cerr << "fullact_sitl: " << error << "\n";
      return 2;
    }
  }
  session.default_airframe = airframe;
  session.overrides = run.overrides;
  session.seed = run.seed;
  session.out_dir = out_dir.empty() ? (fs::path("out") / "sitl" / "mavlink").string() : out_dir;
  session.stop = &installStopSignals();
  session.on_ready = [&session](uint16_t gcs_local, uint16_t api_local) {
    std::printf(
        "fullact_sitl: MAVLink ready: ground station -> udp 127.0.0.1:%u (from %u), API -> "
        "udp 127.0.0.1:%u (from %u), speed %.3g\n",
        static_cast<unsigned>(session.gcs_port), static_cast<unsigned>(gcs_local),
        static_cast<unsigned>(session.api_port), static_cast<unsigned>(api_local), session.speed);
    std::fflush(stdout);
  };
  const SessionResult r = runMavlinkSession(sc, session);
  if (!r.ok) {
    std::cerr << "fullact_sitl: " << r.error << "\n";
    return 1;
  }
  std::printf("mavlink session: %.1f s simulated in %.1f s -> %s\n", r.summary.simTimeS(),
              r.summary.toJson()["wall_time_s"].get<double>(), session.out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FullAct SITL: fly a scenario against the rigid-body multirotor model"};
  std::string scenario_path =
      std::string(FULLACT_SOURCE_DIR) + "/boards/sitl/scenarios/paper_waypoints.yaml";
  std::string out_dir;
  std::vector<std::string> sets;
  std::string seed_text;
  std::string variant_label;
  bool realtime = false;
  bool quiet = false;
  auto* scenario_opt =
      app.add_option("--scenario", scenario_path, "scenario file (YAML, docs/scenarios.md)");
  app.add_option("--out", out_dir, "output directory (default out/sitl/<scenario>)");
  app.add_option("--set", sets, "NAME=VALUE parameter override, after airframe and scenario");
  auto* seed_opt =
      app.add_option("--seed", seed_text, "random seed in [0, 2^53], replaces the scenario's");
  app.add_option("--variant", variant_label,
                 "fly one of the scenario's variants by label, or 'all' for each in DIR/<label>");
  app.add_flag("--realtime", realtime, "pace the simulation to the wall clock");
  std::string record;
  app.add_option("--record", record,
                 "write the controller's inputs to FILE (replay format, boards/replay/Replay.hpp)");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  bool mavlink = false;
  SessionOptions session;
  std::string airframe = std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params";
  app.add_flag("--mavlink", mavlink,
               "open-ended session flown over MAVLink (UDP, loopback); scenario optional");
  app.add_option("--speed", session.speed, "--mavlink: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  app.add_option("--gcs-port", session.gcs_port, "--mavlink: ground-station port (0: none)");
  app.add_option("--api-port", session.api_port, "--mavlink: offboard API port (0: none)");
  app.add_option("--duration", session.duration_s, "--mavlink: end after this many simulated s");
  app.add_option("--airframe", airframe, "--mavlink: airframe when the scenario names none");
  // CLI11 reports a bad command line by throwing: caught here, where it is called. --help exits 0,
  // any other parse error 2 (bad input, as a refused scenario file or --set).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  RunOptions opt;
  opt.realtime = realtime;
  opt.progress = !quiet;
  opt.record = record;
  if (seed_opt->count() > 0) {
    uint64_t seed = 0;
    std::string why;
    if (!parseSeed(seed_text, seed, why)) {
      std::cerr << "fullact_sitl: " << why << "\n";
      return 2;
    }
    opt.seed = seed;
  }
  opt.on_warning = [](const std::string& text) {
    std::cerr << "fullact_sitl: warning: " << text << "\n";
  };
  opt.stop = &installStopSignals();
  for (const auto& s : sets) {
    std::pair<std::string, double> kv;
    std::string why;
    if (!parseOverride(s, kv, why)) {
      std::cerr << "fullact_sitl: " << why << "\n";
      return 2;
    }
    opt.overrides.push_back(kv);
  }

  Scenario sc;
  std::string error;
  if (mavlink) {
    return runMavlink(scenario_opt->count() > 0 ? scenario_path : "", airframe, out_dir, opt,
                      session);
  }
  if (!loadScenario(scenario_path, sc, error, scenarioLoadOptions(FULLACT_SOURCE_DIR))) {
    std::cerr << "fullact_sitl: " << error << "\n";
    return 2;
  }
  if (out_dir.empty()) {
    out_dir = (fs::path("out") / "sitl" / sc.name).string();
  }

  std::vector<const ScenarioVariant*> runs;
  if (variant_label.empty()) {
    runs.push_back(nullptr);
  } else if (variant_label == "all") {
    for (const auto& v : sc.variants) {
      runs.push_back(&v);
    }
    if (runs.empty()) {
      std::cerr << "fullact_sitl: " << sc.path << " has no variants\n";
      return 2;
    }
  } else {
    for (const auto& v : sc.variants) {
      if (v.label == variant_label) {
        runs.push_back(&v);
      }
    }
    if (runs.empty()) {
      std::cerr << "fullact_sitl: no variant '" << variant_label << "' in " << sc.path << "\n";
      return 2;
    }
  }

  int failures = 0;
  for (const ScenarioVariant* v : runs) {
    if (stopSignal() != 0) {
      break;  // a signal ends the batch: the runs not started are not flown
    }
    opt.out_dir = (runs.size() > 1) ? (fs::path(out_dir) / v->label).string() : out_dir;
    const RunResult r = runScenario(sc, v, opt);
    if (!r.ok) {
      std::cerr << "fullact_sitl: " << sc.name << (v != nullptr ? " [" + v->label + "]" : "")
                << ": " << r.error
                << (r.files_complete ? " (files in " + opt.out_dir + ")" : std::string()) << "\n";
      ++failures;
      continue;
    }
    for (const std::string& note : r.notes) {
      std::fprintf(stderr, "fullact_sitl: %s\n", note.c_str());
    }
    const Summary& s = r.summary;
    std::printf(
        "%s%s: max tilt %.2f deg, max |roll| %.2f deg, max |pitch| %.2f deg, rms pos err "
        "%.3f m, %.1f s simulated in %.2f s -> %s\n",
        sc.name.c_str(), r.label.empty() ? "" : (" [" + r.label + "]").c_str(), s.maxTiltDeg(),
        s.maxAbsRollDeg(), s.maxAbsPitchDeg(), s.rmsPosErr(), s.simTimeS(),
        s.toJson()["wall_time_s"].get<double>(), opt.out_dir.c_str());
  }
  if (stopSignal() != 0) {
    return 128 + stopSignal();
  }
  return failures == 0 ? 0 : 1;
}
