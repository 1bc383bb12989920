#pragma once

// Counts every call of the C allocator (malloc and friends, which operator new and Eigen's
// aligned allocator both end in) by interposing glibc's functions. Include it in exactly one
// source file of a test executable of its own: it replaces malloc for the whole program.
// Under AddressSanitizer or ThreadSanitizer, which own malloc, nothing is replaced and
// CYCLIK_ALLOCATOR_IS_SANITIZED is 1.

#include <atomic>
#include <cerrno>
#include <cstddef>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CYCLIK_ALLOCATOR_IS_SANITIZED 1  // the sanitizer owns malloc; the count is not possible
#else
#define CYCLIK_ALLOCATOR_IS_SANITIZED 0

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : ENOMEM;
}
void free(void* p) { __libc_free(p); }
}
#endif
