#include "host_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fullact::board {

namespace {

constexpr size_t kOutputBuffer = size_t{64} << 10;

std::string errorText(int error) { return std::strerror(error); }

}  // namespace

bool readInputFile(const std::string& file, std::string& out, std::string& why, size_t max_bytes) {
  const std::string path = echo(file, 256);  // as messages name it
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = path + ": cannot open: " + errorText(errno);
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0;
  if (!ok) {
    why = path + ": cannot read: " + errorText(errno);
  } else if (S_ISDIR(st.st_mode)) {
    why = path + ": is a directory, not a file";
    ok = false;
  } else if (!S_ISREG(st.st_mode)) {
    why = path + ": is not a regular file (a device, FIFO or socket)";
    ok = false;
  } else if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    why = path + ": is " + std::to_string(st.st_size) + " bytes, more than the " +
          std::to_string(max_bytes) + " an input file may have";
    ok = false;
  }
  std::string text;
  // Files such as /proc's report size 0 and still have content: read until the end, or one byte
  // past the limit.
  while (ok) {
    char chunk[16384];
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      why = path + ": cannot read: " + errorText(errno);
      ok = false;
      break;
    }
    if (n == 0) {
      break;
    }
    text.append(chunk, static_cast<size_t>(n));
    if (text.size() > max_bytes) {
      why = path + ": is more than the " + std::to_string(max_bytes) +
            " bytes an input file may have";
      ok = false;
    }
  }
  ::close(fd);
  if (ok) {
    out = std::move(text);
  }
  return ok;
}

std::string echo(std::string_view text, size_t max_chars) {
  std::string o;
  const size_t n = text.size() < max_chars ? text.size() : max_chars;
  o.reserve(n + 3);
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      o += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
      o += buf;
    }
  }
  if (n < text.size()) {
    o += "...";
  }
  return o;
}

// ---- OutputFile -------------------------------------------------------------------------------

OutputFile::~OutputFile() { abandon(); }

bool OutputFile::fail(const std::string& what, int error, std::string& why) {
  if (error_.empty()) {
    error_ =
        echo(path_, 256) + ": " + what + (error != 0 ? ": " + errorText(error) : std::string());
  }
  why = error_;
  return false;
}

bool OutputFile::open(const std::string& path, std::string& why) {
  abandon();
  path_ = path;
  temp_ = path + ".part";
  error_.clear();
  used_ = 0;
  written_ = 0;
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    return fail("cannot create " + echo(temp_, 256), errno, why);
  }
  buffer_.resize(kOutputBuffer);
  return true;
}

bool OutputFile::flush(std::string& why) {
  size_t done = 0;
  while (done < used_) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, used_ - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      return fail("write failed", n < 0 ? errno : EIO, why);
    }
    done += static_cast<size_t>(n);
  }
  written_ += used_;
  used_ = 0;
  return true;
}

bool OutputFile::write(const char* data, size_t size, std::string& why) {
  if (!error_.empty()) {
    why = error_;
    return false;
  }
  if (fd_ < 0) {
    return fail("not open", 0, why);
  }
  while (size > 0) {
    if (used_ == buffer_.size() && !flush(why)) {
      return false;
    }
    const size_t room = buffer_.size() - used_;
    const size_t n = size < room ? size : room;
    std::memcpy(buffer_.data() + used_, data, n);
    used_ += n;
    data += n;
    size -= n;
  }
  return true;
}

bool OutputFile::commit(std::string& why) {
  if (!error_.empty()) {
    why = error_;
    abandon();
    return false;
  }
  if (fd_ < 0) {
    return fail("not open", 0, why);
  }
  bool ok = flush(why);
  if (::close(fd_) != 0 && ok) {
    ok = fail("write failed", errno, why);
  }
  fd_ = -1;
  if (ok && std::rename(temp_.c_str(), path_.c_str()) != 0) {
    ok = fail("cannot rename " + echo(temp_, 256) + " to it", errno, why);
  }
  if (!ok) {
    ::unlink(temp_.c_str());
  }
  return ok;
}

void OutputFile::abandon() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
    ::unlink(temp_.c_str());
  }
  used_ = 0;
}

}  // namespace fullact::board
