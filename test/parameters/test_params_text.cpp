#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fullact/parameters/Parameters.hpp"

using namespace fullact;

namespace {

Result load(ParameterStore& p, const std::string& s, ParamLoadError* e,
            const ParamLoadOptions& o = ParamLoadOptions{}, size_t* applied = nullptr) {
  return loadParamsText(p, s.data(), s.size(), e, o, applied);
}

std::string write(const ParameterStore& p, const ParamWriteOptions& o = ParamWriteOptions{}) {
  size_t needed = 0;
  (void)writeParamsText(p, nullptr, 0, &needed, o);  // sizing: refused by design
  std::vector<char> buf(needed + 1);
  EXPECT_TRUE(writeParamsText(p, buf.data(), buf.size(), &needed, o).ok);
  return std::string(buf.data(), needed);
}

// True if every value of a equals b's.
bool sameValues(const ParameterStore& a, const ParameterStore& b) {
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamId id = static_cast<ParamId>(i);
    if (a.getFloat(id) != b.getFloat(id)) return false;
  }
  return true;
}

}  // namespace

TEST(ParamsText, LoadsQgcFile) {
  const std::string text =
      "# Onboard parameters for Vehicle 1\n"
      "#\n"
      "# Vehicle-Id Component-Id Name Value Type\n"
      "1\t1\tFA_ATT_MODE\t2\t6\n"
      "1\t1\tMPC_XY_P\t0.800000011920929\t9\r\n"
      "\n"
      "  1  1  MC_YAW_WEIGHT  0.7  9  \n"
      "1\t1\tMPC_TILTMAX_AIR\t3.5e1\t9";  // no newline at the end
  ParameterStore p;
  ParamLoadError e;
  size_t applied = 0;
  ASSERT_TRUE(load(p, text, &e, {}, &applied).ok) << e.line << " " << e.message;
  EXPECT_EQ(applied, 4u);
  ParamId att{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att));
  EXPECT_EQ(p.getInt(att), 2);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_XY_P), 0.8f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_YAW_WEIGHT), 0.7f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_TILTMAX_AIR), 35.f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_Z_P), 1.f);  // absent: untouched
}

TEST(ParamsText, RoundTripExact) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    ParameterStore a;
    for (size_t i = 0; i < kParamCount; ++i) {
      const ParamMeta& m = kParamMeta[i];
      std::uniform_real_distribution<float> d(m.min, m.max);
      float v = d(rng);
      if (m.type == ParamType::INT32) v = std::round(v);
      ASSERT_TRUE(a.set(static_cast<ParamId>(i), v).ok) << m.name;
    }
    const std::string text = write(a);
    ParameterStore b;
    ParamLoadError e;
    size_t applied = 0;
    ASSERT_TRUE(load(b, text, &e, {}, &applied).ok) << e.line << ": " << e.message;
    EXPECT_EQ(applied, kParamCount);
    EXPECT_TRUE(sameValues(a, b));
  }
}

TEST(ParamsText, OnlyChangedWritesDifferences) {
  ParameterStore a;
  ASSERT_TRUE(a.setFloat(ParamId::MC_ROLL_P, 7.f).ok);
  ASSERT_TRUE(a.setFloat(ParamId::MPC_THR_HOVER, 0.3f).ok);
  ParamWriteOptions o;
  o.only_changed = true;
  o.vehicle_id = 3;
  const std::string text = write(a, o);
  EXPECT_NE(text.find("3\t1\tMC_ROLL_P\t7\t9\n"), std::string::npos) << text;
  EXPECT_NE(text.find("MPC_THR_HOVER"), std::string::npos);
  EXPECT_EQ(text.find("MPC_XY_P"), std::string::npos);
  ParameterStore b;
  size_t applied = 0;
  ASSERT_TRUE(load(b, text, nullptr, {}, &applied).ok);
  EXPECT_EQ(applied, 2u);
  EXPECT_TRUE(sameValues(a, b));
}

TEST(ParamsText, WriterReportsSmallBuffer) {
  ParameterStore a;
  size_t needed = 0;
  char small[64];
  EXPECT_FALSE(writeParamsText(a, small, sizeof(small), &needed).ok);
  EXPECT_GT(needed, sizeof(small));
  EXPECT_EQ(small[sizeof(small) - 1], '\0');
  std::vector<char> exact(needed + 1);
  EXPECT_TRUE(writeParamsText(a, exact.data(), exact.size(), &needed).ok);
  EXPECT_EQ(std::strlen(exact.data()), needed);
  EXPECT_FALSE(writeParamsText(a, exact.data(), needed, &needed).ok);  // no room for the NUL
}

