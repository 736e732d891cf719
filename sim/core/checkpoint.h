#pragma once
// The simulator's full state as checkpoint records: positions, velocities, angular velocities,
// forces and torques (the next half kick uses them), temperatures, every contact's tangential
// spring (bead-bead in the neighbour list, bead-wall per wall slot), the neighbour list itself
// and the positions of its last build (so a resumed run rebuilds at the same steps), the drum's
// angle, the wall heat counters, the step counter, the log's frame count and the case text.
// Random numbers are drawn only at insertion (from case.seed), so no generator state remains.
#include <string>

#include "core/simulation.h"
#include "log/checkpoint_file.h"

namespace tumble {

struct CheckpointInfo {
  std::int64_t step;
  double time_s;
  std::size_t log_frames;
  int threads;
  double duration_s; // the run's target duration (a --duration given to it included)
  std::string case_text;
};

CheckpointRecords checkpoint_records(Simulation& sim, const std::string& case_text, std::size_t log_frames,
                                     double duration_s);
CheckpointInfo checkpoint_info(const CheckpointRecords& r, const std::string& path);
// The simulation must have been made from the same case; throws InputError on a mismatch.
void restore_checkpoint(Simulation& sim, const CheckpointRecords& r, const std::string& path);

} // namespace tumble
