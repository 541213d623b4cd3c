#include "UdpLink.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fullact::sitl {

UdpLink::~UdpLink() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

bool UdpLink::open(uint16_t remote_port, std::string& why) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) {
    why = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  local.sin_port = 0;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0 ||
      ::fcntl(fd_, F_SETFL, O_NONBLOCK) != 0) {
    why = std::string("bind: ") + std::strerror(errno);
    return false;
  }
  socklen_t len = sizeof(local);
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len) != 0) {
    why = std::string("getsockname: ") + std::strerror(errno);
    return false;
  }
  local_port_ = ntohs(local.sin_port);
  remote_.sin_family = AF_INET;
  remote_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  remote_.sin_port = htons(remote_port);
  return true;
}

size_t UdpLink::receive(uint8_t* buf, size_t cap) {
  if (fd_ < 0) {
    return 0;
  }
  sockaddr_in from{};
  socklen_t len = sizeof(from);
  const ssize_t n = ::recvfrom(fd_, buf, cap, 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n <= 0) {
    return 0;
  }
  if (from.sin_family == AF_INET) {
    remote_ = from;
  }
  return static_cast<size_t>(n);
}

void UdpLink::send(const uint8_t* data, size_t n) {
  if (fd_ < 0 || n > kDatagramMax) {
    return;
  }
  if (pending_len_ + n > kDatagramMax) {
    flush();
  }
  std::memcpy(pending_ + pending_len_, data, n);
  pending_len_ += n;
}

void UdpLink::flush() {
  if (fd_ < 0 || pending_len_ == 0) {
    return;
  }
  // Nobody listening (ECONNREFUSED) or a full buffer: dropped, as a radio link drops.
  (void)::sendto(fd_, pending_, pending_len_, 0, reinterpret_cast<const sockaddr*>(&remote_),
                 sizeof(remote_));
  pending_len_ = 0;
}

uint16_t UdpLink::remotePort() const { return ntohs(remote_.sin_port); }

}  // namespace fullact::sitl