struct BadCase {
  const char* bad_line;
  const char* why;  // substring expected in the message
};

// A bad line anywhere (here line 4, after three valid lines) fails the whole file, names the line,
// and leaves the store exactly as it was.
TEST(ParamsText, MalformedFilesRejectedWhole) {
  const BadCase cases[] = {
      {"1\t1\tMPC_XY_P\t0.5", "too few"},
      {"1\t1\tMPC_XY_P\t0.5\t9\t9", "too many"},
      {"x\t1\tMPC_XY_P\t0.5\t9", "vehicle"},
      {"1\t300\tMPC_XY_P\t0.5\t9", "component"},
      {"1\t1\tMPC_XY_P\tabc\t9", "REAL32"},
      {"1\t1\tMPC_XY_P\t0.5x\t9", "REAL32"},
      {"1\t1\tMPC_XY_P\tnan\t9", "finite"},
      {"1\t1\tMPC_XY_P\tinf\t9", "finite"},
      {"1\t1\tMPC_XY_P\t2.5\t9", "maximum"},
      {"1\t1\tMPC_XY_P\t-1\t9", "minimum"},
      {"1\t1\tMPC_XY_P\t0.5\t6", "type does not match"},
      {"1\t1\tFA_ATT_MODE\t1\t9", "type does not match"},
      {"1\t1\tFA_ATT_MODE\t1.5\t6", "INT32"},
      {"1\t1\tFA_ATT_MODE\t9\t6", "maximum"},
      {"1\t1\tMPC_XY_P\t0.5\t4", "MAV_PARAM_TYPE"},
      {"1\t1\tMPC_XY_P\t0.5\tz", "type"},
      {"1\t1\tNOT_A_PARAM\t0.5\t9", "unknown"},
      {"1\t1\tTHIS_NAME_IS_TOO_LONG\t0.5\t9", "longer than 16"},
      {"1\t1\tMPC_Z_P\t0.5\t9", "twice"},
      {"garbage", "too few"},
  };
  const std::string good =
      "# header\n"
      "1\t1\tMPC_Z_P\t1.5\t9\n"
      "1\t1\tMC_ROLL_P\t5\t9\n";
  for (const BadCase& c : cases) {
    ParameterStore p;
    ASSERT_TRUE(p.setFloat(ParamId::MPC_XY_P, 1.25f).ok);
    const ParameterStore before = p;
    const uint32_t gen = p.generation();
    std::string file = good + c.bad_line + "\n1\t1\tMC_PITCH_P\t5\t9\n";
    // Put a blank line before the bad one so line counting includes blank lines.
    file = "\n" + file;
    ParamLoadError e;
    const Result r = load(p, file, &e);
    EXPECT_FALSE(r.ok) << c.bad_line;
    EXPECT_EQ(e.line, 5u) << c.bad_line;
    EXPECT_NE(std::string(e.message).find(c.why), std::string::npos)
        << c.bad_line << " -> " << e.message;
    EXPECT_TRUE(sameValues(p, before)) << c.bad_line;
    EXPECT_EQ(p.generation(), gen) << c.bad_line;
  }
}

TEST(ParamsText, ErrorNamesParameter) {
  ParameterStore p;
  ParamLoadError e;
  ASSERT_FALSE(load(p, "1\t1\tMPC_THR_HOVER\t0.95\t9\n", &e).ok);
  EXPECT_EQ(e.line, 1u);
  EXPECT_STREQ(e.name, "MPC_THR_HOVER");
}

TEST(ParamsText, UnknownNamesCanBeSkipped) {
  ParameterStore p;
  ParamLoadOptions o;
  o.ignore_unknown = true;
  size_t applied = 0;
  ParamLoadError e;
  ASSERT_TRUE(load(p, "1\t1\tATT_W_ACC\t0.2\t9\n1\t1\tMPC_Z_P\t0.5\t9\n", &e, o, &applied).ok);
  EXPECT_EQ(applied, 1u);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_Z_P), 0.5f);
  // Still strict about everything else.
  EXPECT_FALSE(load(p, "1\t1\tATT_W_ACC\t0.2\n", &e, o).ok);
}

TEST(ParamsText, EmptyAndCommentOnly) {
  ParameterStore p;
  ParamLoadError e;
  EXPECT_TRUE(load(p, "", &e).ok);
  EXPECT_TRUE(loadParamsText(p, nullptr, 0, &e).ok);
  EXPECT_TRUE(load(p, "# only\n#comments\n\n\r\n", &e).ok);
  const std::string with_nul("1\t1\tMPC_Z_P\t0.5\t9\n\0", 20);
  EXPECT_FALSE(load(p, with_nul, &e).ok);
}

