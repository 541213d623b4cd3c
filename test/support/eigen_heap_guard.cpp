#include "support/eigen_heap_guard.hpp"

#include <cstdio>
#include <cstdlib>

namespace fullact::test {

void eigenAssertionFailed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "Eigen assertion failed: %s (%s:%d)\n", expression, file, line);
  std::abort();
}

}  // namespace fullact::test
