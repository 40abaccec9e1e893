// Counts malloc as well (allocation_counter.h), for code that allocates without operator new.
#include <cstdlib>

#include "allocation_counter.h"

extern "C" void* __libc_malloc(std::size_t size);

extern "C" void* malloc(std::size_t size) {
  using passive_force_control::allocation_test::g_allocations;
  using passive_force_control::allocation_test::g_counting;
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}
