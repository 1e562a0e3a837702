/// \file no_heap.cpp
/// The firmware has no heap. Every allocator entry point — C's malloc, free,
/// calloc, realloc (and newlib's reentrant _malloc_r family, and _sbrk, which
/// its allocator would grow through) and every form of C++ operator new and
/// delete — is defined here to report over semihosting and exit with status
/// 3, so a call that slipped in fails the run loudly. Whether anything
/// references them at all is checked on the link map (scripts/firmware-qemu.sh
/// reads the --cref table: these definitions must be the only mention).
#include <cstddef>
#include <new>

#include "semihosting.hpp"

namespace {
[[noreturn]] void heap_trap(const char* what) {
  fw::semihost_write0("PKM-FW trap heap ");
  fw::semihost_write0(what);
  fw::semihost_write0(" called: this firmware has no heap\n");
  fw::semihost_exit(3);
}
}  // namespace

extern "C" {
void* malloc(std::size_t) { heap_trap("malloc"); }
void free(void*) { heap_trap("free"); }
void* calloc(std::size_t, std::size_t) { heap_trap("calloc"); }
void* realloc(void*, std::size_t) { heap_trap("realloc"); }
struct _reent;
void* _malloc_r(_reent*, std::size_t) { heap_trap("_malloc_r"); }
void _free_r(_reent*, void*) { heap_trap("_free_r"); }
void* _calloc_r(_reent*, std::size_t, std::size_t) { heap_trap("_calloc_r"); }
void* _realloc_r(_reent*, void*, std::size_t) { heap_trap("_realloc_r"); }
void* _sbrk(std::ptrdiff_t) { heap_trap("_sbrk"); }
}

void* operator new(std::size_t) { heap_trap("operator new"); }
void* operator new[](std::size_t) { heap_trap("operator new[]"); }
void* operator new(std::size_t, const std::nothrow_t&) noexcept { heap_trap("operator new(nothrow)"); }
void* operator new[](std::size_t, const std::nothrow_t&) noexcept { heap_trap("operator new[](nothrow)"); }
void* operator new(std::size_t, std::align_val_t) { heap_trap("operator new(align)"); }
void* operator new[](std::size_t, std::align_val_t) { heap_trap("operator new[](align)"); }
void* operator new(std::size_t, std::align_val_t, const std::nothrow_t&) noexcept {
  heap_trap("operator new(align, nothrow)");
}
void* operator new[](std::size_t, std::align_val_t, const std::nothrow_t&) noexcept {
  heap_trap("operator new[](align, nothrow)");
}
void operator delete(void*) noexcept { heap_trap("operator delete"); }
void operator delete[](void*) noexcept { heap_trap("operator delete[]"); }
void operator delete(void*, std::size_t) noexcept { heap_trap("operator delete(sized)"); }
void operator delete[](void*, std::size_t) noexcept { heap_trap("operator delete[](sized)"); }
void operator delete(void*, const std::nothrow_t&) noexcept { heap_trap("operator delete(nothrow)"); }
void operator delete[](void*, const std::nothrow_t&) noexcept { heap_trap("operator delete[](nothrow)"); }
void operator delete(void*, std::align_val_t) noexcept { heap_trap("operator delete(align)"); }
void operator delete[](void*, std::align_val_t) noexcept { heap_trap("operator delete[](align)"); }
void operator delete(void*, std::size_t, std::align_val_t) noexcept { heap_trap("operator delete(sized, align)"); }
void operator delete[](void*, std::size_t, std::align_val_t) noexcept { heap_trap("operator delete[](sized, align)"); }
void operator delete(void*, std::align_val_t, const std::nothrow_t&) noexcept {
  heap_trap("operator delete(align, nothrow)");
}
void operator delete[](void*, std::align_val_t, const std::nothrow_t&) noexcept {
  heap_trap("operator delete[](align, nothrow)");
}