// Random corruption of a valid file: either it still loads (and then equals what a clean parse of
// the same text gives) or it is refused with the store untouched.
TEST(ParamsText, RandomCorruptionIsAllOrNothing) {
  ParameterStore src;
  ASSERT_TRUE(src.setFloat(ParamId::MC_ROLL_P, 7.f).ok);
  const std::string clean = write(src);
  std::mt19937 rng(11);
  const char junk[] = "\t \n#x9.-e1A_";
  int refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string text = clean;
    for (int m = 0; m < 3; ++m) {
      text[rng() % text.size()] = junk[rng() % (sizeof(junk) - 1)];
    }
    ParameterStore p;
    ASSERT_TRUE(p.setFloat(ParamId::MPC_XY_P, 1.5f).ok);
    const ParameterStore before = p;
    ParamLoadError e;
    if (!load(p, text, &e).ok) {
      ++refused;
      EXPECT_TRUE(sameValues(p, before));
      EXPECT_GT(e.line, 0u);
    }
  }
  EXPECT_GT(refused, 100);
}

// A problem on a line names that line's parameter, or none: never the previous line's.
TEST(ParamsText, ErrorNamesOnlyItsOwnLine) {
  ParameterStore p;
  ParamLoadError e;
  EXPECT_FALSE(load(p, "1\t1\tMPC_XY_P\t1\t9\nx\t1\tMPC_Z_P\t1\t9\n", &e).ok);
  EXPECT_EQ(e.line, 2u);
  EXPECT_STREQ(e.message, "bad vehicle id");
  EXPECT_STREQ(e.name, "");  // the line failed before its name
  EXPECT_FALSE(load(p, "1\t1\tMPC_XY_P\t1\t9\n1\t1\tMPC_Z_P\t1\n", &e).ok);
  EXPECT_STREQ(e.name, "");
  EXPECT_FALSE(load(p, "1\t1\tMPC_XY_P\t1\t9\n1\t1\tMPC_Z_P\tx\t9\n", &e).ok);
  EXPECT_STREQ(e.name, "MPC_Z_P");
}

// Editors on Windows start a file with a UTF-8 byte order mark: it is not part of the first line.
TEST(ParamsText, ByteOrderMarkIsSkipped) {
  ParameterStore p;
  ParamLoadError e;
  ASSERT_TRUE(load(p, "\xEF\xBB\xBF# QGC\n1\t1\tMPC_XY_P\t1.5\t9\n", &e).ok) << e.message;
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_XY_P), 1.5f);
  ASSERT_TRUE(load(p,
                   "\xEF\xBB\xBF"
                   "1\t1\tMPC_Z_P\t0.5\t9\n",
                   &e)
                  .ok)
      << e.message;
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_Z_P), 0.5f);
  // Only at the start: elsewhere those bytes are not a field.
  EXPECT_FALSE(load(p, "1\t1\tMPC_XY_P\t1\t9\n\xEF\xBB\xBF# c\n", &e).ok);
  EXPECT_EQ(e.line, 2u);
}

// One file, one component: a line with another vehicle or component id is refused, naming it.
TEST(ParamsText, MixedIdsAreRefused) {
  ParameterStore p;
  ParamLoadError e;
  EXPECT_FALSE(load(p, "1\t1\tMPC_XY_P\t1\t9\n2\t1\tMPC_Z_P\t1\t9\n", &e).ok);
  EXPECT_EQ(e.line, 2u);
  EXPECT_STREQ(e.message, "vehicle id differs from the first parameter line's");
  EXPECT_STREQ(e.name, "MPC_Z_P");
  EXPECT_FALSE(load(p, "# c\n1\t1\tMPC_XY_P\t1\t9\n1\t154\tMPC_Z_P\t1\t9\n", &e).ok);
  EXPECT_EQ(e.line, 3u);
  EXPECT_STREQ(e.message, "component id differs from the first parameter line's");
  // Skipped unknown names count too: they are lines of the file all the same.
  ParamLoadOptions skip;
  skip.ignore_unknown = true;
  EXPECT_FALSE(load(p, "1\t1\tNOT_OURS\t1\t9\n1\t2\tMPC_Z_P\t1\t9\n", &e, skip).ok);
  EXPECT_TRUE(sameValues(p, ParameterStore{}));                                   // nothing applied
  EXPECT_TRUE(load(p, "3\t7\tMPC_XY_P\t1.25\t9\n3\t7\tMPC_Z_P\t1\t9\n", &e).ok);  // any one pair
}
