#include "core/allocation_counter.h"

#include <atomic>
#include <cstddef>
#include <new>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STONEWALK_ASAN 1
#endif
#elif defined(__SANITIZE_ADDRESS__)
#define STONEWALK_ASAN 1
#endif

#ifdef STONEWALK_ASAN
// From <sanitizer/allocator_interface.h>, which GCC does not ship (its libasan has it).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
std::atomic<long> g_heap_allocations{0};

void Count() { g_heap_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#ifdef STONEWALK_ASAN
// Under AddressSanitizer every allocation must stay with the sanitizer's allocator
// (replacing malloc would hand glibc the blocks that posix_memalign or strdup got from
// ASan, and hide the heap from its checks), so its hook counts instead.
namespace {
void OnAllocation(const volatile void*, std::size_t) { Count(); }
void OnRelease(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(OnAllocation, OnRelease);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  Count();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}

void* operator new(std::size_t size) {
  Count();
  if (void* pointer = __libc_malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* pointer) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { __libc_free(pointer); }
#endif

namespace stonewalk {

long HeapAllocations() { return g_heap_allocations.load(std::memory_order_relaxed); }

}  // namespace stonewalk
