#pragma once
// The analyses' one frame loop: every analysis of a log (the indices, the per-bead analyses, the
// penetration model) is handed each chosen frame once, as read here. A reader thread decompresses
// the next frame while the analyses take the current one (two stages on two cores; HDF5 is
// serial, so the log is read in that thread alone while the loop runs).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "log/log_reader.h"

namespace tumble {

// What a frame is read with beside the positions and temperatures (the run's own heat channel,
// or the heat variant the log was opened for).
// The wall exposure is in logs of format 1.1 and later.
struct FrameFields {
  bool wall_contact = false; // each bead's contact time and episodes with the walls
  bool wall_heat = false;    // each bead's heat from the walls
};

// One frame of a log as the analyses take it, in the log's bead order.
struct LoggedFrame {
  std::size_t frame = 0;
  double time_s = 0, drum_angle_rad = 0;
  std::vector<float> position;                      // x, y, z per bead, m
  std::vector<float> temperature;                   // K
  std::vector<float> wall_contact_time;             // s (FrameFields::wall_contact)
  std::vector<std::uint32_t> wall_contact_episodes; //   (FrameFields::wall_contact)
  std::vector<float> wall_heat_received;            // J (FrameFields::wall_heat)
};

// Hands `take` each of `frames` of `log` in order, each once. An error reading a frame is thrown
// here, in the caller's thread; an exception from `take` ends the loop (the reader stops).
void for_each_frame(const LogReader& log, const std::vector<std::size_t>& frames,
                    FrameFields fields, const std::function<void(const LoggedFrame&)>& take);

} // namespace tumble
