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
// setpoint as the generator configured with it directly; full-pose with its default pose, level at
// the desired yaw).
TEST(FullactEval, StrategyNamesAreTheLibrarys) {
  const fullact::Vec3 thrust(0.2f, -0.1f, -0.5f);
  for (int i = 0; i < fullact::kAttitudeStrategyCount; ++i) {
    const auto s = static_cast<fullact::AttitudeStrategy>(i);
    SCOPED_TRACE(fullact::toString(s));
    const json out = run(std::string(R"({"thrust":[0.2,-0.1,-0.5],"tilt_angle":0.1,"roll":0.05,)") +
                         R"("proj":"setpoint","mode":")" + fullact::toString(s) + "\"}");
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

namespace {

const std::string kHexaParams =
    std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params";

// Every answer is one JSON object on one line, printable ASCII (so any terminal or parser takes
// it), and either an error naming something or only finite numbers.
void expectOneCleanObject(const std::string& answer) {
  EXPECT_EQ(answer.find('\n'), std::string::npos);
  for (char c : answer) {
    ASSERT_TRUE(c >= 0x20 && c < 0x7f) << answer;
  }
  const json j = json::parse(answer);
  ASSERT_TRUE(j.is_object());
}

std::string errorOf(const std::string& line) {
  const std::string answer = evalLine(line);
  expectOneCleanObject(answer);
  const json j = json::parse(answer);
  EXPECT_TRUE(j.contains("error")) << line.substr(0, 100) << " -> " << answer;
  return j.value("error", std::string());
}

}  // namespace

// A byte that is not UTF-8 used to abort the tool (rc 134) and lose every later line; now the line
// gets an error, escaped, and the next lines their answers.
TEST(FullactEval, BytesThatAreNotUtf8AreAnsweredNotFatal) {
  EXPECT_NE(errorOf("\xff").find("malformed JSON"), std::string::npos);
  EXPECT_NE(errorOf("\xff").find("\\xff"), std::string::npos);
  EXPECT_NE(errorOf("{\"thrust\":[0,0,-1],\"mode\":\"\xc3\x28\"}").find("malformed JSON"),
            std::string::npos);
  // A .params file with such a byte in a name: the message names it escaped.
  const std::string params = std::string(::testing::TempDir()) + "/eval_bad_name.params";
  std::ofstream(params) << "1\t1\tCA_ROTOR_COUNT\t6\t6\n1\t1\tBAD\xffNAME\t1\t9\n";
  EXPECT_EQ(errorOf(R"({"op":"allocate","airframe":")" + params +
                    R"(","force_N":[0,0,-50],"moment_Nm":[0,0,0]})"),
            params + ":2: unknown parameter name (BAD\\xffNAME)");
  // The executable: every line answered, in order.
  const std::string input = std::string(::testing::TempDir()) + "/eval_utf8.jsonl";
  std::ofstream(input) << "\xff\n{\"thrust\":[0,0,-0.5]}\n";
  FILE* p = popen((std::string(FULLACT_EVAL_BIN) + " < " + input).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::vector<std::string> lines;
  char buf[4096];
  while (fgets(buf, sizeof buf, p) != nullptr) {
    lines.emplace_back(buf);
  }
  EXPECT_EQ(pclose(p), 0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(json::parse(lines[0]).contains("error"));
  EXPECT_TRUE(json::parse(lines[1]).contains("tilt"));
}

// Magnitudes beyond the documented ranges are refused, naming the key (1e20 used to answer nulls,
// 1e39 a default, a huge quaternion a silent fallback); at the edges of the ranges every answer is
// finite.
TEST(FullactEval, NumbersOutsideTheirRangeAreRefused) {
  EXPECT_NE(errorOf(R"({"thrust":[1e20,0,-1]})").find("\"thrust\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"thrust":[1e39,0,-1]})").find("\"thrust\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"thrust":[0.1,0,-0.5],"q":[1e20,1e20,0,0]})").find("\"q\""),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"thrust":[0,0,-0.5],"yaw":100})").find("\"yaw\""), std::string::npos);
  for (const char* line :
       {R"({"thrust":[1000,-1000,-1000],"mode":"min_tilt","thr_mode":"keep_direction"})",
        R"({"thrust":[1e-30,0,0],"mode":"zero_tilt"})",
        R"({"thrust":[0.1,0,-0.5],"q":[1000,1000,0,0],"proj":"current"})",
        R"({"thrust":[0.1,0,-0.5],"q":[0.001,0,0,0]})",
        R"({"thrust":[-1000,0,1000],"mode":"fixed_tilt","tilt_angle":1.5707963,"yaw":12.56})"}) {
    const std::string answer = evalLine(line);
    expectOneCleanObject(answer);
    const json j = json::parse(answer);
    ASSERT_FALSE(j.contains("error")) << line << " -> " << answer;
    EXPECT_EQ(answer.find("null"), std::string::npos) << line << " -> " << answer;
  }
}

