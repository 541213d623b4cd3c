// UlogWriter: exact bytes of every message kind (hand-built from the ULog specification), refusals
// that leave the file untouched, and a random round trip through the test's own reader.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "UlogReader.hpp"
#include "log/UlogWriter.hpp"

using fullact::sitl::UlogField;
using fullact::sitl::UlogLevel;
using fullact::sitl::UlogRow;
using fullact::sitl::UlogType;
using fullact::sitl::UlogWriter;

namespace {

std::vector<uint8_t> bytesOf(const UlogWriter& w) {
  const std::string& s = w.pending();
  return std::vector<uint8_t>(s.begin(), s.end());
}

// Message bytes: uint16 size LE, type, payload.
std::vector<uint8_t> msg(char type, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> m(3 + payload.size());
  m[0] = static_cast<uint8_t>(payload.size() & 0xFF);
  m[1] = static_cast<uint8_t>(payload.size() >> 8);
  m[2] = static_cast<uint8_t>(type);
  std::copy(payload.begin(), payload.end(), m.begin() + 3);
  return m;
}

std::vector<uint8_t> str(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

std::vector<uint8_t> cat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const std::vector<UlogField> kSimple = {
    {UlogType::UInt64, "timestamp", 0}, {UlogType::Float, "xyz", 3}, {UlogType::Int32, "n", 0}};

}  // namespace

TEST(UlogWriter, HeaderAndFlagBitsAreExactBytes) {
  UlogWriter w(0x0102030405060708ull);
  std::vector<uint8_t> expect = {'U',  'L',  'o',  'g',  0x01, 0x12, 0x35, 0x01,
                                 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  expect = cat(expect, msg('B', std::vector<uint8_t>(40, 0)));
  EXPECT_EQ(bytesOf(w), expect);
  EXPECT_EQ(bytesOf(w).size(), 16u + 3u + 40u);
  EXPECT_FALSE(w.inDataSection());
}

TEST(UlogWriter, DefinitionAndDataMessagesAreExactBytes) {
  UlogWriter w(0);
  const size_t head = bytesOf(w).size();
  std::string err;
  ASSERT_TRUE(w.addFormat("t", kSimple, err)) << err;
  EXPECT_EQ(w.formatSize("t"), 8u + 12u + 4u);
  ASSERT_TRUE(w.addInfo("sys_name", std::string("ab"), err)) << err;
  ASSERT_TRUE(w.addInfo("ver_n", int32_t{-2}, err)) << err;
  ASSERT_TRUE(w.addParameter("P_F", 1.5f, err)) << err;
  ASSERT_TRUE(w.addParameter("P_I", int32_t{258}, err)) << err;
  const int id = w.addSubscription("t", 3, err);
  ASSERT_EQ(id, 0) << err;
  EXPECT_TRUE(w.inDataSection());
  UlogRow r;
  const float xyz[3] = {1.f, -2.f, 0.5f};
  r.u64(0x1122).f32Array(xyz, 3).i32(7);
  ASSERT_TRUE(w.writeData(id, r, err)) << err;
  ASSERT_TRUE(w.addParameter("P_F", -1.f, err)) << err;  // a change in the data section
  ASSERT_TRUE(w.writeLoggedString(UlogLevel::Info, 0x10, "hi", err)) << err;

  std::vector<uint8_t> e;
  e = cat(e, msg('F', str("t:uint64_t timestamp;float[3] xyz;int32_t n;")));
  e = cat(e, msg('I', cat(cat({16}, str("char[2] sys_name")), str("ab"))));
  e = cat(e, msg('I', cat(cat({13}, str("int32_t ver_n")), {0xFE, 0xFF, 0xFF, 0xFF})));
  e = cat(e, msg('P', cat(cat({9}, str("float P_F")), {0x00, 0x00, 0xC0, 0x3F})));     // 1.5f
  e = cat(e, msg('P', cat(cat({11}, str("int32_t P_I")), {0x02, 0x01, 0x00, 0x00})));  // 258
  e = cat(e, msg('A', cat({3, 0, 0}, str("t"))));
  e = cat(e, msg('D', {0,    0,                                                     // msg_id
                       0x22, 0x11, 0,    0,    0,    0,    0,    0,                 // timestamp
                       0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0,              // 1, -2
                       0x00, 0x00, 0x00, 0x3F, 0x07, 0x00, 0x00, 0x00}));           // 0.5, 7
  e = cat(e, msg('P', cat(cat({9}, str("float P_F")), {0x00, 0x00, 0x80, 0xBF})));  // -1.0f
  e = cat(e, msg('L', {'6', 0x10, 0, 0, 0, 0, 0, 0, 0, 'h', 'i'}));
  const std::vector<uint8_t> all = bytesOf(w);
  ASSERT_GE(all.size(), head);
  EXPECT_EQ(std::vector<uint8_t>(all.begin() + static_cast<long>(head), all.end()), e);
}

TEST(UlogWriter, RefusalsNameTheProblemAndWriteNothing) {
  UlogWriter w(0);
  std::string err;
  ASSERT_TRUE(w.addFormat("ok", kSimple, err));
  const size_t before = w.pending().size();
  auto refused = [&](bool ok, const char* needle) {
    EXPECT_FALSE(ok);
    EXPECT_NE(err.find(needle), std::string::npos) << err;
    EXPECT_EQ(w.pending().size(), before) << "refused call wrote bytes: " << needle;
    err.clear();
  };
  refused(w.addFormat("no_ts", {{UlogType::Float, "x", 0}}, err), "timestamp");
  refused(w.addFormat("ts_float", {{UlogType::Float, "timestamp", 0}}, err), "timestamp");
  refused(w.addFormat("ts_arr", {{UlogType::UInt64, "timestamp", 2}}, err), "timestamp");
  refused(w.addFormat("ok", kSimple, err), "twice");
  refused(w.addFormat("bad name", kSimple, err), "invalid format name");
  refused(w.addFormat("", kSimple, err), "invalid format name");
  refused(w.addFormat("dup",
                      {{UlogType::UInt64, "timestamp", 0},
                       {UlogType::Float, "a", 0},
                       {UlogType::Float, "a", 0}},
                      err),
          "twice");
  refused(
      w.addFormat("badf", {{UlogType::UInt64, "timestamp", 0}, {UlogType::Float, "a;b", 0}}, err),
      "invalid field name");
  refused(w.addFormat("neg", {{UlogType::UInt64, "timestamp", 0}, {UlogType::Float, "a", -1}}, err),
          "negative");
  refused(
      w.addFormat("huge", {{UlogType::UInt64, "timestamp", 0}, {UlogType::Double, "a", 9000}}, err),
      "too large");
  refused(w.addInfo("bad key", std::string("x"), err), "invalid info key");
  refused(w.addInfo("big", std::string(70000, 'x'), err), "too long");
  refused(w.addParameter("A-B", 1.f, err), "invalid parameter name");
  EXPECT_EQ(w.addSubscription("missing", 0, err), -1);
  refused(false, "undefined format");

  const int id = w.addSubscription("ok", 0, err);
  ASSERT_EQ(id, 0);
  const size_t after_sub = w.pending().size();
  auto refusedData = [&](bool ok, const char* needle) {
    EXPECT_FALSE(ok);
    EXPECT_NE(err.find(needle), std::string::npos) << err;
    EXPECT_EQ(w.pending().size(), after_sub);
    err.clear();
  };
  refusedData(w.addFormat("late", kSimple, err), "after the data section");
  refusedData(w.addInfo("late", std::string("x"), err), "after the data section");
  refusedData(w.addInfo("late", 1.f, err), "after the data section");
  UlogRow r;
  const float xyz[3] = {0, 0, 0};
  r.u64(1).f32Array(xyz, 3);  // missing the int32
  refusedData(w.writeData(id, r, err), "does not match");
  r.clear();
  r.u64(1).f32Array(xyz, 3).u32(1);  // uint32 where int32 is declared
  refusedData(w.writeData(id, r, err), "does not match");
  r.clear();
  r.u64(1).f32Array(xyz, 3).i32(1).i32(2);  // one element too many
  refusedData(w.writeData(id, r, err), "does not match");
  r.clear();
  r.u64(1).f32Array(xyz, 3).i32(1);
  refusedData(w.writeData(1, r, err), "unknown msg_id");
  refusedData(w.writeData(-1, r, err), "unknown msg_id");
  refusedData(w.writeLoggedString(UlogLevel::Err, 0, std::string(70000, 'x'), err), "too long");
  EXPECT_TRUE(w.writeData(id, r, err)) << err;
}

TEST(UlogWriter, TypeTable) {
  const std::pair<UlogType, std::pair<const char*, size_t>> table[] = {
      {UlogType::Int8, {"int8_t", 1}},   {UlogType::UInt8, {"uint8_t", 1}},
      {UlogType::Int16, {"int16_t", 2}}, {UlogType::UInt16, {"uint16_t", 2}},
      {UlogType::Int32, {"int32_t", 4}}, {UlogType::UInt32, {"uint32_t", 4}},
      {UlogType::Int64, {"int64_t", 8}}, {UlogType::UInt64, {"uint64_t", 8}},
      {UlogType::Float, {"float", 4}},   {UlogType::Double, {"double", 8}},
      {UlogType::Bool, {"bool", 1}},     {UlogType::Char, {"char", 1}}};
  for (const auto& t : table) {
    EXPECT_STREQ(fullact::sitl::ulogTypeName(t.first), t.second.first);
    EXPECT_EQ(fullact::sitl::ulogTypeSize(t.first), t.second.second);
  }
}

// Random formats (every numeric type, scalars and arrays) and random rows: what the independent
// reader decodes equals what was written, and each data message has exactly the format's size.
TEST(UlogWriter, RandomRoundTripThroughIndependentReader) {
  std::mt19937 rng(12345);
  const UlogType types[] = {UlogType::Int8,   UlogType::UInt8,  UlogType::Int16,  UlogType::UInt16,
                            UlogType::Int32,  UlogType::UInt32, UlogType::UInt64, UlogType::Float,
                            UlogType::Double, UlogType::Bool};
  for (int trial = 0; trial < 200; ++trial) {
    UlogWriter w(static_cast<uint64_t>(trial));
    std::string err;
    const int n_formats = 1 + static_cast<int>(rng() % 4);
    std::vector<std::vector<UlogField>> defs;
    for (int f = 0; f < n_formats; ++f) {
      std::vector<UlogField> fields = {{UlogType::UInt64, "timestamp", 0}};
      const int n_fields = 1 + static_cast<int>(rng() % 8);
      for (int k = 0; k < n_fields; ++k) {
        const UlogType t = types[rng() % (sizeof(types) / sizeof(types[0]))];
        const int arr = (rng() % 3 == 0) ? 1 + static_cast<int>(rng() % 12) : 0;
        fields.push_back({t, "f" + std::to_string(k), arr});
      }
      ASSERT_TRUE(w.addFormat("topic_" + std::to_string(f), fields, err)) << err;
      defs.push_back(fields);
    }
    for (int f = 0; f < n_formats; ++f) {
      ASSERT_EQ(w.addSubscription("topic_" + std::to_string(f), 0, err), f) << err;
    }
    // expected[f][row][field] = element values as double
    std::vector<std::vector<std::vector<std::vector<double>>>> expected(
        static_cast<size_t>(n_formats));
    for (int row = 0; row < 20; ++row) {
      const size_t f = rng() % static_cast<size_t>(n_formats);
      UlogRow r;
      std::vector<std::vector<double>> vals;
      for (const UlogField& fd : defs[f]) {
        std::vector<double> v;
        const int count = fd.array_length == 0 ? 1 : fd.array_length;
        for (int i = 0; i < count; ++i) {
          const uint32_t x = static_cast<uint32_t>(rng());
          switch (fd.type) {
            case UlogType::Int8:
              r.i8(static_cast<int8_t>(x));
              v.push_back(static_cast<int8_t>(x));
              break;
            case UlogType::UInt8:
              r.u8(static_cast<uint8_t>(x));
              v.push_back(static_cast<uint8_t>(x));
              break;
            case UlogType::Int16:
              r.i16(static_cast<int16_t>(x));
              v.push_back(static_cast<int16_t>(x));
              break;
            case UlogType::UInt16:
              r.u16(static_cast<uint16_t>(x));
              v.push_back(static_cast<uint16_t>(x));
              break;
            case UlogType::Int32:
              r.i32(static_cast<int32_t>(x));
              v.push_back(static_cast<int32_t>(x));
              break;
            case UlogType::UInt32:
              r.u32(x);
              v.push_back(x);
              break;
            case UlogType::UInt64:
              r.u64(x);
              v.push_back(x);
              break;
            case UlogType::Float: {
              const float fv = static_cast<float>(x) * 1e-3f - 1e6f;
              r.f32(fv);
              v.push_back(fv);
              break;
            }
            case UlogType::Double: {
              const double dv = static_cast<double>(x) * 1e-7 - 100.0;
              r.f64(dv);
              v.push_back(dv);
              break;
            }
            case UlogType::Bool:
              r.boolean(x & 1u);
              v.push_back(x & 1u);
              break;
            default: FAIL();
          }
        }
        vals.push_back(v);
      }
      ASSERT_TRUE(w.writeData(static_cast<int>(f), r, err)) << err;
      expected[f].push_back(vals);
    }
    ulog_test::File file;
    ASSERT_TRUE(ulog_test::parse(bytesOf(w), file, err)) << err;
    EXPECT_EQ(file.start_timestamp, static_cast<uint64_t>(trial));
    for (int f = 0; f < n_formats; ++f) {
      const std::string name = "topic_" + std::to_string(f);
      const auto& rows = file.data[name];
      ASSERT_EQ(rows.size(), expected[static_cast<size_t>(f)].size());
      ASSERT_EQ(file.formats[name].size, w.formatSize(name));
      for (size_t i = 0; i < rows.size(); ++i) {
        for (size_t k = 0; k < defs[static_cast<size_t>(f)].size(); ++k) {
          EXPECT_EQ(rows[i].values.at(defs[static_cast<size_t>(f)][k].name),
                    expected[static_cast<size_t>(f)][i][k]);
        }
      }
    }
  }
}
