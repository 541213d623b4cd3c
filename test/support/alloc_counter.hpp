// Counts heap allocations made by the current thread while a ScopedAllocationCount is alive. Link
// alloc_counter.cpp into a test binary to count, for that binary only, two kinds:
// - calls of the global operator new (every form: plain, array, aligned, nothrow);
// - blocks handed out by the C allocator (malloc, calloc, realloc, aligned_alloc, posix_memalign,
//   memalign, valloc, pvalloc). Eigen allocates there, not with new. Our operator new takes its
//   memory from malloc too, so a new is counted in both.
// The C allocator is counted by replacing its functions in the binary (glibc), or, under
// AddressSanitizer, which owns malloc, through the sanitizer's allocation hook. Elsewhere it cannot
// be counted: mallocCountingAvailable() says so, and tests skip that part.
#pragma once

#include <cstddef>

namespace fullact::test {

std::size_t allocationCount();  // operator new calls so far (in the counted scopes)
bool mallocCountingAvailable();

class ScopedAllocationCount {
 public:
  ScopedAllocationCount();
  ~ScopedAllocationCount();
  ScopedAllocationCount(const ScopedAllocationCount&) = delete;
  ScopedAllocationCount& operator=(const ScopedAllocationCount&) = delete;
  std::size_t count() const;        // operator new calls in this scope
  std::size_t mallocCount() const;  // C allocator blocks in this scope

 private:
  std::size_t start_;
  std::size_t malloc_start_;
};

}  // namespace fullact::test
