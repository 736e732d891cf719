#pragma once
// The DomainLink (core/domain_link.h) over MPI: spatial decomposition of the bed by recursive
// coordinate bisection on bead counts (parallel/bisection.h), rebalanced at a neighbour-list
// build when the most beads on one rank exceed the mean by the threshold; ghosts within the
// halo of each sub-domain; beads migrating with all their state, wall ξ and contacts.
//
// Halo: the list holds every pair closer than R_i + R_j + a_i + a_j at a build, so a rank needs
// every bead within 2 R_max + 2 a_max of its box (a_max: the neighbour list's largest allowance).
// Each contact lives on exactly one rank: the one that owns its bead of lower log number; its
// reaction on the other bead, a ghost there, goes back to that bead's owner.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/domain_link.h"
#include "parallel/bisection.h"

namespace tumble {

class Simulation;

class MpiDomain final : public DomainLink {
public:
  // rebalance_threshold: the max/mean of the owned beads' counts above which the cuts are made
  // anew (> 1). The halo is found at the first redistribution, from the beads and the list.
  MpiDomain(MPI_Comm comm, double rebalance_threshold);

  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  double sum(double local) override;
  void sum_in_place(double* values, int count) override;
  std::uint64_t sum(std::uint64_t local) override;
  bool any(bool local) override;
  double max(double local) override;
  void two_largest(double& first, double& second) override;
  void barrier() override;
  std::vector<std::string> gather_bytes(const std::string& local) override;
  void pieces_to_rank0(const std::function<bool(std::string&)>& next_piece,
                       const std::function<void(int, const std::string&)>& on_rank0) override;

  std::vector<int> cut_for(const std::vector<Vec3>& positions) override;
  void redistribute(DomainBed& bed, bool replicated) override;
  void post_ghost_motion(BeadState& p) override;
  void finish_ghost_motion(BeadState& p) override;
  void send_ghost_sums(BeadState& p) override;
  void add_ghost_sums(BeadState& p) override;
  const std::vector<std::uint32_t>& sum_receivers() const override { return receivers_; }
  std::string broadcast_bytes(const std::string& from_rank0) override;
  void to_slabs(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field, std::size_t bytes_per_bead,
                std::uint64_t slab_beads, std::uint64_t beads, std::vector<unsigned char>& out) override;
  void gather_in_id_order(const std::vector<std::uint32_t>& id, std::size_t owned, const void* field,
                          std::size_t bytes_per_bead, std::vector<unsigned char>& out) override;
  std::vector<double> state() const override;
  void restore_state(const std::vector<double>& state, const BeadState& p) override;
  std::string summary() const override;

  // Measurements (scripts/bench, tests).
  std::size_t rebalances() const { return rebalances_; }
  std::size_t ghosts() const { return ghosts_; }
  double imbalance() const { return imbalance_; } // max / mean owned beads at the last build
  // Bytes this rank sent for ghosts (each step: motion out, sums back) and migration, since start.
  double ghost_bytes_sent() const { return ghost_bytes_; }
  double migration_bytes_sent() const { return migration_bytes_; }
  std::size_t ghost_steps() const { return ghost_steps_; }
  // Beads that arrived here from another rank, and the live contacts (with their ξ) they brought.
  std::size_t beads_arrived() const { return beads_arrived_; }
  std::size_t contacts_arrived() const { return contacts_arrived_; }
  const Bisection& cuts() const { return cuts_; }
  // Whether the ranks have started together: the first collective call of a run (run_case's
  // barrier) or a resumed run (the barrier, or the first redistribution) was made.
  bool started() const { return started_; }

private:
  void make_cuts(const BeadState& p, bool replicated);
  void find_neighbor_ranks();
  void migrate(DomainBed& bed, bool replicated);
  void pack_leavers(const BeadState& p, const std::vector<int>& dest,
                    std::vector<std::vector<double>>& out) const;
  std::vector<double> exchange_all(const std::vector<std::vector<double>>& out);
  std::size_t unpack_arrivals(BeadState& p, const std::vector<double>& arrived, std::size_t n);
  void make_ghosts(DomainBed& bed);
  void carry_contacts(DomainBed& bed) const;
  // Sends buffers to the neighbour ranks and receives theirs: with `in_sizes` (each step: the
  // sizes follow from the ghost lists) in one round of messages, else sizes first.
  void exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in,
                const std::vector<std::size_t>* in_sizes = nullptr);
  // The same in two halves, with the sizes known: the messages posted, then waited for (the
  // buffers untouched in between).
  void post_exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in,
                     const std::vector<std::size_t>& in_sizes);
  void wait_exchange();
  void find_sum_receivers(); // receivers_ from send_

  struct Contact {
    std::uint32_t lo, hi; // log numbers, lo < hi
    Vec3 tangential_overlap; // ξ, oriented from lo to hi
  };

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  double halo_ = 0, threshold_;
  Bisection cuts_;
  std::vector<int> neighbor_ranks_;             // ranks whose boxes are within the halo of this one
  std::vector<std::vector<std::uint32_t>> send_; // per neighbour rank: owned beads it holds as ghosts
  std::vector<std::uint32_t> receivers_;         // the union of send_, in index order
  std::vector<MPI_Request> posted_;              // post_exchange's, until wait_exchange
  std::vector<std::size_t> ghost_begin_;         // per neighbour rank: its ghosts' first index here (+ end)
  std::vector<Contact> carried_;          // at a build: grouped by their owned bead (contact_start_), then flat
  std::vector<std::size_t> contact_start_; // per owned bead before migration: its first contact in carried_ (+ end)
  struct FoundContact {
    std::uint32_t bead; // the owned bead it goes with (of the lower log number)
    Contact contact;
  };
  std::vector<FoundContact> found_; // scratch
  std::pair<std::vector<Contact>::const_iterator, std::vector<Contact>::const_iterator> contacts_of(std::size_t i) const;
  std::size_t beads_arrived_ = 0, contacts_arrived_ = 0;
  std::size_t rebalances_ = 0, ghosts_ = 0, ghost_steps_ = 0, builds_ = 0, ghost_sum_ = 0;
  bool started_ = false;
  double imbalance_ = 1, ghost_bytes_ = 0, migration_bytes_ = 0;
  std::vector<std::vector<double>> out_, in_;    // scratch
  std::vector<std::size_t> sizes_;               // scratch
};

// MPI for a program's lifetime (MPI_Init / MPI_Finalize), with the ranks of this node counted.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  int rank() const { return rank_; }
  int size() const { return size_; }
  int ranks_on_this_node() const { return local_size_; }
  // Ends every rank now with this status (an error only some ranks saw; never returns).
  [[noreturn]] void abort(int status) const;

private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

} // namespace tumble
