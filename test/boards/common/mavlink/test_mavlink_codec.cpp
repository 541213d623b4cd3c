// The MAVLink codec: CRC, compile-time layouts, hand-computed frames, truncation, the parser's
// resynchronisation and refusals, and a bounded random run of the fuzz property.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "Codec.hpp"
#include "parser_property.hpp"

namespace fullact::mavlink {
namespace {

// Bit-by-bit CRC-16/MCRF4XX (reflected polynomial 0x8408, init 0xFFFF): an implementation
// independent of the codec's byte-wise formula.
uint16_t referenceCrc(const std::vector<uint8_t>& bytes) {
  uint16_t crc = 0xFFFF;
  for (const uint8_t b : bytes) {
    crc = static_cast<uint16_t>(crc ^ b);
    for (int i = 0; i < 8; ++i) {
      crc = (crc & 1u) != 0 ? static_cast<uint16_t>((crc >> 1) ^ 0x8408) : crc >> 1;
    }
  }
  return crc;
}

// A hand-assembled MAVLink 2 frame: header, payload as given (not truncated), CRC over
// header[1..] + payload + crc_extra.
std::vector<uint8_t> handFrame(uint32_t id, uint8_t crc_extra, const std::vector<uint8_t>& payload,
                               uint8_t seq = 7, uint8_t sysid = 255, uint8_t compid = 190) {
  std::vector<uint8_t> f = {0xFD,
                            static_cast<uint8_t>(payload.size()),
                            0,
                            0,
                            seq,
                            sysid,
                            compid,
                            static_cast<uint8_t>(id & 0xFF),
                            static_cast<uint8_t>((id >> 8) & 0xFF),
                            static_cast<uint8_t>((id >> 16) & 0xFF)};
  for (const uint8_t b : payload) {  // (insert() trips a false -Warray-bounds in GCC 12)
    f.push_back(b);
  }
  std::vector<uint8_t> crc_input(f.begin() + 1, f.end());
  crc_input.push_back(crc_extra);
  const uint16_t crc = referenceCrc(crc_input);
  f.push_back(static_cast<uint8_t>(crc & 0xFF));
  f.push_back(static_cast<uint8_t>(crc >> 8));
  return f;
}

std::vector<Frame> parseAll(Parser& p, const std::vector<uint8_t>& bytes) {
  std::vector<Frame> out;
  p.parse(bytes.data(), bytes.size(), [&out](const Frame& f) { out.push_back(f); });
  return out;
}

std::vector<uint8_t> bytesOf(const std::array<uint8_t, kMaxFrameLen>& buf, size_t n) {
  return std::vector<uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

TEST(MavlinkCrc, MatchesTheStandardCheckValue) {
  // CRC-16/MCRF4XX of "123456789" is 0x6F91 (the catalogue's check value).
  const char* text = "123456789";
  EXPECT_EQ(crcAccumulate(reinterpret_cast<const uint8_t*>(text), 9, kCrcInit), 0x6F91);
  EXPECT_EQ(referenceCrc({'1', '2', '3', '4', '5', '6', '7', '8', '9'}), 0x6F91);
}

TEST(MavlinkCrc, ByteWiseEqualsBitWiseOnRandomData) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> data(rng() % 300);
    for (auto& b : data) {
      b = static_cast<uint8_t>(rng());
    }
    ASSERT_EQ(crcAccumulate(data.data(), data.size(), kCrcInit), referenceCrc(data));
  }
}

TEST(MavlinkLayout, CrcExtraOfPublishedMessages) {
  // CRC_EXTRA values published with the MAVLink XML (common.xml, minimal.xml, development.xml).
  EXPECT_EQ(MessageTraits<Heartbeat>::kLayout.crc_extra, 50);
  EXPECT_EQ(MessageTraits<ParamValue>::kLayout.crc_extra, 220);
  EXPECT_EQ(MessageTraits<CommandLong>::kLayout.crc_extra, 152);
  EXPECT_EQ(MessageTraits<Statustext>::kLayout.crc_extra, 83);
  EXPECT_EQ(MessageTraits<ProtocolVersion>::kLayout.crc_extra, 217);
}

TEST(MavlinkLayout, WireOrderSortsBySizeAndPutsExtensionsLast) {
  // HEARTBEAT: custom_mode (uint32) first, then the uint8 fields in XML order.
  constexpr auto hb = MessageTraits<Heartbeat>::kLayout;
  EXPECT_EQ(hb.offset[3], 0);  // custom_mode
  EXPECT_EQ(hb.offset[0], 4);  // type
  EXPECT_EQ(hb.offset[5], 8);  // mavlink_version
  EXPECT_EQ(hb.length, 9);
  // COMMAND_ACK: command, result on the base wire; extensions after them in XML order, unsorted
  // (result_param2 is int32 but comes after progress).
  constexpr auto ack = MessageTraits<CommandAck>::kLayout;
  EXPECT_EQ(ack.base_length, 3);
  EXPECT_EQ(ack.offset[2], 3);  // progress
  EXPECT_EQ(ack.offset[3], 4);  // result_param2
  EXPECT_EQ(ack.offset[5], 9);  // target_component
  EXPECT_EQ(ack.length, 10);
  // Each layout's offsets tile the payload without overlap.
  for (const MessageInfo& m : kMessages) {
    std::vector<int> owner(m.length, -1);
    for (size_t f = 0; f < m.field_count; ++f) {
      const size_t size = static_cast<size_t>(typeSize(m.fields[f].type)) * m.fields[f].count;
      for (size_t b = 0; b < size; ++b) {
        ASSERT_LT(m.offsets[f] + b, m.length) << m.name << "." << m.fields[f].name;
        ASSERT_EQ(owner[m.offsets[f] + b], -1) << m.name << "." << m.fields[f].name;
        owner[m.offsets[f] + b] = static_cast<int>(f);
      }
    }
    for (size_t b = 0; b < owner.size(); ++b) {
      EXPECT_NE(owner[b], -1) << m.name << " byte " << b;
    }
  }
}

TEST(MavlinkEncode, HeartbeatFrameByHand) {
  Heartbeat hb;
  hb.type = 2;        // MAV_TYPE_QUADROTOR
  hb.autopilot = 12;  // MAV_AUTOPILOT_PX4
  hb.base_mode = 0x81;
  hb.custom_mode = 0x00040000u | 0x04000000u;  // AUTO, MISSION (main 4 << 16, sub 4 << 24)
  hb.system_status = 4;
  hb.mavlink_version = 3;
  std::array<uint8_t, kMaxFrameLen> buf{};
  const size_t n = encode(hb, FrameHeader{1, 1, 42}, buf);
  const std::vector<uint8_t> payload = {0x00, 0x00, 0x04, 0x04, 2, 12, 0x81, 4, 3};
  // handFrame's defaults are a ground station's ids; the vehicle's are 1/1.
  EXPECT_EQ(bytesOf(buf, n), handFrame(0, 50, payload, 42, 1, 1));
}

TEST(MavlinkEncode, TrailingZerosAreTruncatedToOneByte) {
  CommandAck ack;
  ack.command = 400;
  ack.result = 0;
  std::array<uint8_t, kMaxFrameLen> buf{};
  size_t n = encode(ack, FrameHeader{1, 1, 0}, buf);
  EXPECT_EQ(bytesOf(buf, n), handFrame(77, 143, {0x90, 0x01}, 0, 1, 1));

  const ParamRequestList empty;  // all zero: one byte stays
  n = encode(empty, FrameHeader{1, 1, 3}, buf);
  EXPECT_EQ(bytesOf(buf, n), handFrame(21, 159, {0x00}, 3, 1, 1));
}

TEST(MavlinkEncode, FloatsAndSignedIntegersAreLittleEndian) {
  LocalPositionNed p;
  p.time_boot_ms = 0x01020304u;
  p.x = 1.0f;    // 0x3F800000
  p.vz = -2.0f;  // 0xC0000000
  std::array<uint8_t, kMaxFrameLen> buf{};
  const size_t n = encode(p, FrameHeader{1, 1, 0}, buf);
  const std::vector<uint8_t> payload = {0x04, 0x03, 0x02, 0x01, 0x00, 0x00, 0x80, 0x3F, 0, 0,
                                        0,    0,    0,    0,    0,    0,    0,    0,    0, 0,
                                        0,    0,    0,    0,    0x00, 0x00, 0x00, 0xC0};
  EXPECT_EQ(bytesOf(buf, n), handFrame(32, 185, payload, 0, 1, 1));

  GlobalPositionInt g;
  g.vz = -2;  // int16 0xFFFE at offset 24
  const size_t m = encode(g, FrameHeader{1, 1, 0}, buf);
  EXPECT_EQ(buf[kHeaderLenV2 + 24], 0xFE);
  EXPECT_EQ(buf[kHeaderLenV2 + 25], 0xFF);
  EXPECT_EQ(m, kHeaderLenV2 + 26 + kChecksumLen);  // hdg (last two bytes) is zero: truncated
}

TEST(MavlinkParser, DecodesAHandFrame) {
  // PARAM_SET FA_ATT_MODE = 2 (INT32 bytewise: the float field holds the int's bytes).
  std::vector<uint8_t> payload(23, 0);
  payload[0] = 2;  // param_value bytes of int32 2
  payload[4] = 1;  // target_system
  payload[5] = 1;  // target_component
  const char* id = "FA_ATT_MODE";
  std::memcpy(payload.data() + 6, id, std::strlen(id));
  payload[22] = 6;  // MAV_PARAM_TYPE_INT32
  Parser p;
  const auto frames = parseAll(p, handFrame(23, 168, payload));
  ASSERT_EQ(frames.size(), 1u);
  ParamSet ps;
  ASSERT_TRUE(decode(frames[0], ps));
  EXPECT_EQ(frames[0].sysid, 255);
  EXPECT_EQ(frames[0].compid, 190);
  EXPECT_EQ(frames[0].seq, 7);
  EXPECT_EQ(ps.target_system, 1);
  EXPECT_STREQ(ps.param_id.data(), "FA_ATT_MODE");
  int32_t v = 0;
  std::memcpy(&v, &ps.param_value, 4);
  EXPECT_EQ(v, 2);
  EXPECT_EQ(ps.param_type, 6);
  Heartbeat wrong;
  EXPECT_FALSE(decode(frames[0], wrong));
}

TEST(MavlinkParser, ZeroFillsTruncatedPayloads) {
  // COMMAND_LONG truncated after param1 (4 bytes): everything else reads as zero.
  Parser p;
  const auto frames = parseAll(p, handFrame(76, 152, {0x00, 0x00, 0x80, 0x3F}));
  ASSERT_EQ(frames.size(), 1u);
  CommandLong c;
  c.command = 99;
  c.param7 = 5.f;
  ASSERT_TRUE(decode(frames[0], c));
  EXPECT_EQ(c.param1, 1.0f);
  EXPECT_EQ(c.param7, 0.0f);
  EXPECT_EQ(c.command, 0);
  // A zero-length payload (node-mavlink truncates that far) is a valid all-zero message.
  const auto empty = parseAll(p, handFrame(21, 159, {}));
  ASSERT_EQ(empty.size(), 1u);
  EXPECT_EQ(empty[0].wire_len, 0);
}

TEST(MavlinkParser, ResynchronisesOnGarbageAndFalseStarts) {
  const auto good = handFrame(21, 159, {1, 1});
  // Garbage including start bytes whose "length" would swallow the good frame that follows.
  std::vector<uint8_t> stream = {0x00, 0x13, 0xFD, 0xF0, 0x00, 0x00, 0xFE, 0x77, 0xFD};
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), {0xFD, 0x05});              // a frame cut off...
  stream.insert(stream.end(), good.begin(), good.end());  // ...then another good one
  Parser p;
  // The cut-off header's length (5) swallows part of the last frame until enough bytes arrive; the
  // parser must wait for the bytes, then drop the false start and find the frame.
  auto frames = parseAll(p, stream);
  // Flush: more garbage lets every pending false start fail.
  const std::vector<uint8_t> tail(300, 0x55);
  const auto more = parseAll(p, tail);
  frames.insert(frames.end(), more.begin(), more.end());
  ASSERT_EQ(frames.size(), 2u);
  for (const Frame& f : frames) {
    EXPECT_EQ(f.msgid, 21u);
    EXPECT_EQ(f.payload[0], 1);
  }
}

