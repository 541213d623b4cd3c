#include "SitlRunner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "ModeInputs.hpp"
#include "ReplayRecorder.hpp"
#include "SampleBuilder.hpp"

namespace fullact::sitl {

namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

uint64_t toUs(double t) { return static_cast<uint64_t>(std::llround(t * 1e6)); }

std::string number(const char* format, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// One scenario parameter change, at time `t`: made when the controller accepts the set with it.
bool applyChange(const ScenarioParamChange& c, const std::string& path, double t,
                 SitlVehicle& vehicle, RunWriter& writer, Summary& summary, std::string& why) {
  const std::string where = path + ":" + std::to_string(c.line) + ": ";
  ParamId id;
  ParameterStore candidate = vehicle.parameters();
  std::string refused;
  if (!findParam(c.name.c_str(), &id) || !setParameter(candidate, c.name, c.value, refused)) {
    why = where + (refused.empty() ? "unknown parameter " + c.name : refused);
    return false;
  }
  ParameterChangeRecord record{t, c.name, c.value, vehicle.parameters().getFloat(id), "", ""};
  const std::string asked = c.name + " -> " + paramValueText(c.value);
  if (const Result check = FlightController::checkParameters(candidate); !check) {
    record.result = "refused";
    record.reason = check.message;
    summary.addParameterChange(record);
    return writer.event(UlogLevel::Warning, toUs(t),
                        where + asked + " refused (" + check.message + "): " + c.name + " stays " +
                            paramValueText(record.in_force),
                        why);
  }
  const bool deferred = ActuatorEffectivenessRotors::isGeometryParameter(id) &&
                        vehicle.controller().state() != FlightState::Disarmed;
  vehicle.parameters() = candidate;
  if (deferred) {
    record.result = "deferred";
    record.reason = "the airframe geometry changes only while disarmed";
    summary.addParameterChange(record);
    vehicle.deferredChanges().push_back(c.name);
    return writer.event(UlogLevel::Warning, toUs(t),
                        where + asked + " deferred to the next disarm (the airframe geometry " +
                            "changes only while disarmed): " + c.name + " stays " +
                            paramValueText(record.in_force) + " until then",
                        why);
  }
  record.in_force = vehicle.parameters().getFloat(id);
  record.result = "applied";
  summary.addParameterChange(record);
  return writer.parameterChanged(c.name, record.in_force, toUs(t), why);
}

std::string crashText(const sim::Impact& impact, const sim::Ground& ground) {
  const bool fast = impact.vertical_speed > ground.crash_speed;
  return "crashed at " + number("%.3f", impact.time) + " s: " +
         (fast ? "touchdown at " + number("%.2f", impact.vertical_speed) + " m/s (more than " +
                     number("%.3g", ground.crash_speed) + " m/s)"
               : "tilted " + number("%.0f", impact.tilt * kRadToDeg) + " deg " +
                     number("%.2f", impact.height) + " m above the ground (more than " +
                     number("%.0f", ground.crash_tilt * kRadToDeg) + " deg)");
}

}  // namespace

bool applySequencerStep(const SequencerStep& step, const Sequencer& sequencer,
                        const std::string& scenario_path, double t, SitlVehicle& vehicle,
                        RunWriter& writer, Summary& summary, std::string& why) {
  for (size_t i = step.changes_begin; i < step.changes_end; ++i) {
    if (!applyChange(sequencer.parameterChanges()[i], scenario_path, t, vehicle, writer, summary,
                     why)) {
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
    if (!writer.waypointReached(index, toUs(t), why)) {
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

bool reportDeferredChanges(const FlightControllerOutput& out, double t, SitlVehicle& vehicle,
                           RunWriter& writer, Summary& summary, std::string& why) {
  std::vector<std::string>& pending = vehicle.deferredChanges();
  if (pending.empty() || (out.flags & kFcGeometryPending) != 0) {
    return true;
  }
  const bool rejected = (out.flags & kFcParamRejected) != 0;
  for (const std::string& name : pending) {
    ParamId id;
    if (!findParam(name.c_str(), &id)) {
      continue;  // (only names the table knows are deferred)
    }
    const double value = vehicle.parameters().getFloat(id);
    summary.addParameterChange({t, name, value, value, rejected ? "refused" : "applied",
                                rejected ? out.param_message : "at disarm"});
    const bool ok = rejected ? writer.event(UlogLevel::Warning, toUs(t),
                                            name + " refused at disarm: " + out.param_message, why)
                             : writer.parameterChanged(name, value, toUs(t), why);
    if (!ok) {
      return false;
    }
  }
  pending.clear();
  return true;
}

RunResult runScenario(const Scenario& sc, const ScenarioVariant* variant, const RunOptions& opt) {
  RunResult res;
  res.label = variant != nullptr ? variant->label : "";
  const auto wall_start = std::chrono::steady_clock::now();

  SitlVehicle vehicle;
  std::string why;
  ReplayRecorder recorder;
  // A mission takes off by itself (AUTO_MISSION started on the ground).
  ModeInputs inputs(sc);
  if (!vehicle.setUp(sc, variant, opt, why) ||
      (!opt.record.empty() && !recorder.open(opt.record, vehicle.parameters(), why)) ||
      !vehicle.launch(sc.initial_in_air, !sc.mission, why) ||
      !inputs.start(vehicle.controller(), why)) {
    res.error = why;
    return res;
  }
  if (recorder.isOpen()) {
    recorder.launch(sc.initial_in_air, estimateOf(vehicle.simulator().state()));
  }
  RunWriter writer;
  writer.setWarningSink(opt.on_warning);
  // A step that cannot be carried out: the files are removed, the summary says why (and when).
  auto abort = [&](std::string error) {
    if (vehicle.time() > 0.0) {
      error += " (at " + number("%.3f", vehicle.time()) + " s of the flight)";
    }
    writer.fail(res.summary, vehicle.parameters(), error);
    res.error = error;
    res.files = writer.files();
    return res;
  };
  if (!writer.open(opt.out_dir, {sc.name, res.label, vehicle.airframe(), vehicle.seed()},
                   vehicle.parameters(), why)) {
    return abort(why);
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
  auto logSample = [&](const FlightControllerOutput& out) {
    const ScenarioWaypoint* target = sequencer.target();
    int target_index = sequencer.targetIndex();
    if (sc.mission) {  // the waypoint the mission flies to
      target_index = inputs.waypointOfItem(out.mission_current);
      target = target_index >= 0 ? &sc.waypoints[static_cast<size_t>(target_index)] : nullptr;
    }
    const LogSample s = buildLogSample(vehicle.timeUs(), truthOf(vehicle.simulator()), fc.state(),
                                       out, target, target_index);
    res.summary.add(s);
    if (opt.on_sample) {
      opt.on_sample(s);
    }
    return writer.write(s, why);
  };

  for (uint64_t k = 0; k <= steps; ++k) {
    const double t = vehicle.time();

    // In mission mode the navigator sequences the waypoints; the sequencer only the changes.
    const SequencerStep step = sequencer.update(t, vehicle.simulator().state().position,
                                                !sc.mission && fc.state() == FlightState::Flying);
    if (!applySequencerStep(step, sequencer, sc.path, t, vehicle, writer, res.summary, why)) {
      return abort(why);
    }
    inputs.update(vehicle.timeUs(), fc, res.notes);

    const FlightControllerOutput& out = vehicle.control();
    if (recorder.isOpen()) {  // (the inputs of this update, in the order they reached it)
      recorder.parametersChanged(vehicle.parameters());
      if (step.activated != nullptr) {
        recorder.setpoint(waypointSetpoint(*step.activated));
      }
      if (step.land) {
        recorder.land();
      }
      recorder.update(vehicle.timeUs(), vehicle.lastEstimate());
    }
    if (sc.mission && out.mission_reached != mission_reached) {
      mission_reached = out.mission_reached;
      const int w = inputs.waypointOfItem(mission_reached);
      if (w >= 0 && (!res.summary.waypointReached(static_cast<size_t>(w), t) ||
                     !writer.waypointReached(static_cast<size_t>(w), vehicle.timeUs(), why))) {
        return abort(why.empty() ? "waypoint " + std::to_string(w) + " is not in the summary"
                                 : why);
      }
    }
    if (!reportDeferredChanges(out, t, vehicle, writer, res.summary, why)) {
      return abort(why);
    }

    // Every log_every-th step, and the last one whatever the rate: the log ends where the flight
    // does.
    if ((k % log_every == 0 || k == steps) && !logSample(out)) {
      return abort(why);
    }
    if (k == steps) {
      break;
    }

    const PlantEvent event = vehicle.advance();
    if (event == PlantEvent::Crashed) {
      // The impact is the flight's last sample: the vehicle does not fly on from it.
      const sim::Impact& impact = vehicle.simulator().impact();
      const std::string text = crashText(impact, vehicle.simulator().environment().ground);
      res.summary.setOutcome(RunOutcome::Crashed, impact.time, text);
      if (!logSample(fc.output()) || !writer.event(UlogLevel::Crit, vehicle.timeUs(), text, why)) {
        return abort(why);
      }
      break;
    }
    if (event == PlantEvent::Diverged) {
      // Nothing past it is logged: the last sample is the last state the model could represent.
      const sim::Vec3d& w = vehicle.simulator().state().rates;
      const std::string text =
          "diverged at " + number("%.3f", vehicle.time()) + " s: " +
          (w.allFinite() && vehicle.simulator().state().position.allFinite()
               ? "the body rates reached " + number("%.4g", w.cwiseAbs().maxCoeff()) +
                     " rad/s, more than the 1 ms step integrates (" +
                     number("%.0f", SitlVehicle::kMaxBodyRate) + " rad/s)"
               : std::string("the simulated state is no longer finite (body rates ") +
                     number("%.3g", vehicle.previousState().rates.cwiseAbs().maxCoeff()) +
                     " rad/s one step before)");
      res.summary.setOutcome(RunOutcome::Diverged, vehicle.time(), text);
      if (!writer.event(UlogLevel::Crit, vehicle.timeUs(), text, why)) {
        return abort(why);
      }
      break;
    }
    if (opt.stop != nullptr && opt.stop->load(std::memory_order_relaxed)) {
      const std::string text = "interrupted at " + number("%.3f", vehicle.time()) + " s";
      res.summary.setOutcome(RunOutcome::Interrupted, vehicle.time(), text);
      if (!logSample(fc.output()) ||
          !writer.event(UlogLevel::Notice, vehicle.timeUs(), text, why)) {
        return abort(why);
      }
      break;
    }

    // Progress only for runs long in wall time (realtime, or very long scenarios): every 2 s.
    if (opt.progress && k % 1000 == 0 &&
        std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      last_progress = std::chrono::steady_clock::now();
      std::fprintf(stderr, "  %s%s t = %.0f / %.0f s\n", sc.name.c_str(),
                   res.label.empty() ? "" : (" [" + res.label + "]").c_str(), t, sc.duration_s);
    }
    if (opt.realtime) {
      std::this_thread::sleep_until(wall_start + std::chrono::microseconds(vehicle.timeUs()));
    }
  }

  res.summary.setWallTime(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  if (!writer.finish(res.summary, vehicle.parameters(), why) ||
      (recorder.isOpen() && !recorder.close(why))) {
    res.error = why;
    res.files = writer.files();
    return res;
  }
  res.files = writer.files();
  res.files_complete = true;
  res.ok = res.summary.outcome() == RunOutcome::Flown;
  if (!res.ok) {
    res.error = res.summary.outcomeReason();
  }
  return res;
}

}  // namespace fullact::sitl
