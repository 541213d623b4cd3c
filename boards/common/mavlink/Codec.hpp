// MAVLink 2 framing: the serializer (payload truncated of trailing zeros, as MAVLink 2 requires)
// and a byte-stream parser that resynchronises on garbage, drops frames with a bad CRC, an unknown
// id, unsupported incompatibility flags or a signature (signing is not supported), and zero-fills
// truncated payloads to the message's full length. MAVLink 1 frames are accepted too (some ground
// stations greet with them).
//
// Firmware-safe: fixed-size buffers, no heap, no exceptions, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "Messages.hpp"

namespace fullact::mavlink {

constexpr uint8_t kStxV1 = 0xFE;
constexpr uint8_t kStxV2 = 0xFD;
constexpr size_t kHeaderLenV1 = 6;   // STX, len, seq, sysid, compid, msgid
constexpr size_t kHeaderLenV2 = 10;  // STX, len, incompat, compat, seq, sysid, compid, msgid[3]
constexpr size_t kChecksumLen = 2;
constexpr size_t kSignatureLen = 13;
constexpr uint8_t kIncompatSigned = 0x01;
constexpr size_t kMaxPayloadLen = 255;
constexpr size_t kMaxFrameLen = kHeaderLenV2 + kMaxPayloadLen + kChecksumLen + kSignatureLen;

struct FrameHeader {
  uint8_t sysid{1};
  uint8_t compid{1};
  uint8_t seq{0};
};

// A received message: header, id and the payload, zero-filled beyond what was sent.
struct Frame {
  uint32_t msgid{0};
  uint8_t sysid{0};
  uint8_t compid{0};
  uint8_t seq{0};
  uint8_t version{2};   // 1 or 2
  uint8_t wire_len{0};  // payload bytes that were on the wire
  std::array<uint8_t, kMaxPayloadLen> payload{};
};

// Writes one MAVLink 2 frame of the payload `payload[0..length)` of message `info` into `out` and
// returns its length. Trailing zero bytes are truncated, keeping at least one byte.
size_t encodeFrame(const MessageInfo& info, const uint8_t* payload, size_t length,
                   const FrameHeader& header, uint8_t* out);

// The frame of message `m` (a struct of Messages.hpp) into `out`; returns the frame length.
template <class M>
size_t encode(const M& m, const FrameHeader& header, std::array<uint8_t, kMaxFrameLen>& out) {
  constexpr const MessageInfo* info = findMessage(M::kId);
  static_assert(info != nullptr, "message not in the registry");
  std::array<uint8_t, kMaxPayloadLen> payload{};
  packPayload(m, payload.data());
  return encodeFrame(*info, payload.data(), info->length, header, out.data());
}

// Unpacks `frame` into `m` when it carries that message; false (m untouched) otherwise.
template <class M>
[[nodiscard]] bool decode(const Frame& frame, M& m) {
  if (frame.msgid != M::kId) {
    return false;
  }
  unpackPayload(frame.payload.data(), m);
  return true;
}

struct ParserStats {
  uint32_t frames{0};         // accepted
  uint32_t bad_crc{0};        // candidate frames of a known id whose CRC did not match
  uint32_t unknown_id{0};     // candidate frames of an id not in the registry
  uint32_t bad_flags{0};      // MAVLink 2 frames with unknown incompat flags or signed
  uint32_t skipped_bytes{0};  // bytes dropped while looking for a start byte
};

class Parser {
 public:
  // Feeds bytes; calls on_frame(const Frame&) for every accepted frame, in stream order.
  template <class F>
  void parse(const uint8_t* data, size_t n, F&& on_frame) {
    for (size_t i = 0; i < n; ++i) {
      if (count_ == buffer_.size()) {
        drop(1);  // cannot happen with a correct extract(); keeps the buffer bounded regardless
      }
      buffer_[count_++] = data[i];
      while (extract()) {
        on_frame(frame_);
      }
    }
  }

  const ParserStats& stats() const { return stats_; }
  void reset() { count_ = 0; }

 private:
  // Looks at the buffered bytes: true with frame_ filled when they start with a valid frame
  // (consumed); false when more bytes are needed. Invalid candidates are dropped one byte at a time
  // so a frame hidden behind a false start byte is still found.
  bool extract();
  void drop(size_t n);

  std::array<uint8_t, kMaxFrameLen> buffer_{};
  size_t count_{0};
  Frame frame_{};
  ParserStats stats_{};
};

}  // namespace fullact::mavlink
