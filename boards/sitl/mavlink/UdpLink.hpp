// One MAVLink link over UDP on the loopback interface, as PX4 SITL makes them: the vehicle sends
// to a well-known port (14550 for the ground station, 14540 for an offboard API) and, once a
// datagram arrives, answers the address it came from. Non-blocking; host code.
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace fullact::sitl {

class UdpLink {
 public:
  UdpLink() = default;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;
  ~UdpLink();

  // Binds an ephemeral loopback port and sends to 127.0.0.1:`remote_port` until a peer speaks.
  [[nodiscard]] bool open(uint16_t remote_port, std::string& why);
  bool isOpen() const { return fd_ >= 0; }

  // One datagram into `buf` (at most `cap` bytes): its length, 0 when none is waiting. A datagram
  // from another address makes that address the peer.
  size_t receive(uint8_t* buf, size_t cap);
  // Queues a frame for the peer; frames go out together, several per datagram as PX4 packs them,
  // when the datagram would exceed kDatagramMax or at flush(). A full socket buffer drops the
  // datagram (telemetry is periodic, ground stations re-request what they miss).
  void send(const uint8_t* data, size_t n);
  void flush();
  static constexpr size_t kDatagramMax = 1200;  // bytes, below every loopback and Ethernet MTU

  uint16_t localPort() const { return local_port_; }
  uint16_t remotePort() const;

 private:
  int fd_{-1};
  uint16_t local_port_{0};
  sockaddr_in remote_{};
  uint8_t pending_[kDatagramMax]{};
  size_t pending_len_{0};
};

}  // namespace fullact::sitl
