// Counts heap allocations of the whole process, for the checks and benchmarks that the
// 1 kHz control loop allocates nothing (docs/method.md §7, allocations_per_tick). Linking the
// object library stonewalk_allocation_counter replaces malloc, calloc, realloc and the
// global operator new with counting versions that forward to glibc; the C allocator is
// counted too because Eigen allocates with malloc, not operator new. Under
// AddressSanitizer the sanitizer's allocation hook counts instead.
#pragma once

namespace stonewalk {

// Heap allocations made by every thread since the process started.
long HeapAllocations();

}  // namespace stonewalk
