#pragma once
// An analysis's memory, estimated before it allocates: per cell a count and sums for the bed and
// each population (about 4 doubles each, the field map's included), per bead a cell index, a
// flag per population and a frame's values. Refused in one line past 80 % of this machine's
// memory (a 1e7-cell grid with 64 populations would want 20 GB).
#include <cstdio>
#include <string>

#include "common/error.h"
#include "common/machine.h"

namespace tumble {

inline void check_analysis_memory(std::size_t cells, std::size_t populations, std::size_t beads, const std::string& grid) {
  const double bytes = 32.0 * static_cast<double>(cells) * static_cast<double>(populations + 1) +
                       static_cast<double>(beads) * (64.0 + static_cast<double>(populations));
  if (exceeds_memory(bytes)) {
    char line[200];
    std::snprintf(line, sizeof line, ": %zu cells x %zu populations need about %.3g GB of memory; this machine has %.3g GB",
                  cells, populations, bytes / 1e9, physical_memory_bytes() / 1e9);
    throw InputError("--grid " + grid + line);
  }
}

} // namespace tumble
