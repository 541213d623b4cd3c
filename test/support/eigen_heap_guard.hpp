// Force-included (-include) first into every source of a test build made with
// EIGEN_RUNTIME_NO_MALLOC. Eigen's assertions, its heap guard among them, then stop the program
// with a message here instead of through assert(), which a release build compiles out.
#pragma once

namespace fullact::test {

[[noreturn]] void eigenAssertionFailed(const char* expression, const char* file, int line);

}  // namespace fullact::test

#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::fullact::test::eigenAssertionFailed(#x, __FILE__, __LINE__))
