#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>
#include <string>

#include "fullact/parameters/Parameters.hpp"

using namespace fullact;

TEST(ParameterTable, NamesAreUniqueShortAndUppercase) {
  std::set<std::string> names;
  ASSERT_GT(kParamCount, 40u);
  for (size_t i = 0; i < kParamCount; ++i) {
    const std::string n = kParamMeta[i].name;
    EXPECT_LE(n.size(), kParamNameMaxLen) << n;
    EXPECT_FALSE(n.empty());
    for (char c : n) {
      EXPECT_TRUE((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') << n;
    }
    EXPECT_TRUE(names.insert(n).second) << "duplicate " << n;
  }
}

TEST(ParameterTable, DefaultsWithinBoundsAndDescribed) {
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamMeta& m = kParamMeta[i];
    EXPECT_LE(m.min, m.max) << m.name;
    EXPECT_GE(m.default_value, m.min) << m.name;
    EXPECT_LE(m.default_value, m.max) << m.name;
    EXPECT_GT(std::strlen(m.short_desc), 0u) << m.name;
    EXPECT_GT(std::strlen(m.group), 0u) << m.name;
    EXPECT_TRUE(validateParam(static_cast<ParamId>(i), m.default_value).ok) << m.name;
    if (m.enum_values[0] != '\0') {
      EXPECT_EQ(m.type, ParamType::INT32) << m.name;
    }
  }
}

// Every enumerated parameter lists exactly the integers of its range, in order.
TEST(ParameterTable, EnumValuesCoverTheRange) {
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamMeta& m = kParamMeta[i];
    if (m.enum_values[0] == '\0') {
      continue;
    }
    std::string s = m.enum_values;
    int expected = static_cast<int>(m.min);
    size_t start = 0;
    while (start <= s.size()) {
      size_t end = s.find(';', start);
      if (end == std::string::npos) end = s.size();
      const std::string item = s.substr(start, end - start);
      ASSERT_NE(item.find(':'), std::string::npos) << m.name << ": " << item;
      EXPECT_EQ(std::stoi(item.substr(0, item.find(':'))), expected) << m.name;
      ++expected;
      start = end + 1;
    }
    EXPECT_EQ(expected - 1, static_cast<int>(m.max)) << m.name;
  }
}

TEST(ParameterTable, Px4Defaults) {
  // PX4's defaults (docs/design.md, "Reference vehicles").
  ParameterStore p;
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_XY_P), 0.95f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_Z_VEL_P_ACC), 4.0f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_TILTMAX_AIR), 45.f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_THR_HOVER), 0.5f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_ROLL_P), 6.5f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_YAW_WEIGHT), 0.4f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_YAWRATE_MAX), 200.f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_ROLLRATE_D), 0.003f);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MC_YR_INT_LIM), 0.3f);
}

TEST(ParameterStore, FindByName) {
  ParamId id{};
  ASSERT_TRUE(findParam("MPC_XY_P", &id));
  EXPECT_EQ(id, ParamId::MPC_XY_P);
  EXPECT_FALSE(findParam("MPC_XY", &id));
  EXPECT_FALSE(findParam("mpc_xy_p", &id));
  EXPECT_FALSE(findParam("", &id));
  EXPECT_FALSE(findParam(nullptr, &id));
  for (size_t i = 0; i < kParamCount; ++i) {
    ASSERT_TRUE(findParam(kParamMeta[i].name, &id));
    EXPECT_EQ(static_cast<size_t>(id), i);
  }
}

TEST(ParameterStore, TypedSetValidatesAndKeepsOldValue) {
  ParameterStore p;
  EXPECT_TRUE(p.setFloat(ParamId::MPC_XY_P, 1.5f).ok);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_XY_P), 1.5f);
  EXPECT_FALSE(p.setFloat(ParamId::MPC_XY_P, 2.5f).ok);  // max 2
  EXPECT_FALSE(p.setFloat(ParamId::MPC_XY_P, -0.1f).ok);
  EXPECT_FALSE(p.setFloat(ParamId::MPC_XY_P, std::nanf("")).ok);
  EXPECT_FALSE(p.setFloat(ParamId::MPC_XY_P, INFINITY).ok);
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_XY_P), 1.5f);
  // Bounds are inclusive.
  EXPECT_TRUE(p.setFloat(ParamId::MPC_XY_P, 2.f).ok);
  EXPECT_TRUE(p.setFloat(ParamId::MPC_XY_P, 0.f).ok);
}