TEST(MavlinkParser, DropsBadCrcUnknownIdSignedAndUnknownFlags) {
  const std::vector<uint8_t> good = handFrame(0, 50, {0, 0, 0, 0, 6, 8, 0, 0, 3});
  const std::vector<uint8_t> unknown = handFrame(9999, 0, {1, 2, 3});
  auto bad_crc = good;
  bad_crc[12] ^= 0x01;
  auto flagged = good;
  flagged[2] = 0x02;  // an incompat flag nobody defined
  auto signed_frame = handFrame(0, 50, {0, 0, 0, 0, 6, 8, 0, 0, 3});
  signed_frame[2] = kIncompatSigned;
  {
    std::vector<uint8_t> crc_input(signed_frame.begin() + 1, signed_frame.end() - 2);
    crc_input.push_back(50);
    const uint16_t crc = referenceCrc(crc_input);
    signed_frame[signed_frame.size() - 2] = static_cast<uint8_t>(crc & 0xFF);
    signed_frame[signed_frame.size() - 1] = static_cast<uint8_t>(crc >> 8);
    signed_frame.insert(signed_frame.end(), kSignatureLen, 0xAB);
  }
  std::vector<uint8_t> stream;
  using Bytes = std::vector<uint8_t>;
  for (const Bytes* part : std::initializer_list<const Bytes*>{&bad_crc, &good, &unknown, &good,
                                                               &flagged, &signed_frame, &good}) {
    stream.insert(stream.end(), part->begin(), part->end());
  }
  Parser p;
  const auto frames = parseAll(p, stream);
  ASSERT_EQ(frames.size(), 3u);
  for (const Frame& f : frames) {
    Heartbeat hb;
    ASSERT_TRUE(decode(f, hb));
    EXPECT_EQ(hb.type, 6);
    EXPECT_EQ(hb.autopilot, 8);
  }
  EXPECT_GE(p.stats().bad_crc, 1u);
  EXPECT_GE(p.stats().unknown_id, 1u);
  EXPECT_GE(p.stats().bad_flags, 2u);
}

