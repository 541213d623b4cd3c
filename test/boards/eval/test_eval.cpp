// fullact_eval: request parsing, results against the generators' worked numbers, error lines, and
// the executable end to end over a pipe.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval_setpoint.hpp"
#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "fullact/common/math.hpp"
#include "fullact/thrust_setpoint/ThrustSetpointGenerator.hpp"

using fullact::eval::evalLine;
using nlohmann::json;

namespace {
json run(const std::string& line) { return json::parse(evalLine(line)); }
}  // namespace

TEST(FullactEval, WorkedMinimumTiltNumbers) {
  // docs/design.md, "Reference figures": acceleration (1, 1, 0) with a 0.5 m/s^2 lateral limit, in
  // acceleration units.
  const json out =
      run(R"({"mode":"min_tilt","thrust":[1,1,-9.80665],"lat_max":0.5,"proj":"setpoint"})");
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_NEAR(fullact::rad2deg(out["tilt"].get<float>()), 5.313f, 2e-3f);
  EXPECT_NEAR(out["tilt_dir"].get<float>(), fullact::kPi / 4.f, 1e-5f);
  EXPECT_FALSE(out["lateral_bounded"].get<bool>());
  const json full = run(R"({"mode":"full_tilt","thrust":[1,1,-9.80665]})");
  EXPECT_NEAR(fullact::rad2deg(full["tilt"].get<float>()), 8.206f, 2e-3f);
}

TEST(FullactEval, Method1OnLevelAttitude) {
  const json out = run(
      R"({"mode":"zero_tilt","thrust":[0.3,0.4,-0.5],"lat_max":0.25,"thr_mode":"keep_vertical"})");
  const auto b = out["thrust_body"];
  EXPECT_NEAR(b[0].get<float>(), 0.15f, 1e-6f);
  EXPECT_NEAR(b[1].get<float>(), 0.2f, 1e-6f);
  EXPECT_NEAR(b[2].get<float>(), -0.5f, 1e-6f);
  EXPECT_TRUE(out["lateral_bounded"].get<bool>());
  const json q = out["q_sp"];
  EXPECT_NEAR(q[0].get<float>(), 1.f, 1e-6f);
}

TEST(FullactEval, FixedTiltAndAttitudeKeys) {
  const json ft =
      run(R"({"mode":"fixed_tilt","thrust":[0,0,-0.5],"tilt_angle":0.2,"tilt_dir":1.0,"yaw":2.0})");
  EXPECT_NEAR(ft["tilt"].get<float>(), 0.2f, 1e-5f);
  EXPECT_NEAR(ft["tilt_dir"].get<float>(), 1.0f, 1e-4f);
  const json fa =
      run(R"({"mode":"fixed_attitude","thrust":[0,0,-0.5],"roll":0.1,"pitch":-0.2,"yaw":0.5})");
  EXPECT_NEAR(fa["euler"][0].get<float>(), 0.1f, 1e-5f);
  EXPECT_NEAR(fa["euler"][1].get<float>(), -0.2f, 1e-5f);
  EXPECT_NEAR(fa["euler"][2].get<float>(), 0.5f, 1e-5f);
}

TEST(FullactEval, BadLinesGetAnErrorNamingTheProblem) {
  const std::pair<const char*, const char*> cases[] = {
      {"not json", "malformed JSON"},
      {"[1,2,3]", "JSON object"},
      {R"({"mode":"full_tilt"})", "thrust"},
      {R"({"thrust":[0,0]})", "thrust"},
      {R"({"thrust":[0,"a",0]})", "thrust"},
      {R"({"thrust":[0,0,-0.5],"mode":"sideways"})", "mode"},
      {R"({"thrust":[0,0,-0.5],"thr_mode":"clip"})", "thr_mode"},
      {R"({"thrust":[0,0,-0.5],"proj":"body"})", "proj"},
      {R"({"thrust":[0,0,-0.5],"lat_max":-1})", "lat_max"},
      {R"({"thrust":[0,0,-0.5],"tilt_angle":2})", "tilt_angle"},
      {R"({"thrust":[0,0,-0.5],"hover":0})", "hover"},
      {R"({"thrust":[0,0,-0.5],"q":[0,0,0,0]})", "q"},
      {R"({"thrust":[0,0,-0.5],"yaw":"north"})", "yaw"},
      {R"({"thrust":[0,0,-0.5],"typo":1})", "typo"},
  };
  for (const auto& [line, word] : cases) {
    const json out = run(line);
    ASSERT_TRUE(out.contains("error")) << line;
    EXPECT_NE(out["error"].get<std::string>().find(word), std::string::npos)
        << line << " -> " << out.dump();
  }
}