TEST(ParameterStore, IntegerParameters) {
  ParameterStore p;
  ParamId id{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &id));
  EXPECT_TRUE(p.setInt(id, 2).ok);
  EXPECT_EQ(p.getInt(id), 2);
  EXPECT_FALSE(p.setInt(id, 6).ok);
  EXPECT_FALSE(p.setInt(id, -1).ok);
  EXPECT_FALSE(p.set(id, 1.5f).ok);      // not integral
  EXPECT_FALSE(p.setFloat(id, 1.f).ok);  // wrong type
  EXPECT_FALSE(p.setInt(ParamId::MPC_XY_P, 1).ok);
  EXPECT_EQ(p.getInt(id), 2);
  EXPECT_TRUE(p.set(id, 3.f).ok);
  EXPECT_EQ(p.getInt(id), 3);
  EXPECT_FLOAT_EQ(p.getFloat(id), 3.f);
}

TEST(ParameterStore, ByNameAndLookupCallback) {
  ParameterStore p;
  EXPECT_TRUE(p.setByName("MC_YAW_P", 3.5f).ok);
  EXPECT_FALSE(p.setByName("MC_YAW_PP", 1.f).ok);
  EXPECT_FALSE(p.setByName("MC_YAW_P", 100.f).ok);
  float v = 0.f;
  ASSERT_TRUE(p.getByName("MC_YAW_P", &v));
  EXPECT_FLOAT_EQ(v, 3.5f);
  bool (*get)(void*, const char*, float*) = &ParameterStore::lookup;
  v = -1.f;
  ASSERT_TRUE(get(&p, "MPC_THR_HOVER", &v));
  EXPECT_FLOAT_EQ(v, 0.5f);
  EXPECT_FALSE(get(&p, "NOPE", &v));
  EXPECT_FALSE(get(nullptr, "MPC_THR_HOVER", &v));
}

TEST(ParameterStore, GenerationCountsOnlyChanges) {
  ParameterStore p;
  const uint32_t g0 = p.generation();
  const uint32_t gx0 = p.generation(ParamId::MPC_XY_P);
  const uint32_t gz0 = p.generation(ParamId::MPC_Z_P);
  EXPECT_TRUE(p.setFloat(ParamId::MPC_XY_P, 0.95f).ok);  // same value: no change
  EXPECT_EQ(p.generation(), g0);
  EXPECT_TRUE(p.setFloat(ParamId::MPC_XY_P, 1.f).ok);
  EXPECT_EQ(p.generation(), g0 + 1);
  EXPECT_EQ(p.generation(ParamId::MPC_XY_P), gx0 + 1);
  EXPECT_EQ(p.generation(ParamId::MPC_Z_P), gz0);
  EXPECT_FALSE(p.setFloat(ParamId::MPC_XY_P, 5.f).ok);  // refused: no change
  EXPECT_EQ(p.generation(), g0 + 1);
  p.resetToDefaults();
  EXPECT_EQ(p.generation(), g0 + 2);
  EXPECT_TRUE(p.isDefault(ParamId::MPC_XY_P));
}

// Random values: accepted exactly when inside the bounds (and integral for INT32); a refused value
// never changes the store.
TEST(ParameterStore, RandomSetsRespectBounds) {
  std::mt19937 rng(7);
  ParameterStore p;
  for (int k = 0; k < 20000; ++k) {
    const size_t i = rng() % kParamCount;
    const ParamMeta& m = kParamMeta[i];
    const ParamId id = static_cast<ParamId>(i);
    const float span = m.max - m.min + 1.f;
    std::uniform_real_distribution<float> d(m.min - 0.5f * span, m.max + 0.5f * span);
    float v = d(rng);
    if (m.type == ParamType::INT32 || (rng() % 4 == 0)) {
      v = std::round(v);
    }
    const float before = p.getFloat(id);
    const bool inside =
        v >= m.min && v <= m.max && (m.type == ParamType::FLOAT || v == std::trunc(v));
    const Result r = p.set(id, v);
    ASSERT_EQ(r.ok, inside) << m.name << " " << v;
    EXPECT_FLOAT_EQ(p.getFloat(id), inside ? v : before);
  }
}
