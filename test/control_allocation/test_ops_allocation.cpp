// fullact_eval's allocation ops and its .params reader (boards/eval/ops_allocation.cpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "ops_allocation.hpp"

using nlohmann::json;

namespace {

const std::string kHexa = std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params";

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const json& line) {
  json out;
  std::string why;
  EXPECT_FALSE(fullact::eval::evalAllocationOp(line, out, why)) << line.dump();
  return why;
}

json answer(const json& line) {
  json out;
  std::string why;
  EXPECT_TRUE(fullact::eval::evalAllocationOp(line, out, why)) << why;
  return out;
}

}  // namespace

TEST(OpsAllocation, AllocateHoverAndLateral) {
  const json out = answer({{"op", "allocate"},
                           {"airframe", kHexa},
                           {"force_N", {0, 0, -72.83}},
                           {"moment_Nm", {0, 0, 0}}});
  ASSERT_EQ(out["u"].size(), 6u);
  for (const auto& u : out["u"]) {
    EXPECT_NEAR(u.get<double>(), 72.83 / 136.997, 1e-4);
  }
  EXPECT_NEAR(out["force_N"][2].get<double>(), -72.83, 1e-3);
  EXPECT_FALSE(out["saturated"].get<bool>());

  // 30 N sideways is beyond the 18.5..22.3 N the airframe has: lateral gives way, moment stays 0.
  const json sat = answer({{"op", "allocate"},
                           {"airframe", kHexa},
                           {"force_N", {30, 0, -72.83}},
                           {"moment_Nm", {0, 0, 0}},
                           {"method", "prioritized"}});
  EXPECT_TRUE(sat["saturated"].get<bool>());
  EXPECT_NEAR(sat["force_N"][2].get<double>(), -72.83, 1e-3);
  EXPECT_GT(sat["force_N"][0].get<double>(), 18.0);
  EXPECT_LT(sat["force_N"][0].get<double>(), 22.4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sat["moment_Nm"][static_cast<size_t>(i)].get<double>(), 0.0, 1e-3);
  }

  // At hover weight the worst directions are 0, 120 and 240 deg (18.52 N); the opposite ones, 180
  // deg among them, face the cross-section's short edges (20.13 N) (docs/allocation.md).
  auto lateralMax = [](double direction) {
    return answer({{"op", "lateral_limit"},
                   {"airframe", kHexa},
                   {"normal_force_N", 72.83},
                   {"direction", direction}})["lateral_max_N"]
        .get<double>();
  };
  EXPECT_NEAR(lateralMax(0.0), 18.52, 0.01 * 18.52);
  EXPECT_NEAR(lateralMax(3.14159265358979), 20.13, 0.01 * 20.13);
}

TEST(OpsAllocation, BadLinesNameTheProblem) {
  EXPECT_NE(errorOf({{"op", "allocate"}, {"force_N", {0, 0, 0}}, {"moment_Nm", {0, 0, 0}}})
                .find("airframe"),
            std::string::npos);
  EXPECT_NE(
      errorOf(
          {{"op", "allocate"}, {"airframe", kHexa}, {"force_N", {0, 0}}, {"moment_Nm", {0, 0, 0}}})
          .find("force_N"),
      std::string::npos);
  EXPECT_NE(errorOf({{"op", "allocate"},
                     {"airframe", kHexa},
                     {"force_N", {0, 0, 0}},
                     {"moment_Nm", {0, 0, 0}},
                     {"method", "magic"}})
                .find("method"),
            std::string::npos);
  EXPECT_NE(errorOf({{"op", "lateral_limit"}, {"airframe", kHexa}, {"direction", 0}})
                .find("normal_force_N"),
            std::string::npos);
  EXPECT_NE(errorOf({{"op", "spin"}, {"airframe", kHexa}}).find("op"), std::string::npos);
  EXPECT_NE(errorOf({{"op", "lateral_limit"},
                     {"airframe", "/nonexistent.params"},
                     {"normal_force_N", 1},
                     {"direction", 0}})
                .find("cannot open"),
            std::string::npos);
}

TEST(OpsAllocation, MalformedFilesAreRefusedWithTheLine) {
  using fullact::eval::readAirframeFile;
  using fullact::eval::readAirframeParams;
  fullact::ParameterStore store;
  fullact::AirframeGeometry geometry;
  std::string why;
  EXPECT_FALSE(readAirframeParams(writeTemp("a.params", "1\t1\tCA_ROTOR_COUNT\n"), store, why));
  EXPECT_FALSE(readAirframeParams(writeTemp("b.params", "# c\n\n1\t1\tCA_ROTOR_COUNT\tsix\t6\n"),
                                  store, why));
  EXPECT_NE(why.find(":3:"), std::string::npos) << why;
  EXPECT_FALSE(readAirframeParams(
      writeTemp("c.params", "1\t1\tMPC_XY_P\t1\t9\n1\t1\tMPC_XY_P\t2\t9\n"), store, why));
  EXPECT_FALSE(readAirframeParams(writeTemp("d.params", "1\t1\tMPC_XY_P\tnan\t9\n"), store, why));
  // Well-formed but geometrically wrong: the validation message comes through.
  EXPECT_FALSE(readAirframeFile(
      writeTemp("e.params", "1\t1\tCA_ROTOR_COUNT\t1\t6\n1\t1\tCA_ROTOR0_AZ\t0\t9\n"), geometry,
      why));
  EXPECT_NE(why.find("e.params"), std::string::npos) << why;
  ASSERT_TRUE(readAirframeParams(kHexa, store, why)) << why;
  EXPECT_EQ(store.getInt(fullact::ParamId::CA_ROTOR_COUNT), 6);
  ASSERT_TRUE(readAirframeFile(kHexa, geometry, why)) << why;
  EXPECT_EQ(geometry.count, 6);
}
