#pragma once
// The per-bead series of a log's run frames beyond position, as the file holds them: a group
// under /particles/beads with a `value` dataset [frames][N], [frames][N][3] or [frames][N][walls]
// of float32 values or uint32 counts, its `unit` attribute and, in quantized storage, its
// scale-offset filter's decimal digits. The writer creates whatever the header lists; a reader
// and a reopened writer list what the file holds.
#include <string>
#include <vector>

#include "log/h5_handle.h"
#include "log/log_types.h"

namespace tumble {

// The series under the run group `run` (a path ending in '/'), the known fields of format 1.1 in
// their order first (temperature, velocity, angular_velocity, wall_contact_time,
// wall_contact_episodes, wall_heat_received), then any other by name. `walls`: the wall parts.
std::vector<BeadSeries> list_bead_series(hid_t file, const std::string& run, std::size_t walls);

// The dataset's inner dimensions and the chunk's, for N beads and `walls` wall parts.
std::vector<hsize_t> series_dims(const BeadSeries& s, hsize_t n, hsize_t walls);
std::vector<hsize_t> series_chunk(const BeadSeries& s, hsize_t nc, hsize_t walls);
// Values per bead.
std::size_t series_width(const BeadSeries& s, std::size_t walls);

} // namespace tumble
