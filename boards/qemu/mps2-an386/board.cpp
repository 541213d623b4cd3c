#include "board.hpp"

#include <cstring>

extern "C" {
extern uint32_t __stack_limit;
}

namespace board {

namespace {

// Semihosting call: r0 = operation, r1 = argument block; the result in r0.
uintptr_t semihost(uintptr_t op, const void* arg) {
  register uintptr_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

constexpr uintptr_t kSysOpen = 0x01;
constexpr uintptr_t kSysClose = 0x02;
constexpr uintptr_t kSysWrite0 = 0x04;
constexpr uintptr_t kSysWrite = 0x05;
constexpr uintptr_t kSysRead = 0x06;
constexpr uintptr_t kSysGetCmdline = 0x15;
constexpr uintptr_t kSysExitExtended = 0x20;
constexpr uintptr_t kAdpStoppedApplicationExit = 0x20026;

struct Timer {
  volatile uint32_t ctrl;
  volatile uint32_t value;
  volatile uint32_t reload;
};
Timer* const kTimer0 = reinterpret_cast<Timer*>(0x40000000u);

constexpr uint32_t kPaint = 0xC5AC5A5Cu;
uint32_t* painted_top = nullptr;
char cmdline[256];

}  // namespace

void write(const char* text) { (void)semihost(kSysWrite0, text); }

void writeLine(const char* text) {
  write(text);
  write("\n");
}

void writeInt(const char* label, int64_t v) {
  char buf[24];
  int k = 0;
  const bool neg = v < 0;
  uint64_t u = neg ? static_cast<uint64_t>(-v) : static_cast<uint64_t>(v);
  do {
    buf[k++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  char out[26];
  int j = 0;
  if (neg) out[j++] = '-';
  while (k > 0) out[j++] = buf[--k];
  out[j] = '\0';
  write(label);
  write(" ");
  writeLine(out);
}

int open(const char* path, bool for_write) {
  const uintptr_t args[3] = {reinterpret_cast<uintptr_t>(path), for_write ? 6u : 1u,  // "wb" / "rb"
                             std::strlen(path)};
  return static_cast<int>(semihost(kSysOpen, args));
}

bool read(int fd, void* buf, size_t n, size_t* got) {
  const uintptr_t args[3] = {static_cast<uintptr_t>(fd), reinterpret_cast<uintptr_t>(buf), n};
  const uintptr_t left = semihost(kSysRead, args);  // bytes NOT read
  *got = n - left;
  return left == 0;
}

bool writeFile(int fd, const void* buf, size_t n) {
  const uintptr_t args[3] = {static_cast<uintptr_t>(fd), reinterpret_cast<uintptr_t>(buf), n};
  return semihost(kSysWrite, args) == 0;
}

void close(int fd) {
  const uintptr_t args[1] = {static_cast<uintptr_t>(fd)};
  (void)semihost(kSysClose, args);
}

const char* commandLine() {
  uintptr_t args[2] = {reinterpret_cast<uintptr_t>(cmdline), sizeof(cmdline)};
  if (semihost(kSysGetCmdline, args) != 0) {
    cmdline[0] = '\0';
  }
  return cmdline;
}

void exit(int code) {
  const uintptr_t args[2] = {kAdpStoppedApplicationExit, static_cast<uintptr_t>(code)};
  (void)semihost(kSysExitExtended, args);
  while (true) {
  }
}

void startClock() {
  kTimer0->ctrl = 0;
  kTimer0->reload = 0xFFFFFFFFu;
  kTimer0->value = 0xFFFFFFFFu;
  kTimer0->ctrl = 1;  // enable, no interrupt
}

uint32_t ticks() { return 0xFFFFFFFFu - kTimer0->value; }

__attribute__((noinline)) void paintStack() {
  uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  uint32_t* p = &__stack_limit;
  // Up to a little below this frame.
  uint32_t* const stop = reinterpret_cast<uint32_t*>((sp - 64u) & ~uintptr_t{7});
  while (p < stop) {
    *p++ = kPaint;
  }
  painted_top = stop;
}

size_t stackUsed() {
  uint32_t* p = &__stack_limit;
  while (p < painted_top && *p == kPaint) {
    ++p;
  }
  return static_cast<size_t>(reinterpret_cast<uintptr_t>(painted_top) -
                             reinterpret_cast<uintptr_t>(p));
}

}  // namespace board
