#pragma once
// The contact loop of one time step: gravity, the bead-bead contacts of the half neighbour list
// and the bead-wall contacts, with their heat flows in every heat channel (core/heat_channel.h),
// summed into each bead's force, torque, rolling sum and heat flows. Three phases:
//   sum_blocks     each block of rows (any thread) gathers its touching pairs and wall contacts
//                  into batches, evaluates them (contact/contact_batch.h) and scatters the
//                  results into its own rows and its own window of later beads;
//   add_windows    each bead adds the earlier blocks' windows that cover it, in block order;
//   finish_rows    rolling friction, each bead's summed magnitude limited once (any run of
//                  owned rows: a block's, or in a decomposed run those the ghosts' sums do not
//                  reach, then those they do).
// The rows are cut into a fixed number of blocks, balanced by work, whatever the thread count:
// the sums are then added in one order, and 1 and N threads give the same run bit for bit.
#include <array>
#include <cstddef>
#include <vector>

#include "common/drum_geometry.h"
#include "common/thread_team.h"
#include "common/vec3.h"
#include "contact/contact_batch.h"
#include "core/heat_channel.h"
#include "core/pair_tables.h"
#include "neighbor/neighbor_list.h"
#include "physics/models.h"
#include "state/bead_state.h"

namespace tumble {

// The contact models of a run, resolved once: the pair tables (the heat's are each channel's).
struct ContactModels {
  const PairTables* tables = nullptr;
  const DrumGeometry* drum = nullptr;
  bool clip_attractive_normal_force = false;
};

// What one pass changes: the beads' sums, the neighbour list's and the walls' ξ, and each heat
// channel's heat flows.
struct ContactBed {
  BeadState& beads; // with the walls' ξ and this step's rolling sums (state/bead_state.h)
  NeighborList& pairs;
  std::size_t owned; // beads [0, owned) have rows; the rest are ghosts
  const std::vector<HeatChannel>& heat;
};

// This step's switches.
struct ContactStep {
  double dt, drum_speed, drum_angle;
  Vec3 gravity;
  bool heat;          // heat flows on
  bool step_exposure; // the beads' wall exposure advances by dt (once per step)
};

class ContactLoop {
public:
  static constexpr std::size_t block_count = 16;

  explicit ContactLoop(ContactModels models) : models_(models) {}

  // The blocks for the list as built now (balanced by the work of its rows), unless they are,
  // and their windows for a bed whose beads [0, owned) have rows (the rest: a decomposed run's ghosts).
  void plan_for(const NeighborList& list, std::size_t owned = SIZE_MAX);
  // Takes saved blocks back (a checkpoint: balanced by the contacts live at the build, which
  // have changed since); blocks that do not fit the list are balanced anew.
  void restore_blocks(const NeighborList& list, std::vector<std::size_t> block_rows);
  const std::vector<std::size_t>& block_rows() const { return block_row_; }
  // Each block's rows reach owned partners up to here (its window's end), and ghosts in
  // [ghost_windows()[b].first, .second) (empty in a serial run).
  const std::vector<std::size_t>& window_ends() const { return window_end_; }
  const std::vector<std::pair<std::size_t, std::size_t>>& ghost_windows() const { return ghost_window_; }

  void sum_blocks(ThreadTeam& team, const ContactBed& bed, const ContactStep& step);
  void add_windows(std::size_t block, const ContactBed& bed, bool heat) const;
  void finish_rows(std::size_t begin, std::size_t end, const ContactBed& bed, double dt) const;
  // A block's owned rows, [first, second).
  std::pair<std::size_t, std::size_t> owned_rows(std::size_t block, std::size_t owned) const;

  std::size_t contacts() const; // the last pass's, bead-bead and bead-wall
  // W from each wall part into heat channel c, the last pass.
  std::array<double, wall_part_count> wall_heat_rate(std::size_t channel) const;

  // A block's sums for beads beyond its rows: later owned beads [begin, end), then (a decomposed
  // run) the ghosts it touches, [ghost_begin, ghost_end): two spans, because the ghosts come
  // after every owned bead and one span would reach from the block's rows over all the later
  // owned beads to them. Heat flows with every channel of a slot side by side, [slot * channels +
  // c].
  struct ForeignWindow {
    std::size_t begin = 0, end = 0, ghost_begin = 0, ghost_end = 0;
    std::vector<Vec3> force, torque;
    std::vector<double> heat, roll;
    std::size_t size() const { return (end - begin) + (ghost_end - ghost_begin); }
    // Where bead j's sums are (j in one of the spans).
    std::size_t slot(std::size_t j) const { return j < end ? j - begin : (end - begin) + (j - ghost_begin); }
    void reset(std::size_t from, std::size_t to, std::pair<std::size_t, std::size_t> ghosts, std::size_t heat_channels);
  };

private:
  void balance(const NeighborList& list);
  void set_windows(const NeighborList& list, std::size_t owned);

  ContactModels models_;
  std::size_t planned_build_ = 0; // the list's build the blocks were balanced for (0: none)
  std::vector<std::size_t> block_row_;   // block_count + 1 row bounds
  std::vector<std::size_t> window_end_;  // per block
  std::vector<std::pair<std::size_t, std::size_t>> ghost_window_; // per block
  std::size_t windows_owned_ = 0;        // the owned beads the windows were set for
  std::vector<ForeignWindow> foreign_;
  std::vector<std::vector<std::array<double, wall_part_count>>> block_heat_rate_; // [block][channel]
  // [block][channel]: a batch's K for the channels that compute it (scratch kept across steps,
  // so that no pass allocates it)
  std::vector<std::vector<double>>
      block_lane_conductance_; // [block][channel * batch_capacity + lane]
  std::vector<std::vector<std::array<double, batch_capacity>>> block_lane_heat_; // per block: each channel's flows of a batch
  std::vector<std::size_t> block_contacts_;
  std::vector<std::size_t> row_work_; // balance()'s scratch: the rows' cumulative work
};

} // namespace tumble
