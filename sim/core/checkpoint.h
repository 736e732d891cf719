#pragma once
// The simulator's full state as checkpoint records: positions, velocities, angular velocities,
// forces and torques (the next half kick uses them), temperatures, every contact's tangential
// spring (bead-bead in the neighbour list, bead-wall per wall slot), the neighbour list itself
// and the positions of its last build (so a resumed run rebuilds at the same steps), the drum's
// angle, the wall heat counters, the step counter, the log's frame count and the case text.
// Random numbers are drawn only at insertion (from case.seed), so no generator state remains.
#include <string>

#include "core/run_counters.h"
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

// A run's checkpoint: its counters, every checkpointed field of its bead store, its neighbour
// list with the contact loop's blocks, and a decomposed run's own state (core/run_counters.h).
CheckpointRecords checkpoint_records(const CheckpointedRun& run, const RunCounters& counters,
                                     const std::string& case_text, std::size_t log_frames,
                                     double duration_s);
CheckpointInfo checkpoint_info(const CheckpointRecords& r, const std::string& path);
// The simulation must have been made from the same case; throws InputError on a mismatch.
// `part_of_bed`: the records are one rank's part of a decomposed run (its owned beads and ghosts,
// whose ids are the bed's).
// The records are taken by value: each per-bead record is freed once in the state. The store,
// the list and the blocks are restored in place; the counters are returned (the heat channels
// `expected` names, its threads), for Simulation::restore.
RunCounters restore_checkpoint(const CheckpointedRun& run, const RunCounters& expected,
                               CheckpointRecords r, const std::string& path,
                               bool part_of_bed = false);

// ---- decomposed runs (core/domain_link.h) ----
// One checkpoint file holds every rank's records: the run's counters at the top ("step", "time",
// "case_text", ... as a lone run's), "ranks", and rank k's own records under "rank<k>/" (its
// owned beads first, then its ghosts, its neighbour list over both, "domain_owned" and the
// decomposition's "domain_state"). Written straight to LOG.ckpt.<step>: rank 0's part first,
// then each other rank's as it arrives (rank 0 never holds more than one part; each record freed once written or sent): `log_path` and `run_id` on rank 0. Collective.
void write_rank_checkpoint(DomainLink& domain, const std::string& log_path, const std::string& run_id, std::int64_t step,
                           CheckpointRecords local);
// Which records of a checkpoint a rank reads: the top ones (the run's counters, "ranks"), and
// with rank >= 0 that rank's own part too.
std::function<bool(const std::string&)> checkpoint_part_filter(int rank = -1);
// The number of ranks that wrote a checkpoint (1: a lone run's).
int checkpoint_ranks(const CheckpointRecords& r, const std::string& path);
// Rank k's own records, as restore_checkpoint(..., part_of_bed = true) takes them.
CheckpointRecords rank_records(const CheckpointRecords& r, int rank, const std::string& path);
// A decomposed run's checkpoint as a lone run's: every rank's owned beads in bead-id order, their
// contacts with their ξ, the wall heat summed; the neighbour list is rebuilt at the next step (so
// the run goes on with the same state, but not bit for bit as it would have). `layout`: the
// resuming run's beads, whose registry (fields registered at run time included) says which
// records are per bead.
CheckpointRecords whole_bed_records(const CheckpointRecords& r, const std::string& path,
                                    const BeadState& layout);

} // namespace tumble
