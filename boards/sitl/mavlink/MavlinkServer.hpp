// The vehicle side of MAVLink for the SITL (as PX4's mavlink module, the parts a ground station and
// an offboard API use): telemetry streams, the parameter protocol (integers bytewise), commands
// with COMMAND_ACK, modes, offboard and manual control, the mission protocol, and STATUSTEXT for
// events. Works on any number of links (fullact_sitl opens a ground-station and an API link);
// answers go to the link a request came on, telemetry and events to all. Host code.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "Codec.hpp"
#include "RunWriter.hpp"
#include "SitlVehicle.hpp"
#include "UdpLink.hpp"
#include "VehicleLink.hpp"

namespace fullact::sitl {

// Local NED <-> WGS-84 about the home origin (SIH_LOC_LAT0 / LON0 / H0), flat-earth: the SITL
// flies a few hundred metres at most.
struct GeoOrigin {
  double lat_deg{0.0};
  double lon_deg{0.0};
  double alt_m{0.0};  // AMSL

  void toGlobal(const Vec3& ned, double& lat_deg, double& lon_deg, double& alt_m) const;
  Vec3 toLocal(double lat_deg, double lon_deg, double alt_m) const;
};

class MavlinkServer {
 public:
  static constexpr uint8_t kSysId = 1;
  static constexpr uint8_t kCompId = 1;  // MAV_COMP_ID_AUTOPILOT1

  // `links` must outlive the server. The writer logs parameter changes made over the link.
  MavlinkServer(SitlVehicle& vehicle, RunWriter& writer, std::vector<UdpLink*> links);

  // Reads every waiting datagram and acts on its messages, at simulated time `t` [s].
  void poll(double t);
  // Runs the vehicle-side logic of one control step (modes, mission), before the controller.
  void beforeControl(double t);
  // Sends what is due at `t` [s]: telemetry, the parameter stream, events from `out`.
  void afterControl(double t, const FlightControllerOutput& out);
  // A STATUSTEXT to every link (MAV_SEVERITY: 0 emergency .. 6 info).
  void statusText(uint8_t severity, const std::string& text);

  // false once logging a parameter change failed (the session must end): why in error().
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const mavlink::ParserStats& parserStats(size_t link) const { return links_[link].parser.stats(); }

 private:
  struct Link {
    UdpLink* udp{nullptr};
    mavlink::Parser parser;
    std::vector<uint16_t> param_queue;  // indices still to send for PARAM_REQUEST_LIST
    size_t param_next{0};
    // Mission upload in progress on this link.
    bool uploading{false};
    uint16_t upload_count{0};
    uint16_t upload_next{0};
    double upload_last_t{0.0};
    std::vector<mavlink::MissionItemInt> upload_items;
  };

  template <class M>
  void send(Link& link, const M& m);
  template <class M>
  void sendAll(const M& m);

  void handle(Link& link, const mavlink::Frame& frame, double t);
  // p: param1..7 (COMMAND_INT: z as param7); x, y and frame: COMMAND_INT's (is_int).
  void handleCommand(Link& link, uint16_t command, const float (&p)[7], int32_t x, int32_t y,
                     bool is_int, uint8_t frame);
  void ack(Link& link, uint16_t command, uint8_t result);
  void handleParamSet(Link& link, const mavlink::ParamSet& m);
  void sendParam(Link* link, size_t index);  // nullptr: every link
  void handleMission(Link& link, const mavlink::Frame& frame, double t);
  void finishUpload(Link& link);
  void sendMissionRequest(Link& link);
  bool requestMessage(Link& link, uint32_t id);

  void sendHeartbeat(Link* link);
  void sendAutopilotVersion(Link& link);
  void sendProtocolVersion(Link& link);
  void sendHome(Link* link);
  void sendTelemetry(double t);
  void watchEvents(const FlightControllerOutput& out);

  SitlVehicle& vehicle_;
  VehicleLink modes_;
  RunWriter& writer_;
  std::vector<Link> links_;
  GeoOrigin origin_{};
  uint8_t seq_{0};
  double t_{0.0};
  double next_1hz_{0.0};
  double next_50hz_{0.0};
  double next_10hz_{0.0};
  std::vector<mavlink::MissionItemInt> mission_items_;  // as uploaded, for download
  // Events already reported.
  bool events_init_{false};
  uint8_t last_strategy_{0};
  bool last_guard_{false};
  bool last_setpoint_invalid_{false};
  bool last_param_rejected_{false};
  FailsafeReason last_failsafe_{FailsafeReason::None};
  std::string error_;
};

}  // namespace fullact::sitl