// Keys: a key given twice (at any depth) is refused rather than the last one winning; op lines
// accept only their keys; an unknown op is named before any airframe is read; lateral_limit's
// normal force must lie within what the airframe can push.
TEST(FullactEval, KeysAreCheckedOnEveryLine) {
  EXPECT_EQ(errorOf(R"({"thrust":[0,0,-0.5],"mode":"zero_tilt","mode":"full_tilt"})"),
            "key \"mode\" given twice");
  EXPECT_EQ(errorOf(R"({"op":"allocate","airframe":"a","airframe":"b"})"),
            "key \"airframe\" given twice");
  EXPECT_NE(errorOf(R"({"op":"allocate","airframe":")" + kHexaParams +
                    R"(","force_N":[0,0,-70],"moment_Nm":[0,0,0],"methd":"pinv_clip"})")
                .find("unknown key \"methd\""),
            std::string::npos);
  EXPECT_EQ(errorOf(R"({"op":"bogus","airframe":"/nonexistent"})"),
            "unknown \"op\" 'bogus' (allocate, lateral_limit)");
  auto lateral = [](const std::string& normal) {
    return R"({"op":"lateral_limit","airframe":")" + kHexaParams + R"(","normal_force_N":)" +
           normal + R"(,"direction":0})";
  };
  EXPECT_NE(errorOf(lateral("-60")).find("\"normal_force_N\" must be finite and within [0, 136."),
            std::string::npos);
  EXPECT_NE(errorOf(lateral("1e300")).find("\"normal_force_N\""), std::string::npos);
  EXPECT_FALSE(json::parse(evalLine(lateral("72.83"))).contains("error"));
  EXPECT_NE(errorOf(R"({"op":"allocate","airframe":")" + kHexaParams +
                    R"(","force_N":[1e30,0,-70],"moment_Nm":[0,0,0]})")
                .find("\"force_N\""),
            std::string::npos);
  // Files that are not files: refused at once, saying what they are.
  for (const std::string& path : {std::string("/dev/zero"), std::string(::testing::TempDir())}) {
    const std::string e = errorOf(R"({"op":"allocate","airframe":")" + path +
                                  R"(","force_N":[0,0,-70],"moment_Nm":[0,0,0]})");
    EXPECT_TRUE(e.find("not a regular file") != std::string::npos ||
                e.find("is a directory") != std::string::npos)
        << e;
  }
}

// Full-pose (FA_ATT_MODE 5) flies the pose's attitude `q_pose`, normalized; without one, level at
// the desired yaw, as the controller without a 6-D setpoint.
TEST(FullactEval, FullPoseFliesThePose) {
  const json out = run(R"({"mode":"full_pose","thrust":[0.1,0,-0.5],"q_pose":[2,0.2,0,0]})");
  ASSERT_FALSE(out.contains("error")) << out.dump();
  const double n = std::sqrt(4.0 + 0.04);
  EXPECT_NEAR(out["q_sp"][0].get<double>(), 2.0 / n, 1e-6);
  EXPECT_NEAR(out["q_sp"][1].get<double>(), 0.2 / n, 1e-6);
  const json level = run(R"({"mode":"full_pose","thrust":[0.1,0,-0.5],"yaw":1.0})");
  EXPECT_NEAR(level["euler"][2].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(level["tilt"].get<double>(), 0.0, 1e-6);
  EXPECT_NE(
      errorOf(R"({"thrust":[0,0,-0.5],"mode":"full_pose","q_pose":[0,0,0,0]})").find("\"q_pose\""),
      std::string::npos);
}
