#include "MavlinkSession.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "MavlinkServer.hpp"
#include "RunWriter.hpp"
#include "SampleBuilder.hpp"
#include "UdpLink.hpp"

namespace fullact::sitl {

namespace {

constexpr uint64_t kPollEverySteps = 2;  // receive every 2 ms of simulated time

}  // namespace

SessionResult runMavlinkSession(const Scenario& sc, const SessionOptions& opt) {
  SessionResult res;
  if (!(opt.speed > 0.0) || !std::isfinite(opt.speed)) {
    res.error = "--speed must be a positive number";
    return res;
  }
  SitlVehicle vehicle;
  std::string why;
  if (!vehicle.setUp(sc, nullptr, opt, why) || (sc.initial_in_air && !vehicle.launch(true, why))) {
    res.error = why;
    return res;
  }
  UdpLink gcs;
  UdpLink api;
  std::vector<UdpLink*> links;
  if (opt.gcs_port != 0) {
    if (!gcs.open(opt.gcs_port, why)) {
      res.error = "ground-station link: " + why;
      return res;
    }
    links.push_back(&gcs);
  }
  if (opt.api_port != 0) {
    if (!api.open(opt.api_port, why)) {
      res.error = "API link: " + why;
      return res;
    }
    links.push_back(&api);
  }
  RunWriter writer;
  auto stop = [&res, &writer](std::string error) {
    res.error = std::move(error);
    res.files = writer.files();
    return res;
  };
  if (!writer.open(opt.out_dir, {sc.name, "mavlink", vehicle.airframe(), vehicle.seed()},
                   vehicle.parameters(), why)) {
    return stop(why);
  }
  MavlinkServer server(vehicle, writer, links);
  if (opt.on_ready) {
    opt.on_ready(gcs.localPort(), api.localPort());
  }

  const double dt = SitlVehicle::kDt;
  const uint64_t log_every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (sc.log_rate_hz * dt))));
  const uint64_t last_step =
      opt.duration_s > 0.0 ? static_cast<uint64_t>(std::llround(opt.duration_s / dt)) : UINT64_MAX;
  const auto wall_start = std::chrono::steady_clock::now();
  FlightController& fc = vehicle.controller();
  for (uint64_t k = 0;; ++k) {
    const double t = vehicle.time();
    if (k % kPollEverySteps == 0) {
      server.poll(t);
    }
    server.beforeControl(t);
    const FlightControllerOutput& out = vehicle.control();
    server.afterControl(t, out);
    if (!server.ok()) {
      return stop(server.error());
    }
    if (k % log_every == 0) {
      const LogSample s = buildLogSample(vehicle.timeUs(), truthOf(vehicle.simulator()), fc.state(),
                                         out, nullptr, -1);
      res.summary.add(s);
      if (!writer.write(s, why)) {
        return stop(why);
      }
    }
    if (k >= last_step || (opt.stop != nullptr && opt.stop->load())) {
      break;
    }
    vehicle.advance();
    // Pace to the wall clock; sleep only when more than a millisecond ahead.
    const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(vehicle.time() / opt.speed));
    if (due - std::chrono::steady_clock::now() > std::chrono::milliseconds(1)) {
      std::this_thread::sleep_until(due);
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
