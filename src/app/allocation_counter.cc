#include "app/allocation_counter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local long t_allocations = 0;
}  // namespace

// The replacements forward to malloc/free; GCC's mismatched-new-delete check does not
// know they are paired.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace stonewalk {

long AllocationsOnThisThread() { return t_allocations; }

}  // namespace stonewalk
