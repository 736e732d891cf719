#pragma once
// What this machine lets a program use, asked in one place: the CPUs of the process's affinity
// mask and the physical memory, and the one rule for an up-front memory estimate.
#include <algorithm>
#include <malloc.h>
#include <sched.h>
#include <unistd.h>

namespace tumble {

// The CPUs this process may run on (its affinity mask; at least 1).
inline int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

// The machine's physical memory in bytes (0 when the system does not say).
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0;
}

// Whether an estimate of `bytes` is more than a program may take: 80 % of the physical memory.
inline bool exceeds_memory(double bytes) {
  const double physical = physical_memory_bytes();
  return physical > 0 && bytes > 0.8 * physical;
}

// Gives the memory freed since back to the system (glibc keeps freed blocks in its heap, and a
// large one freed raises the size below which it maps none apart): called after the outputs that
// free large buffers, a frame's fields and a checkpoint's records. In place of a low mmap
// threshold, which mapped and unmapped the redistribution's buffers at every neighbour-list
// build (0.16 -> 0.24 ms a step in the 2-rank flow).
inline void return_freed_memory() { ::malloc_trim(0); }

} // namespace tumble
