#pragma once
// What a checkpoint holds of a run beside its bead store (state/bead_state.h) and its neighbour
// list: the clock, the drum's angle, each heat channel's walls' heat ledger, the contacts counted,
// the next re-sort and the threads (RunCounters); and the parts a checkpoint writes and restores
// (CheckpointedRun): the store, the list, the contact loop's blocks over it and the link of a
// decomposed run. The checkpoint (core/checkpoint.h) takes these, never the Simulation itself.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/contact_loop.h"
#include "core/domain_link.h"
#include "neighbor/neighbor_list.h"
#include "physics/models.h"
#include "state/bead_state.h"

namespace tumble {

struct RunCounters {
  double time = 0;
  std::int64_t step = 0;
  double drum_angle = 0;
  // Each heat channel's name ("" the run's own, then each variant's) and the heat each wall part
  // gave this rank's beads since t = 0 in it.
  std::vector<std::string> channels;
  std::vector<std::array<double, wall_part_count>> wall_heat;
  int threads = 1;
  std::size_t contacts = 0;
  std::int64_t next_sort_step = 0;
};

// The counters of a clock started afresh at `time`, `step` and `drum_angle`: every heat channel's
// walls' heat ledger at zero and the next neighbour-list build re-sorting (t = 0 of a run; a rank's
// share of a whole-bed checkpoint, whose walls' heat rank 0 alone counts).
inline RunCounters restarted(RunCounters c, double time, std::int64_t step, double drum_angle) {
  c.time = time, c.step = step, c.drum_angle = drum_angle;
  for (auto& q : c.wall_heat)
    q = {};
  c.next_sort_step = step;
  return c;
}

struct CheckpointedRun {
  BeadState& beads;
  NeighborList& pairs;
  ContactLoop& contact_loop;
  DomainLink* domain;
};

} // namespace tumble
