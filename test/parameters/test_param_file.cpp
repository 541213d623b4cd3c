// Host-side parameter files (boards/common) and the generated parameter reference.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "param_file.hpp"

using namespace fullact;
using namespace fullact::board;

namespace {
std::string tempPath(const char* name) {
  return std::string(::testing::TempDir()) + "/fullact_" + name;
}
std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(ParamFile, SaveLoadRoundTrip) {
  ParameterStore a;
  ASSERT_TRUE(a.setFloat(ParamId::MPC_XY_VEL_P_ACC, 2.25f).ok);
  ASSERT_TRUE(a.setFloat(ParamId::MC_YAW_WEIGHT, 0.123456789f).ok);
  const std::string path = tempPath("roundtrip.params");
  ASSERT_TRUE(saveParamFile(a, path).ok);
  ParameterStore b;
  const ParamFileResult r = loadParamFile(b, path);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.applied, kParamCount);
  for (size_t i = 0; i < kParamCount; ++i) {
    EXPECT_EQ(a.getFloat(static_cast<ParamId>(i)), b.getFloat(static_cast<ParamId>(i)))
        << kParamMeta[i].name;
  }
  std::remove(path.c_str());
}

TEST(ParamFile, ErrorNamesFileLineAndParameter) {
  const std::string path = tempPath("bad.params");
  {
    std::ofstream out(path);
    out << "# x\n1\t1\tMPC_Z_P\t0.5\t9\n1\t1\tMPC_XY_P\t9\t9\n";
  }
  ParameterStore p;
  const ParamFileResult r = loadParamFile(p, path);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(path + ":3: value above maximum (MPC_XY_P)"), std::string::npos)
      << r.error;
  EXPECT_FLOAT_EQ(p.getFloat(ParamId::MPC_Z_P), 1.f);  // nothing applied
  std::remove(path.c_str());
}

TEST(ParamFile, MissingFile) {
  ParameterStore p;
  const ParamFileResult r = loadParamFile(p, tempPath("does_not_exist.params"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot open"), std::string::npos);
}

TEST(ParameterDocs, ListsEveryParameter) {
  const std::string md = renderParameterDocs();
  for (size_t i = 0; i < kParamCount; ++i) {
    EXPECT_NE(md.find(std::string("`") + kParamMeta[i].name + "`"), std::string::npos)
        << kParamMeta[i].name;
  }
  EXPECT_NE(md.find("`0`: Full-tilt"), std::string::npos);
}

// docs/parameters.md must match the table. FULLACT_UPDATE_DOCS=1 rewrites it instead of failing.
TEST(ParameterDocs, CommittedFileIsUpToDate) {
  const std::string path = std::string(FULLACT_SOURCE_DIR) + "/docs/parameters.md";
  const std::string expected = renderParameterDocs();
  const char* update = std::getenv("FULLACT_UPDATE_DOCS");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << expected;
    ASSERT_TRUE(static_cast<bool>(out)) << "cannot write " << path;
  }
  EXPECT_TRUE(readAll(path) == expected)
      << path << " is stale: regenerate with `fullact_param_docs docs/parameters.md` or run this "
      << "test with FULLACT_UPDATE_DOCS=1";
}

// Only small regular files are read: a directory, a device or a FIFO is refused at once, naming
// what it is (a directory used to read as an empty file, then fail on the rotor count).
TEST(ParamFile, RefusesWhatIsNotAFile) {
  ParameterStore p;
  const ParamFileResult dir = loadParamFile(p, ::testing::TempDir());
  EXPECT_FALSE(dir.ok);
  EXPECT_NE(dir.error.find("is a directory"), std::string::npos) << dir.error;
  const ParamFileResult dev = loadParamFile(p, "/dev/zero");
  EXPECT_EQ(dev.error, "/dev/zero: is not a regular file (a device, FIFO or socket)");
}

// Saved whole or not at all: the file appears under its name only when written completely.
TEST(ParamFile, SaveLeavesNoPartialFile) {
  ParameterStore a;
  const std::string path = tempPath("atomic.params");
  ASSERT_TRUE(saveParamFile(a, path).ok);
  std::ifstream part(path + ".part");
  EXPECT_FALSE(part.good());
  const ParamFileResult bad = saveParamFile(a, tempPath("no_such_dir/x.params"));
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("cannot create"), std::string::npos) << bad.error;
  std::remove(path.c_str());
}

// A name that is not printable ASCII is quoted escaped and bounded in the message.
TEST(ParamFile, MessagesEchoNamesSafely) {
  ParameterStore p;
  const ParamFileResult r = loadParamString(p, "1\t1\tBAD\xffNAME\t1\t9\n", "x.params");
  EXPECT_EQ(r.error, "x.params:1: unknown parameter name (BAD\\xffNAME)");
}