TEST(MavlinkParser, AcceptsMavlink1AndLongerPayloads) {
  // MAVLink 1 HEARTBEAT: FE len seq sys comp id payload crc.
  std::vector<uint8_t> v1 = {0xFE, 9, 5, 255, 190, 0, 0, 0, 0, 0, 6, 8, 0, 0, 3};
  std::vector<uint8_t> crc_input(v1.begin() + 1, v1.end());
  crc_input.push_back(50);
  const uint16_t crc = referenceCrc(crc_input);
  v1.push_back(static_cast<uint8_t>(crc & 0xFF));
  v1.push_back(static_cast<uint8_t>(crc >> 8));
  // A newer EXTENDED_SYS_STATE with a third byte we do not know: the known two are kept.
  const auto longer = handFrame(245, 130, {1, 2, 3});
  Parser p;
  std::vector<uint8_t> stream = v1;
  stream.insert(stream.end(), longer.begin(), longer.end());
  const auto frames = parseAll(p, stream);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].version, 1);
  EXPECT_EQ(frames[0].seq, 5);
  Heartbeat hb;
  ASSERT_TRUE(decode(frames[0], hb));
  EXPECT_EQ(hb.mavlink_version, 3);
  ExtendedSysState es;
  ASSERT_TRUE(decode(frames[1], es));
  EXPECT_EQ(es.landed_state, 2);
  EXPECT_EQ(frames[1].payload[2], 0);  // beyond the known length: zero
}

