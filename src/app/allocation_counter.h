// Counts heap allocations through the global operator new, per thread, so `stonewalk
// bench` can report the allocations of one control tick (BRIEF §7,
// allocations_per_tick). The count costs one thread-local increment per allocation.
#pragma once

namespace stonewalk {

// Allocations made by the calling thread since it started.
long AllocationsOnThisThread();

}  // namespace stonewalk
