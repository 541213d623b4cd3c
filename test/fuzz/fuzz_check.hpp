// What a fuzz harness asserts. A harness is one LLVMFuzzerTestOneInput per input format that feeds
// the input to the parser as the tool would and checks the parser's promises with FUZZ_CHECK: a
// broken one prints what broke and aborts, which libFuzzer records as a crash with its input and
// the replay driver as a failing test. FUZZ_NO_THROW checks that a call lets no exception out.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace fullact::fuzz {

[[noreturn]] inline void fail(const char* file, int line, const char* condition,
                              const std::string& what) {
  std::fprintf(stderr, "%s:%d: fuzz invariant broken: %s (%s)\n", file, line, condition,
               what.substr(0, 2000).c_str());
  std::abort();
}

}  // namespace fullact::fuzz

#define FUZZ_CHECK(condition, what)                                  \
  do {                                                               \
    if (!(condition)) {                                              \
      ::fullact::fuzz::fail(__FILE__, __LINE__, #condition, (what)); \
    }                                                                \
  } while (false)

#define FUZZ_NO_THROW(statement)                                                             \
  do {                                                                                       \
    try {                                                                                    \
      statement;                                                                             \
    } catch (const std::exception& fuzz_e) {                                                 \
      ::fullact::fuzz::fail(__FILE__, __LINE__, "no exception: " #statement, fuzz_e.what()); \
    } catch (...) {                                                                          \
      ::fullact::fuzz::fail(__FILE__, __LINE__, "no exception: " #statement, "unknown");     \
    }                                                                                        \
  } while (false)
