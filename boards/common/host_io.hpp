// Files and text on a host, as every board tool handles them: input files read whole but only when
// they are small regular files (a device, a FIFO or a directory is refused, never read), user text
// quoted in messages in a bounded, printable form, and output files that appear complete or not at
// all (written under a temporary name, every write checked, renamed when finished).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fullact::board {

// A scenario or an airframe file is a few kilobytes; anything this large is not one.
constexpr size_t kMaxInputFileBytes = size_t{1} << 20;

// Reads the regular file `path` whole when it holds at most `max_bytes`. false with
// "path: reason" for a missing or unreadable file, a directory, a device, FIFO or socket (refused
// without blocking on it) or a larger file.
[[nodiscard]] bool readInputFile(const std::string& path, std::string& out, std::string& why,
                                 size_t max_bytes = kMaxInputFileBytes);

// `text` as a message quotes it: bytes outside printable ASCII as \xNN, at most `max_chars`
// characters of the original, "..." after a cut. Keeps messages short and valid UTF-8 whatever
// the input.
std::string echo(std::string_view text, size_t max_chars = 64);

// An output file that is either complete or absent. open() creates "<path>.part"; write() buffers
// and reports the first write error at the call that meets it (and every call after it);
// commit() flushes, closes and renames the file to `path`. A file not committed is removed by
// abandon() or the destructor, so a failed or interrupted writer leaves nothing behind.
class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  [[nodiscard]] bool open(const std::string& path, std::string& why);
  [[nodiscard]] bool write(const char* data, size_t size, std::string& why);
  [[nodiscard]] bool write(std::string_view text, std::string& why) {
    return write(text.data(), text.size(), why);
  }
  [[nodiscard]] bool commit(std::string& why);
  void abandon();

  bool isOpen() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }  // the final name
  uint64_t size() const { return written_ + used_; }

 private:
  bool flush(std::string& why);
  bool fail(const std::string& what, int error, std::string& why);

  int fd_{-1};
  std::string path_;
  std::string temp_;
  std::vector<char> buffer_;
  size_t used_{0};
  uint64_t written_{0};
  std::string error_;  // the first failure; every later call reports it
};

}  // namespace fullact::board
