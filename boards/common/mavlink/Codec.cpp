#include "Codec.hpp"

#include <cstring>

namespace fullact::mavlink {

size_t encodeFrame(const MessageInfo& info, const uint8_t* payload, size_t length,
                   const FrameHeader& header, uint8_t* out) {
  size_t len = length < kMaxPayloadLen ? length : kMaxPayloadLen;
  while (len > 1 && payload[len - 1] == 0) {
    --len;
  }
  out[0] = kStxV2;
  out[1] = static_cast<uint8_t>(len);
  out[2] = 0;  // incompat flags: unsigned
  out[3] = 0;  // compat flags
  out[4] = header.seq;
  out[5] = header.sysid;
  out[6] = header.compid;
  out[7] = static_cast<uint8_t>(info.id & 0xFF);
  out[8] = static_cast<uint8_t>((info.id >> 8) & 0xFF);
  out[9] = static_cast<uint8_t>((info.id >> 16) & 0xFF);
  std::memcpy(out + kHeaderLenV2, payload, len);
  uint16_t crc = crcAccumulate(out + 1, kHeaderLenV2 - 1 + len, kCrcInit);
  crc = crcAccumulate(info.crc_extra, crc);
  out[kHeaderLenV2 + len] = static_cast<uint8_t>(crc & 0xFF);
  out[kHeaderLenV2 + len + 1] = static_cast<uint8_t>(crc >> 8);
  return kHeaderLenV2 + len + kChecksumLen;
}

void Parser::drop(size_t n) {
  if (n >= count_) {
    count_ = 0;
    return;
  }
  std::memmove(buffer_.data(), buffer_.data() + n, count_ - n);
  count_ -= n;
}

bool Parser::extract() {
  while (count_ > 0) {
    const uint8_t stx = buffer_[0];
    if (stx != kStxV1 && stx != kStxV2) {
      size_t skip = 1;
      while (skip < count_ && buffer_[skip] != kStxV1 && buffer_[skip] != kStxV2) {
        ++skip;
      }
      stats_.skipped_bytes += static_cast<uint32_t>(skip);
      drop(skip);
      continue;
    }
    const bool v2 = stx == kStxV2;
    const size_t header_len = v2 ? kHeaderLenV2 : kHeaderLenV1;
    if (count_ < header_len) {
      return false;
    }
    const uint8_t len = buffer_[1];
    uint32_t msgid = 0;
    bool signed_frame = false;
    if (v2) {
      const uint8_t incompat = buffer_[2];
      if ((incompat & ~kIncompatSigned) != 0) {
        ++stats_.bad_flags;
        drop(1);
        continue;
      }
      signed_frame = (incompat & kIncompatSigned) != 0;
      msgid = static_cast<uint32_t>(buffer_[7]) | (static_cast<uint32_t>(buffer_[8]) << 8) |
              (static_cast<uint32_t>(buffer_[9]) << 16);
    } else {
      msgid = buffer_[5];
    }
    const size_t frame_len = header_len + len + kChecksumLen + (signed_frame ? kSignatureLen : 0);
    if (count_ < frame_len) {
      return false;
    }
    const MessageInfo* info = findMessage(msgid);
    if (info == nullptr) {
      ++stats_.unknown_id;
      drop(1);
      continue;
    }
    uint16_t crc = crcAccumulate(buffer_.data() + 1, header_len - 1 + len, kCrcInit);
    crc = crcAccumulate(info->crc_extra, crc);
    const size_t c = header_len + len;
    const uint16_t received =
        static_cast<uint16_t>(buffer_[c] | static_cast<uint16_t>(buffer_[c + 1] << 8));
    if (crc != received) {
      ++stats_.bad_crc;
      drop(1);
      continue;
    }
    if (signed_frame) {
      // A valid frame we cannot authenticate: consumed, not delivered.
      ++stats_.bad_flags;
      drop(frame_len);
      continue;
    }
    frame_.msgid = msgid;
    frame_.version = v2 ? 2 : 1;
    frame_.wire_len = len;
    frame_.seq = buffer_[v2 ? 4 : 2];
    frame_.sysid = buffer_[v2 ? 5 : 3];
    frame_.compid = buffer_[v2 ? 6 : 4];
    // A longer payload than we know (a newer message version) keeps only the fields we know.
    const size_t keep = len < info->length ? len : info->length;
    std::memcpy(frame_.payload.data(), buffer_.data() + header_len, keep);
    std::memset(frame_.payload.data() + keep, 0, frame_.payload.size() - keep);
    drop(frame_len);
    ++stats_.frames;
    return true;
  }
  return false;
}

}  // namespace fullact::mavlink
