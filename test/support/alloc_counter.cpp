#include "support/alloc_counter.hpp"

#include <cerrno>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define FULLACT_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FULLACT_TEST_ASAN 1
#endif
#endif

namespace {
// Plain thread-locals, constant-initialized: the replaced malloc may run before main and must not
// allocate to reach them.
thread_local std::size_t g_news = 0;
thread_local std::size_t g_mallocs = 0;
thread_local int g_armed = 0;

void noteNew() {
  if (g_armed > 0) {
    ++g_news;
  }
}
void noteMalloc() {
  if (g_armed > 0) {
    ++g_mallocs;
  }
}
}  // namespace

#if defined(FULLACT_TEST_ASAN)
// Under AddressSanitizer the sanitizer owns malloc (replacing it here would bypass its checks and
// mix allocators), so the C allocator is counted through the hook it calls on every allocation.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*,
                                                                  std::size_t),
                                                         void (*)(const volatile void*));
namespace {
void mallocHook(const volatile void*, std::size_t) { noteMalloc(); }
void freeHook(const volatile void*) {}
const bool g_malloc_hooked = __sanitizer_install_malloc_and_free_hooks(&mallocHook, &freeHook) != 0;
}  // namespace
#elif defined(__GLIBC__)
// glibc (>= 2.34 has no malloc hooks): the C allocator's functions are replaced in this binary,
// which glibc supports, and forward to glibc's own allocator under its internal names. Every entry
// point that hands out a block is replaced, and free too, so that one allocator serves them all.
#include <malloc.h>
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* __libc_memalign(std::size_t, std::size_t) noexcept;
void* __libc_valloc(std::size_t) noexcept;
void* __libc_pvalloc(std::size_t) noexcept;
void __libc_free(void*) noexcept;

void* malloc(std::size_t n) noexcept {
  noteMalloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  noteMalloc();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (n > 0) {  // (realloc(p, 0) frees)
    noteMalloc();
  }
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  noteMalloc();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  noteMalloc();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  noteMalloc();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) {
    return EINVAL;
  }
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}
void* valloc(std::size_t n) noexcept {
  noteMalloc();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  noteMalloc();
  return __libc_pvalloc(n);
}
}  // extern "C"
#endif

// Global operator new: the plain and aligned forms. The library's nothrow forms call these, and
// the deletes below free what they return.
namespace {
void* countedNew(std::size_t n) {
  noteNew();
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* countedAlignedNew(std::size_t n, std::align_val_t align) {
  noteNew();
  const auto a = static_cast<std::size_t>(align);
  const std::size_t rounded = (n == 0 ? a : (n + a - 1) / a * a);  // aligned_alloc's contract
  void* p = std::aligned_alloc(a, rounded);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return countedNew(n); }
void* operator new[](std::size_t n) { return countedNew(n); }
void* operator new(std::size_t n, std::align_val_t a) { return countedAlignedNew(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return countedAlignedNew(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace fullact::test {

std::size_t allocationCount() { return g_news; }

bool mallocCountingAvailable() {
#if defined(FULLACT_TEST_ASAN)
  return g_malloc_hooked;
#elif defined(__GLIBC__)
  return true;
#else
  return false;
#endif
}

ScopedAllocationCount::ScopedAllocationCount() : start_(g_news), malloc_start_(g_mallocs) {
  ++g_armed;
}
ScopedAllocationCount::~ScopedAllocationCount() { --g_armed; }
std::size_t ScopedAllocationCount::count() const { return g_news - start_; }
std::size_t ScopedAllocationCount::mallocCount() const { return g_mallocs - malloc_start_; }

}  // namespace fullact::test
