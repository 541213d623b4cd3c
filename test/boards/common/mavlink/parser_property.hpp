// The parser's contract on arbitrary bytes, shared by the libFuzzer target and the bounded random
// test: it never reads or writes outside its buffers (the sanitizers watch), and every frame it
// accepts is a known message that re-encodes to a frame the parser accepts with the same payload.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "Codec.hpp"

namespace fullact::mavlink::test {

// Returns the number of frames accepted; aborts when a property fails (fuzzers report aborts).
inline size_t checkParserOn(const uint8_t* data, size_t n) {
  Parser parser;
  size_t accepted = 0;
  // Uneven chunks: a frame split anywhere must still be found.
  size_t pos = 0;
  size_t chunk = 1;
  while (pos < n) {
    const size_t len = chunk < n - pos ? chunk : n - pos;
    parser.parse(data + pos, len, [&accepted](const Frame& f) {
      const MessageInfo* info = findMessage(f.msgid);
      if (info == nullptr) {
        std::abort();
      }
      std::array<uint8_t, kMaxFrameLen> out{};
      const size_t frame_len = encodeFrame(*info, f.payload.data(), info->length,
                                           FrameHeader{f.sysid, f.compid, f.seq}, out.data());
      Parser again;
      size_t seen = 0;
      again.parse(out.data(), frame_len, [&](const Frame& g) {
        ++seen;
        if (g.msgid != f.msgid || g.payload != f.payload) {
          std::abort();
        }
      });
      if (seen != 1) {
        std::abort();
      }
      ++accepted;
    });
    pos += len;
    chunk = chunk % 7 + 1 + (data[pos - 1] & 0x3F);
  }
  return accepted;
}

}  // namespace fullact::mavlink::test
