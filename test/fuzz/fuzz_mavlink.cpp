// Fuzz harness: the MAVLink link, from the bytes a ground station sends to what the vehicle does.
// An input is a sequence of datagrams, each a 2-byte little-endian length and that many bytes
// (lengths beyond the rest of the input take the rest).
//
// Invariants, at two levels:
// - the codec, on the raw input: the parser's contract (parser_property.hpp, shared with the
//   codec's bounded random test);
// - the vehicle: the datagrams go over loopback UDP to the SITL's MAVLink server, exactly as
//   `fullact_sitl --mavlink` receives them, and 20 control steps (20 ms) follow each input. Then
//   every rotor command is finite and in [0, 1], the server has no error, and every frame the
//   vehicle sent back has a valid CRC and a known id.
// The vehicle (paper_waypoints.yaml, started as the MAVLink session starts it) lives across inputs,
// as a flight does; it is set up again every kInputsPerFlight inputs and after a crash or a
// divergence (a plant event: a parameter within its range may still make a vehicle unflyable).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../boards/common/mavlink/parser_property.hpp"
#include "Codec.hpp"
#include "MavlinkServer.hpp"
#include "RunWriter.hpp"
#include "SitlVehicle.hpp"
#include "UdpLink.hpp"
#include "fuzz_check.hpp"
#include "scenario/Scenario.hpp"

namespace {

using namespace fullact;
using namespace fullact::mavlink;

constexpr int kInputsPerFlight = 256;
constexpr int kStepsPerInput = 20;

// The vehicle, its server and a ground station's socket on loopback.
class Flight {
 public:
  Flight() {
    std::string why;
    FUZZ_CHECK(sitl::loadScenario(FULLACT_SOURCE_DIR "/boards/sitl/scenarios/paper_waypoints.yaml",
                                  scenario_, why),
               why);
    gcs_fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof(a);
    FUZZ_CHECK(gcs_fd_ >= 0 && ::bind(gcs_fd_, reinterpret_cast<sockaddr*>(&a), len) == 0 &&
                   ::getsockname(gcs_fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0,
               "ground-station socket");
    gcs_port_ = ntohs(a.sin_port);
    setUp();
  }
  ~Flight() { ::close(gcs_fd_); }

  void fly(const uint8_t* data, size_t n) {
    if (++inputs_ > kInputsPerFlight) {
      setUp();
    }
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(link_->localPort());
    for (size_t at = 0; at < n;) {
      size_t len = data[at];
      if (at + 1 < n) {
        len |= static_cast<size_t>(data[at + 1]) << 8;
      }
      at += 2;
      len = std::min(len, n > at ? n - at : 0);
      ::sendto(gcs_fd_, data + at, len, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
      at += len;
    }
    for (int k = 0; k < kStepsPerInput; ++k) {
      const double t = vehicle_->time();
      server_->poll(t);
      server_->beforeControl(t);
      const FlightControllerOutput& out = vehicle_->control();
      server_->afterControl(t, out);
      FUZZ_CHECK(server_->ok(), server_->error());
      for (int i = 0; i < out.count; ++i) {
        FUZZ_CHECK(std::isfinite(out.u[static_cast<size_t>(i)]) &&
                       out.u[static_cast<size_t>(i)] >= 0.f && out.u[static_cast<size_t>(i)] <= 1.f,
                   "rotor " + std::to_string(i) + " command " +
                       std::to_string(out.u[static_cast<size_t>(i)]));
      }
      if (vehicle_->advance() != sitl::PlantEvent::None) {
        setUp();
        break;
      }
    }
    checkAnswers();
  }

 private:
  void setUp() {
    server_.reset();
    link_ = std::make_unique<sitl::UdpLink>();
    vehicle_ = std::make_unique<sitl::SitlVehicle>();
    writer_ = std::make_unique<sitl::RunWriter>();
    std::string why;
    FUZZ_CHECK(vehicle_->setUp(scenario_, nullptr, {}, why) &&
                   (!scenario_.initial_in_air || vehicle_->launch(true, why)),
               why);
    FUZZ_CHECK(link_->open(gcs_port_, why), why);
    FUZZ_CHECK(
        writer_->open("", {scenario_.name, "mavlink", vehicle_->airframe(), vehicle_->seed()},
                      vehicle_->parameters(), why),
        why);
    server_ = std::make_unique<sitl::MavlinkServer>(*vehicle_, *writer_,
                                                    std::vector<sitl::UdpLink*>{link_.get()});
    inputs_ = 0;
  }

  // Everything the vehicle sent since the last input is well-formed.
  void checkAnswers() {
    std::array<uint8_t, 2048> buf{};
    for (;;) {
      const ssize_t n = ::recv(gcs_fd_, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n <= 0) {
        break;
      }
      answers_.parse(buf.data(), static_cast<size_t>(n), [](const Frame&) {});
    }
    const ParserStats& s = answers_.stats();
    FUZZ_CHECK(s.bad_crc == 0 && s.unknown_id == 0 && s.bad_flags == 0 && s.skipped_bytes == 0,
               "the vehicle sent a malformed frame");
  }

  sitl::Scenario scenario_;
  int gcs_fd_{-1};
  uint16_t gcs_port_{0};
  std::unique_ptr<sitl::UdpLink> link_;
  std::unique_ptr<sitl::SitlVehicle> vehicle_;
  std::unique_ptr<sitl::RunWriter> writer_;
  std::unique_ptr<sitl::MavlinkServer> server_;
  Parser answers_;
  int inputs_{0};
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)mavlink::test::checkParserOn(data, size);
  static Flight flight;
  flight.fly(data, size);
  return 0;
}
