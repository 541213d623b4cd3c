#include "support/alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace {
thread_local std::size_t g_allocations = 0;
thread_local int g_armed = 0;

void* countedAlloc(std::size_t n) {
  if (g_armed > 0) {
    ++g_allocations;
  }
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return countedAlloc(n); }
void* operator new[](std::size_t n) { return countedAlloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace fullact::test {

std::size_t allocationCount() { return g_allocations; }

ScopedAllocationCount::ScopedAllocationCount() : start_(g_allocations) { ++g_armed; }
ScopedAllocationCount::~ScopedAllocationCount() { --g_armed; }
std::size_t ScopedAllocationCount::count() const { return g_allocations - start_; }

}  // namespace fullact::test