TEST(MavlinkParser, EveryMessageRoundTripsWithRandomPayloads) {
  std::mt19937 rng(5);
  Parser p;
  std::array<uint8_t, kMaxFrameLen> buf{};
  for (int trial = 0; trial < 3000; ++trial) {
    const MessageInfo& m = kMessages[rng() % kMessageCount];
    std::array<uint8_t, kMaxPayloadLen> payload{};
    for (size_t i = 0; i < m.length; ++i) {
      payload[i] = (rng() % 3 == 0) ? 0 : static_cast<uint8_t>(rng());
    }
    const size_t n = encodeFrame(m, payload.data(), m.length,
                                 FrameHeader{static_cast<uint8_t>(rng()), 1, 9}, buf.data());
    std::vector<Frame> frames;
    p.parse(buf.data(), n, [&frames](const Frame& f) { frames.push_back(f); });
    ASSERT_EQ(frames.size(), 1u) << m.name;
    EXPECT_EQ(frames[0].msgid, m.id);
    EXPECT_EQ(frames[0].payload, payload) << m.name;
  }
  EXPECT_EQ(p.stats().bad_crc, 0u);
}

TEST(MavlinkParser, TypedRoundTripOfAFullMessage) {
  HomePosition h;
  h.latitude = 473977418;
  h.longitude = -85455939;
  h.altitude = 488000;
  h.q = {1.f, 0.f, 0.f, 0.f};
  h.approach_z = -0.5f;
  h.time_usec = 0x0102030405060708ull;
  std::array<uint8_t, kMaxFrameLen> buf{};
  const size_t n = encode(h, FrameHeader{}, buf);
  Parser p;
  HomePosition back;
  int count = 0;
  p.parse(buf.data(), n, [&](const Frame& f) { count += decode(f, back) ? 1 : 0; });
  ASSERT_EQ(count, 1);
  EXPECT_EQ(back.latitude, h.latitude);
  EXPECT_EQ(back.longitude, h.longitude);
  EXPECT_EQ(back.altitude, h.altitude);
  EXPECT_EQ(back.q, h.q);
  EXPECT_EQ(back.approach_z, h.approach_z);
  EXPECT_EQ(back.time_usec, h.time_usec);
}

