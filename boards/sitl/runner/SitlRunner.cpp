#include "SitlRunner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "ModeInputs.hpp"
#include "SampleBuilder.hpp"

namespace fullact::sitl {

bool applySequencerStep(const SequencerStep& step, const Sequencer& sequencer,
                        const std::string& scenario_path, double t, SitlVehicle& vehicle,
                        RunWriter& writer, Summary& summary, std::string& why) {
  const uint64_t t_us = static_cast<uint64_t>(std::llround(t * 1e6));
  for (size_t i = step.changes_begin; i < step.changes_end; ++i) {
    const ScenarioParamChange& c = sequencer.parameterChanges()[i];
    std::string refused;
    if (!setParameter(vehicle.parameters(), c.name, c.value, refused)) {
      why = scenario_path + ":" + std::to_string(c.line) + ": " + refused;
      return false;
    }
    if (!writer.parameterChanged(vehicle.parameters(), c.name, c.value, t_us, why)) {
      return false;
    }
  }
  FlightController& fc = vehicle.controller();
  if (step.activated != nullptr) {
    fc.setSetpoint(waypointSetpoint(*step.activated));
  }
  if (step.reached >= 0) {
    const auto index = static_cast<size_t>(step.reached);
    if (!summary.waypointReached(index, t)) {
      why = "waypoint " + std::to_string(index) + " is not in the summary";
      return false;
    }
    if (!writer.waypointReached(index, t_us, why)) {
      return false;
    }
  }
  if (step.land) {
    if (const Result r = fc.land(); !r) {
      why = std::string("land: ") + r.message;
      return false;
    }
  }
  return true;
}

RunResult runScenario(const Scenario& sc, const ScenarioVariant* variant, const RunOptions& opt) {
  RunResult res;
  res.label = variant != nullptr ? variant->label : "";
  const auto wall_start = std::chrono::steady_clock::now();

  SitlVehicle vehicle;
  std::string why;
  // A mission takes off by itself (AUTO_MISSION started on the ground).
  ModeInputs inputs(sc);
  if (!vehicle.setUp(sc, variant, opt, why) ||
      !vehicle.launch(sc.initial_in_air, !sc.mission, why) ||
      !inputs.start(vehicle.controller(), why)) {
    res.error = why;
    return res;
  }
  RunWriter writer;
  auto stop = [&res, &writer](std::string error) {
    res.error = std::move(error);
    res.files = writer.files();
    return res;
  };
  if (!writer.open(opt.out_dir, {sc.name, res.label, vehicle.airframe(), vehicle.seed()},
                   vehicle.parameters(), why)) {
    return stop(why);
  }
  res.summary.setWaypointCount(sc.waypoints.size());
  Sequencer sequencer(sc);
  FlightController& fc = vehicle.controller();
  int mission_reached = -1;

  // ---- lockstep flight --------------------------------------------------------------------------
  const double dt = SitlVehicle::kDt;
  const uint64_t steps = static_cast<uint64_t>(std::llround(sc.duration_s / dt));
  const uint64_t log_every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (sc.log_rate_hz * dt))));
  auto last_progress = wall_start;

  for (uint64_t k = 0; k <= steps; ++k) {
    const double t = vehicle.time();
    const uint64_t t_us = vehicle.timeUs();

    // In mission mode the navigator sequences the waypoints; the sequencer only the changes.
    const SequencerStep step = sequencer.update(t, vehicle.simulator().state().position,
                                                !sc.mission && fc.state() == FlightState::Flying);
    if (!applySequencerStep(step, sequencer, sc.path, t, vehicle, writer, res.summary, why)) {
      return stop(why);
    }
    inputs.update(t_us, fc, res.notes);

    const FlightControllerOutput& out = vehicle.control();
    if (sc.mission && out.mission_reached != mission_reached) {
      mission_reached = out.mission_reached;
      const int w = inputs.waypointOfItem(mission_reached);
      if (w >= 0 && (!res.summary.waypointReached(static_cast<size_t>(w), t) ||
                     !writer.waypointReached(static_cast<size_t>(w), t_us, why))) {
        return stop(why.empty() ? "waypoint " + std::to_string(w) + " is not in the summary" : why);
      }
    }

    if (k % log_every == 0) {
      const ScenarioWaypoint* target = sequencer.target();
      int target_index = sequencer.targetIndex();
      if (sc.mission) {
        target_index = inputs.waypointOfItem(out.mission_current);
        target = target_index >= 0 ? &sc.waypoints[static_cast<size_t>(target_index)] : nullptr;
      }
      const LogSample s =
          buildLogSample(t_us, truthOf(vehicle.simulator()), fc.state(), out, target, target_index);
      res.summary.add(s);
      if (opt.on_sample) {
        opt.on_sample(s);
      }
      if (!writer.write(s, why)) {
        return stop(why);
      }
    }

    if (k == steps) {
      break;
    }
    vehicle.advance();

    // Progress only for runs long in wall time (realtime, or very long scenarios): every 2 s.
    if (opt.progress && k % 1000 == 0 &&
        std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      last_progress = std::chrono::steady_clock::now();
      std::fprintf(stderr, "  %s%s t = %.0f / %.0f s\n", sc.name.c_str(),
                   res.label.empty() ? "" : (" [" + res.label + "]").c_str(), t, sc.duration_s);
    }
    if (opt.realtime) {
      std::this_thread::sleep_until(wall_start + std::chrono::microseconds(t_us));
    }
  }

  res.summary.setWallTime(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  if (!writer.finish(res.summary, vehicle.parameters(), why)) {
    return stop(why);
  }
  res.files = writer.files();
  res.ok = true;
  return res;
}

}  // namespace fullact::sitl
