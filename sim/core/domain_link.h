#pragma once
// What a simulation split over ranks (domain decomposition; sim/parallel implements it with MPI)
// asks of the other ranks. The core knows only this interface: without one attached, the
// simulation is the whole bed, as in a serial run.
//
// Each rank's bead store holds its owned beads at [0, owned) and ghosts (copies of the beads of
// other ranks within reach of its sub-domain) after them. Between neighbour-list builds the ghost
// set is fixed and only its motion and temperature travel (post_ghost_motion, finish_ghost_motion);
// at a build the beads move to their owners with all their state and contacts (redistribute). The
// sums a ghost took in the contact loop go back to its owner (send_ghost_sums, add_ghost_sums)
// before its second half kick; the beads they do not reach take theirs while the sums travel.
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "common/vec3.h"
#include "neighbor/neighbor_list.h"
#include "state/bead_state.h"

namespace tumble {

// What a decomposition changes of a run at a build: its bead store (state/bead_state.h: the
// beads, their ownership, every per-bead array), its neighbour list's contacts, and the owned
// beads' allowances of the next build, asked of the run between the migration and the ghosts.
// Never the Simulation itself.
struct DomainBed {
  BeadState& beads;
  NeighborList& pairs;
  std::function<std::vector<double>&()> owned_allowances;
};

class DomainLink {
public:
  virtual ~DomainLink() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;

  // Collective reductions over the ranks.
  virtual double sum(double local) = 0;
  virtual void sum_in_place(double* values, int count) = 0;
  virtual std::uint64_t sum(std::uint64_t local) = 0;
  virtual bool any(bool local) = 0;
  virtual double max(double local) = 0;
  // The two largest of every rank's two largest values (first >= second).
  virtual void two_largest(double& first, double& second) = 0;
  virtual void barrier() = 0;
  // Every rank's bytes, on rank 0 in rank order (empty elsewhere).
  virtual std::vector<std::string> gather_bytes(const std::string& local) = 0;
  // Every other rank's pieces to rank 0, rank by rank in rank order, one piece at a time: each
  // rank but 0 sends what `next_piece` gives until it returns false; rank 0 calls
  // `on_rank0(k, piece)` for each as it arrives (an empty one too), holding one at a time (a
  // checkpoint's records, a frame's field).
  // Collective.
  virtual void pieces_to_rank0(const std::function<bool(std::string&)>& next_piece,
                               const std::function<void(int, const std::string&)>& on_rank0) = 0;

  // Makes the sub-domains from these positions (the whole bed's, alike on every rank: no
  // message) and returns the rank each falls to: a fresh bed is then placed on its owners.
  virtual std::vector<int> cut_for(const std::vector<Vec3>& positions) = 0;

  // The beads to their owners (the sub-domains rebalanced first when they have drifted out of
  // balance), each with its state, wall ξ and contacts; owned beads in cell order; then
  // the ghosts (the allowances of the next build are asked of the simulation in between).
  // `replicated`: every rank holds the whole bed (a fresh or serial start) and keeps its share.
  virtual void redistribute(DomainBed& bed, bool replicated) = 0;
  // The ghosts' positions, velocities, spins and temperatures from their owners, in two halves:
  // sent without waiting (every rank at every step, after the drift), then (finish_ghost_motion)
  // received into the ghosts, so that the skin check's collective waits in between.
  virtual void post_ghost_motion(BeadState& beads) = 0;
  virtual void finish_ghost_motion(BeadState& beads) = 0;
  // The ghosts' force, torque, rolling and heat sums to their owners: sent without waiting,
  // then (add_ghost_sums) received and added to the owners' beads.
  virtual void send_ghost_sums(BeadState& beads) = 0;
  virtual void add_ghost_sums(BeadState& beads) = 0;
  // The owned beads that are ghosts on another rank (those the sums reach), in index order;
  // fixed between builds.
  virtual const std::vector<std::uint32_t>& sum_receivers() const = 0;

  // Rank 0's bytes on every rank (returned). Collective.
  virtual std::string broadcast_bytes(const std::string& from_rank0) = 0;
  // The owned beads' values of one per-bead field (bytes per bead) to the ranks that own their
  // bead-id slabs: slab s (beads [s * slab_beads, (s + 1) * slab_beads) of the bed's `beads`) is
  // rank s mod ranks'. `out` holds this rank's slabs in order, each its beads' values in bead-id
  // order (a decomposed run's frame, written by slab: log/frame_chunks.h). Collective.
  virtual void to_slabs(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field, std::size_t bytes_per_bead,
                        std::uint64_t slab_beads, std::uint64_t beads, std::vector<unsigned char>& out) = 0;

  // The owned beads' values of one per-bead field (bytes per bead), gathered on rank 0 in
  // bead-id order (`out` holds all beads there, nothing elsewhere).
  virtual void gather_in_id_order(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field,
                                  std::size_t bytes_per_bead, std::vector<unsigned char>& out) = 0;

  // The decomposition's own state for a checkpoint (its sub-domains and ghost lists), and back.
  virtual std::vector<double> state() const = 0;
  virtual void restore_state(const std::vector<double>& state, const BeadState& beads) = 0;
  // One line on the decomposition: ranks, rebalances, the owned beads' imbalance, ghosts per step.
  virtual std::string summary() const = 0;
};

// A per-bead field of the store in bead-id order (the log's order), as its values' bytes or as
// values; with a link, gathered on rank 0 only (empty elsewhere).
template <class T>
void in_id_order_bytes(const BeadState& beads, DomainLink* link, const std::vector<T>& field,
                       std::vector<unsigned char>& bytes) {
  if (link)
    return link->gather_in_id_order(beads.id, beads.owned, field.data(), sizeof(T), bytes);
  bytes.resize(field.size() * sizeof(T));
  for (std::size_t i = 0; i < field.size(); ++i)
    std::memcpy(&bytes[beads.id[i] * sizeof(T)], &field[i], sizeof(T));
}
template <class T>
void in_id_order(const BeadState& beads, DomainLink* link, const std::vector<T>& field,
                 std::vector<T>& out) {
  if (!link)
    return beads.in_id_order(field, out);
  std::vector<unsigned char> bytes;
  link->gather_in_id_order(beads.id, beads.owned, field.data(), sizeof(T), bytes);
  out.resize(bytes.size() / sizeof(T));
  if (!bytes.empty())
    std::memcpy(static_cast<void*>(out.data()), bytes.data(), bytes.size());
}

} // namespace tumble