// The fuzz property on bounded random streams: random bytes, and valid frames cut, spliced and
// corrupted at random (so the parser sees many near-valid frames, not only noise).
TEST(MavlinkParser, FuzzPropertyOnRandomStreams) {
  std::mt19937 rng(2024);
  std::array<uint8_t, kMaxFrameLen> buf{};
  size_t total_frames = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<uint8_t> stream;
    while (stream.size() < 2000) {
      if (rng() % 2 == 0) {
        for (int i = static_cast<int>(rng() % 40); i > 0; --i) {
          stream.push_back(static_cast<uint8_t>(rng()));
        }
      } else {
        const MessageInfo& m = kMessages[rng() % kMessageCount];
        std::array<uint8_t, kMaxPayloadLen> payload{};
        for (size_t i = 0; i < m.length; ++i) {
          payload[i] = static_cast<uint8_t>(rng());
        }
        size_t n = encodeFrame(m, payload.data(), m.length, FrameHeader{}, buf.data());
        if (rng() % 4 == 0) {
          buf[rng() % n] ^= static_cast<uint8_t>(1u << (rng() % 8));
        }
        if (rng() % 4 == 0) {
          n = rng() % n;
        }
        stream.insert(stream.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      }
    }
    total_frames += test::checkParserOn(stream.data(), stream.size());
  }
  EXPECT_GT(total_frames, 1000u);  // the streams did carry valid frames through
}

}  // namespace
}  // namespace fullact::mavlink
