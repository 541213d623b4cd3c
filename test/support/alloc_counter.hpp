// Counts heap allocations made by the current thread while a ScopedAllocationCount is alive. Link
// alloc_counter.cpp into a test binary to replace the global operator new for that binary only.
#pragma once

#include <cstddef>

namespace fullact::test {

std::size_t allocationCount();

class ScopedAllocationCount {
 public:
  ScopedAllocationCount();
  ~ScopedAllocationCount();
  ScopedAllocationCount(const ScopedAllocationCount&) = delete;
  ScopedAllocationCount& operator=(const ScopedAllocationCount&) = delete;
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace fullact::test
