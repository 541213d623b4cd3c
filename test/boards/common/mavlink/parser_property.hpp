// The parser's contract on arbitrary bytes, shared by the libFuzzer target and the bounded random
// test: it never reads or writes outside its buffers (the sanitizers watch), every frame it
// accepts is a known message that re-encodes to a frame the parser accepts with the same payload,
// and the frames do not depend on how the bytes arrive (in uneven chunks or all at once).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "Codec.hpp"

namespace fullact::mavlink::test {

// Returns the number of frames accepted; aborts when a property fails (fuzzers report aborts).
inline size_t checkParserOn(const uint8_t* data, size_t n) {
  Parser parser;
  size_t accepted = 0;
  std::vector<Frame> chunked;
  // Uneven chunks: a frame split anywhere must still be found.
  size_t pos = 0;
  size_t chunk = 1;
  while (pos < n) {
    const size_t len = chunk < n - pos ? chunk : n - pos;
    parser.parse(data + pos, len, [&accepted, &chunked](const Frame& f) {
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
      chunked.push_back(f);
    });
    pos += len;
    chunk = chunk % 7 + 1 + (data[pos - 1] & 0x3F);
  }
  Parser whole;
  size_t k = 0;
  whole.parse(data, n, [&](const Frame& f) {
    if (k >= chunked.size() || f.msgid != chunked[k].msgid || f.payload != chunked[k].payload) {
      std::abort();
    }
    ++k;
  });
  if (k != chunked.size()) {
    std::abort();
  }
  return accepted;
}

}  // namespace fullact::mavlink::test
