// Cross-check with an independent ULog parser: the npm package @foxglove/ulog (pinned in
// node/package.json, installed into the build tree by the ctest fixture sitl_log_npm_install) reads
// the .ulg of a synthetic flight log; topics, field names and types, and every mapped value must
// equal the CSV of the same log.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "LogTestSupport.hpp"

namespace {

nlohmann::json dump(const std::string& ulg, const std::string& json_out) {
  const std::string cmd = std::string("\"") + FULLACT_NODE_EXECUTABLE + "\" \"" +
                          FULLACT_ULOG_NODE_DIR + "/dump_ulog.js\" \"" + ulg + "\" > \"" +
                          json_out + "\"";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  return nlohmann::json::parse(log_test::readText(json_out));
}

double num(const nlohmann::json& v) {
  return v.is_null() ? std::nan("")
                     : (v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>());
}

// Every mapped field of every row of the foreign parser's topics against the CSV column; returns
// how many values were compared.
size_t compareWithCsv(const nlohmann::json& j, const log_test::Csv& csv) {
  size_t checked = 0;
  for (const auto& m : log_test::fieldMap()) {
    const auto& rows = j["topics"][m.topic];
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& v = rows[i][m.field];
      const double u = v.is_array() ? num(v.at(static_cast<size_t>(m.element))) : num(v);
      const double c = csv.value(i, m.column);
      EXPECT_TRUE(log_test::closeAsFloat(u, c))
          << m.topic << "." << m.field << "[" << m.element << "] row " << i << ": " << u << " vs "
          << m.column << " " << c;
      if (!log_test::closeAsFloat(u, c)) {
        return checked;  // one message is enough
      }
      ++checked;
    }
  }
  return checked;
}
}  // namespace

TEST(UlogForeignParser, TopicsFieldsAndValuesMatchCsv) {
  const std::string dir = log_test::tempDir("node");
  std::string err;
  const int n = 80;
  ASSERT_TRUE(log_test::writeSyntheticLog(dir, n, err)) << err;
  const nlohmann::json j = dump(dir + "/log.ulg", dir + "/log.json");
  const log_test::Csv csv = log_test::readCsv(dir + "/log.csv");
  ASSERT_EQ(csv.rows.size(), static_cast<size_t>(n));

  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["info"]["sys_name"], "FullAct SITL test");
  EXPECT_EQ(j["info"]["ver_hw"], "SITL");
  // The header map holds the last value seen in the definitions section: the initial set.
  EXPECT_EQ(j["parameters"]["FA_ATT_MODE"], 2);
  EXPECT_EQ(j["parameters"]["FA_TILT_ANG"], 7.5);
  ASSERT_EQ(j["parameter_changes"].size(), 1u);
  EXPECT_EQ(j["parameter_changes"][0]["name"], "FA_ATT_MODE");
  EXPECT_EQ(j["parameter_changes"][0]["value"], 3);
  ASSERT_EQ(j["logs"].size(), 2u);
  EXPECT_EQ(j["logs"][0]["message"], "FA_ATT_MODE -> 3");
  EXPECT_EQ(j["logs"][0]["timestamp"], 400000);
  EXPECT_EQ(j["logs"][1]["message"], "end");

  for (const auto& [topic, fields] : log_test::expectedFields()) {
    ASSERT_TRUE(j["formats"].contains(topic)) << topic;
    std::vector<std::string> names;
    for (const auto& f : j["formats"][topic]) {
      names.push_back(f["name"].get<std::string>());
    }
    EXPECT_EQ(names, fields) << topic;
    ASSERT_TRUE(j["topics"].contains(topic)) << topic;
    EXPECT_EQ(j["topics"][topic].size(), static_cast<size_t>(n)) << topic;
  }
  EXPECT_EQ(j["formats"].size(), log_test::expectedFields().size());
  EXPECT_EQ(j["formats"]["actuator_motors"][2]["array"], 12);
  EXPECT_EQ(j["formats"]["vehicle_attitude"][2]["type"], "float");
  EXPECT_EQ(j["formats"]["vehicle_attitude"][2]["array"], 4);

  // Rows come back in timestamp order; with equal timestamps in file order, so row i is sample i.
  const size_t checked = compareWithCsv(j, csv);
  EXPECT_EQ(checked, log_test::fieldMap().size() * static_cast<size_t>(n));
  // Flags and the constant validity bits.
  EXPECT_EQ(j["topics"]["vehicle_local_position"][3]["xy_valid"], true);
  EXPECT_EQ(j["topics"]["fullact_status"][10]["lateral_thrust_bounded"], true);
  EXPECT_EQ(j["topics"]["fullact_status"][11]["lateral_thrust_bounded"], false);
}

#ifdef FULLACT_SITL_BIN
// The same cross-check on a real flight: fullact_sitl's own flight.ulg against its flight.csv.
TEST(UlogForeignParser, RealSitlFlightMatchesCsv) {
  const std::string dir = log_test::tempDir("node_sitl");
  const std::string cmd = std::string(FULLACT_SITL_BIN) + " --quiet --set FA_ATT_MODE=1 --out \"" +
                          dir + "\" > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json j = dump(dir + "/flight.ulg", dir + "/flight.json");
  const log_test::Csv csv = log_test::readCsv(dir + "/flight.csv");
  ASSERT_GT(csv.rows.size(), 1000u);
  EXPECT_EQ(j["info"]["sys_name"], "FullAct SITL");
  EXPECT_EQ(j["parameters"]["FA_ATT_MODE"], 1);
  for (const auto& [topic, fields] : log_test::expectedFields()) {
    ASSERT_TRUE(j["topics"].contains(topic)) << topic;
    EXPECT_EQ(j["topics"][topic].size(), csv.rows.size()) << topic;
  }
  const size_t checked = compareWithCsv(j, csv);
  EXPECT_EQ(checked, log_test::fieldMap().size() * csv.rows.size());
}
#endif
