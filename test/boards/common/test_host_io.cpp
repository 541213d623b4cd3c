// Host files and text (boards/common/host_io): input files that are not small regular files are
// refused without blocking, echoes are bounded and printable, output files are complete or absent
// and report a write error at the write that meets it.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "host_io.hpp"

using fullact::board::echo;
using fullact::board::OutputFile;
using fullact::board::readInputFile;
namespace fs = std::filesystem;

namespace {

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("fullact_host_io_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(InputFile, ReadsASmallRegularFileWhole) {
  const fs::path p = tempDir() / "in.txt";
  std::ofstream(p, std::ios::binary) << "a\nb\0c";
  std::string text, why;
  ASSERT_TRUE(readInputFile(p.string(), text, why)) << why;
  EXPECT_EQ(text, "a\nb");
  // Files that report size 0 and still have content (/proc) are read to their end.
  ASSERT_TRUE(readInputFile("/proc/self/status", text, why)) << why;
  EXPECT_NE(text.find("Pid:"), std::string::npos);
}

TEST(InputFile, RefusesWhatIsNotASmallRegularFileWithoutBlocking) {
  const fs::path dir = tempDir();
  const fs::path fifo = dir / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path big = dir / "big.txt";
  std::ofstream(big) << std::string(2000, 'x');
  struct Case {
    std::string path;
    size_t max;
    std::string message;
  };
  const Case cases[] = {
      {dir.string(), 1 << 20, ": is a directory, not a file"},
      {"/dev/zero", 1 << 20, ": is not a regular file (a device, FIFO or socket)"},
      {fifo.string(), 1 << 20, ": is not a regular file (a device, FIFO or socket)"},
      {big.string(), 1000, ": is 2000 bytes, more than the 1000 an input file may have"},
      {"/proc/self/status", 10, ": is more than the 10 bytes an input file may have"},
      {(dir / "missing").string(), 1 << 20, ": cannot open: No such file or directory"},
  };
  for (const Case& c : cases) {
    const auto start = std::chrono::steady_clock::now();
    std::string text = "kept", why;
    EXPECT_FALSE(readInputFile(c.path, text, why, c.max)) << c.path;
    EXPECT_EQ(why, c.path + c.message);
    EXPECT_EQ(text, "kept");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1)) << c.path;
  }
}

TEST(Echo, BoundedPrintableAscii) {
  EXPECT_EQ(echo("CA_ROTOR0_PX"), "CA_ROTOR0_PX");
  EXPECT_EQ(echo("a\xff\tb\n"), "a\\xff\\x09b\\x0a");
  EXPECT_EQ(echo("Z\xc3\xbc"), "Z\\xc3\\xbc");  // UTF-8 too: every message stays ASCII
  const std::string huge(10'000'000, 'k');
  EXPECT_EQ(echo(huge), std::string(64, 'k') + "...");
  EXPECT_EQ(echo(huge, 3), "kkk...");
  EXPECT_EQ(echo(""), "");
}

TEST(OutputFile, AppearsOnlyWhenCommitted) {
  const fs::path dir = tempDir();
  const fs::path p = dir / "out.txt";
  fs::remove(p);
  std::string why;
  {
    OutputFile f;
    ASSERT_TRUE(f.open(p.string(), why)) << why;
    ASSERT_TRUE(f.write("hello ", why));
    ASSERT_TRUE(f.write(std::string(200'000, 'x'), why));  // more than the buffer
    EXPECT_FALSE(fs::exists(p));                           // only the .part file so far
    EXPECT_TRUE(fs::exists(dir / "out.txt.part"));
    EXPECT_EQ(f.size(), 200'006u);
    ASSERT_TRUE(f.commit(why)) << why;
  }
  EXPECT_EQ(slurp(p).size(), 200'006u);
  EXPECT_EQ(slurp(p).substr(0, 7), "hello x");
  EXPECT_FALSE(fs::exists(dir / "out.txt.part"));
  // Abandoned, or destroyed before commit: the temporary file goes and the committed one stays.
  for (int abandon = 0; abandon < 2; ++abandon) {
    OutputFile f;
    ASSERT_TRUE(f.open(p.string(), why));
    ASSERT_TRUE(f.write("half", why));
    if (abandon == 1) {
      f.abandon();
      EXPECT_FALSE(fs::exists(dir / "out.txt.part"));
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out.txt.part"));
  EXPECT_EQ(slurp(p).size(), 200'006u);
  // A folder that does not exist: refused at open, with the file named.
  OutputFile bad;
  EXPECT_FALSE(bad.open((dir / "no" / "x.txt").string(), why));
  EXPECT_NE(why.find("cannot create " + (dir / "no" / "x.txt.part").string()), std::string::npos)
      << why;
}

// A file that cannot grow (the process's file size limit, as a full disk) fails at the write that
// crosses the limit, not at commit, and every later call says so; nothing is left. Run in a child
// process (the limit is the process's).
[[noreturn]] void writeBeyondTheFileSizeLimit(const fs::path& p) {
  std::signal(SIGXFSZ, SIG_IGN);  // the write then fails with EFBIG instead of a signal
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = 100'000;
  setrlimit(RLIMIT_FSIZE, &limit);
  OutputFile f;
  std::string why;
  if (!f.open(p.string(), why)) std::_Exit(2);
  size_t written = 0;
  const std::string chunk(1000, 'y');
  while (written < 1'000'000 && f.write(chunk, why)) {
    written += chunk.size();
  }
  // The 64 KiB buffer holds the last bytes: the error comes within one buffer of the limit.
  const bool early = written < 100'000 + 70'000;
  const bool named = why == p.string() + ": write failed: File too large";
  const bool sticky = !f.write("z", why) && !f.commit(why);
  const bool gone = !fs::exists(p) && !fs::exists(p.string() + ".part");
  std::_Exit(early && named && sticky && gone ? 0 : 1);
}

TEST(OutputFile, AWriteErrorIsReportedWhenItHappens) {
  const fs::path p = tempDir() / "limited.txt";
  EXPECT_EXIT(writeBeyondTheFileSizeLimit(p), ::testing::ExitedWithCode(0), "");
}
