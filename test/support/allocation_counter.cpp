// Counts heap allocations for tests. Two layers, because Eigen allocates with
// std::malloc directly while the standard library uses operator new:
//  * the malloc family is replaced (glibc exports __libc_malloc & co., so the
//    replacements forward to it) — every allocation in the process is seen;
//  * under AddressSanitizer, which owns malloc, its malloc/free hooks count
//    every allocation instead (operator new goes through malloc there too).
#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define PKM_COUNT_OPERATOR_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PKM_COUNT_OPERATOR_NEW 1
#endif
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
inline void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

namespace pkm::test {
std::size_t total_allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace pkm::test

#if defined(PKM_COUNT_OPERATOR_NEW)

// AddressSanitizer owns malloc; it calls these hooks on every allocation and
// free (GCC 12's libasan exports the installer), so malloc is counted there too.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { count(); }
void on_free(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else  // replace the malloc family (glibc)

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"

#endif