TEST(FullactEval, ExecutableAnswersEveryLineInOrder) {
  const std::string input = std::string(::testing::TempDir()) + "/eval_in.jsonl";
  {
    std::ofstream f(input);
    f << R"({"mode":"zero_tilt","thrust":[0,0,-0.5]})"
      << "\n"
      << "garbage\n\n"
      << R"({"mode":"full_tilt","thrust":[0.1,0,-0.5]})"
      << "\n";
  }
  const std::string cmd = std::string(FULLACT_EVAL_BIN) + " < " + input;
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::vector<json> lines;
  char buf[4096];
  while (fgets(buf, sizeof buf, p) != nullptr) {
    lines.push_back(json::parse(buf));
  }
  EXPECT_EQ(pclose(p), 0);
  ASSERT_EQ(lines.size(), 3u);  // the blank line is skipped, the bad one answered
  EXPECT_NEAR(lines[0]["tilt"].get<float>(), 0.f, 1e-7f);
  EXPECT_TRUE(lines[1].contains("error"));
  EXPECT_NEAR(lines[2]["tilt"].get<float>(), std::atan(0.2f), 1e-6f);
}

// Strategy names are the library's toString() names: each one selects its strategy (the same
// setpoint as the generator configured with it directly); full-pose, which needs a 6-D pose
// setpoint the lines have no key for, is refused with the valid names.
TEST(FullactEval, StrategyNamesAreTheLibrarys) {
  const fullact::Vec3 thrust(0.2f, -0.1f, -0.5f);
  for (int i = 0; i < fullact::kAttitudeStrategyCount; ++i) {
    const auto s = static_cast<fullact::AttitudeStrategy>(i);
    SCOPED_TRACE(fullact::toString(s));
    const json out = run(std::string(R"({"thrust":[0.2,-0.1,-0.5],"tilt_angle":0.1,"roll":0.05,)") +
                         R"("proj":"setpoint","mode":")" + fullact::toString(s) + "\"}");
    if (s == fullact::AttitudeStrategy::FullPose) {
      ASSERT_TRUE(out.contains("error"));
      const std::string e = out["error"].get<std::string>();
      EXPECT_EQ(e.find("full_pose"), std::string::npos) << e;
      EXPECT_NE(e.find("fixed_attitude"), std::string::npos) << e;
      continue;
    }
    ASSERT_FALSE(out.contains("error")) << out.dump();
    fullact::AttitudeSetpointParams p;
    p.strategy = s;
    p.tilt_angle = 0.1f;
    p.roll = 0.05f;
    fullact::AttitudeSetpointGenerator gen;
    fullact::LateralThrustLimit limit;
    ASSERT_TRUE(limit.setConstant(0.2f));
    ASSERT_TRUE(gen.setParams(p).ok);
    gen.setLateralLimit(&limit);
    fullact::AttitudeSetpointInput in;
    in.thrust_ned = thrust;
    const fullact::Quat q = gen.update(in).q;
    EXPECT_NEAR(out["q_sp"][0].get<float>(), q.w(), 1e-6f);
    EXPECT_NEAR(out["q_sp"][1].get<float>(), q.x(), 1e-6f);
    EXPECT_NEAR(out["q_sp"][2].get<float>(), q.y(), 1e-6f);
    EXPECT_NEAR(out["q_sp"][3].get<float>(), q.z(), 1e-6f);
  }
  for (int i = 0; i < fullact::kThrustStrategyCount; ++i) {
    const auto s = static_cast<fullact::ThrustStrategy>(i);
    const json out =
        run(std::string(R"({"thrust":[0,0,-0.5],"thr_mode":")") + fullact::toString(s) + "\"}");
    EXPECT_FALSE(out.contains("error")) << fullact::toString(s) << ": " << out.dump();
  }
  const json bad = run(R"({"thrust":[0,0,-0.5],"thr_mode":"clip"})");
  for (int i = 0; i < fullact::kThrustStrategyCount; ++i) {
    const char* name = fullact::toString(static_cast<fullact::ThrustStrategy>(i));
    EXPECT_NE(bad["error"].get<std::string>().find(name), std::string::npos) << name;
  }
}
