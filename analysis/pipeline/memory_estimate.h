#pragma once
// An analysis's memory, estimated before it allocates: per cell a count and sums for the bed and
// each population (about 4 doubles each, the field map's included), per bead a cell index, a
// flag per population and a frame's values. Refused in one line past 80 % of this machine's
// memory (a 1e7-cell grid with 64 populations would want 20 GB).
#include <string>
#include <unistd.h>

#include "common/error.h"

namespace tumble {

inline void check_analysis_memory(std::size_t cells, std::size_t populations, std::size_t beads, const std::string& grid) {
  const double bytes = 32.0 * static_cast<double>(cells) * static_cast<double>(populations + 1) +
                       static_cast<double>(beads) * (64.0 + static_cast<double>(populations));
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double physical = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0;
  if (physical > 0 && bytes > 0.8 * physical) {
    char line[200];
    std::snprintf(line, sizeof line, ": %zu cells x %zu populations need about %.3g GB of memory; this machine has %.3g GB",
                  cells, populations, bytes / 1e9, physical / 1e9);
    throw InputError("--grid " + grid + line);
  }
}

} // namespace tumble
