#pragma once
// What this machine lets a program use, asked in one place: the CPUs of the process's affinity
// mask and the physical memory, and the one rule for an up-front memory estimate.
#include <algorithm>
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

} // namespace tumble
