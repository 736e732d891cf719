#pragma once
// Linked-cell neighbour search with a Verlet skin: a half list (j > i) in CSR form, each entry
// carrying its contact's tangential overlap ξ. ξ follows a pair across rebuilds (rows are
// sorted by j and merged) and across a spatial re-sort of the beads (renumber()).
//
// Per-bead allowances (the skin shared out per bead): the list holds every pair with
//   |x_i - x_j| < R_i + R_j + a_i + a_j     at the build,
// so no contact can be missing while every bead stays within its own allowance (|d_i| <= a_i),
// and, more finely, while the two largest excesses e = |d| - a sum to at most zero. Most beads
// get a = skin/2; a few fast ones (a cascade off a baffle) get more, up to max_allowance(), so
// that they do not force everyone's list to be rebuilt every few steps. Their pairs are found by
// a wider search around each of them.
#include <cstdint>
#include <functional>
#include <vector>

#include "common/thread_team.h"
#include "common/vec3.h"

namespace tumble {

class NeighborList {
public:
  // Cells are at least max_diameter + skin wide and cover the beads' bounding box at each build.
  void configure(double max_diameter, double skin, ThreadTeam* team);

  // allowance: per bead, in [skin/2, max_allowance()]; empty: skin/2 for all.
  // A domain of a decomposed run (sim/parallel): beads [0, owned) are this rank's, the rest
  // ghosts (copies of other ranks' beads). Ghosts' rows stay empty, and a pair of an owned bead
  // and a ghost is listed only where the owned bead has the lower log number `id`, so that each
  // pair, with its ξ, is on exactly one rank. owned = all: the whole bed, no filter.
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius,
             const std::vector<double>& allowance = {}, std::size_t owned = SIZE_MAX,
             const std::uint32_t* id = nullptr);
  double base_allowance() const { return skin_ / 2; }
  double max_allowance() const;
  // The allowances of the last build (empty: skin/2 for all).
  const std::vector<double>& allowances() const { return allowance_; }

  // The beads' order along the cells (z fastest, then x, then y) of a grid over their bounding
  // box: order[new index] = old index. Beads in one cell stay in their present order.
  std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& position);
  // The beads were reordered (new_of_old[old index] = new index): the list keeps only its live
  // contacts, renumbered, each in the row of its lower new index (ξ negated when the
  // pair's roles swap), so the next build() carries their ξ over. Must be followed by
  // build().
  void renumber(const std::vector<std::uint32_t>& new_of_old);

  // The list becomes exactly these contacts (row < partner; ξ oriented row -> partner) over
  // n beads, so that the next build() carries their ξ over: a decomposed run's contacts
  // after its beads moved between ranks. Must be followed by build().
  struct Carried {
    std::uint32_t row, partner;
    Vec3 tangential_overlap; // ξ
  };
  void carry(std::size_t n, std::vector<Carried> contacts);

  // The list: row i's partners are partners()[k] for k in [offsets()[i], offsets()[i + 1]),
  // each entry with its contact's tangential overlap ξ (the contact loop updates ξ in place:
  // each entry belongs to one row).
  std::size_t rows() const { return row_offset_.empty() ? 0 : row_offset_.size() - 1; }
  std::size_t size() const { return partner_.size(); }
  const std::size_t* offsets() const { return row_offset_.data(); }
  const std::uint32_t* partners() const { return partner_.data(); }
  Vec3* tangential_overlaps() { return tangential_overlap_.data(); }
  const Vec3* tangential_overlaps() const { return tangential_overlap_.data(); }
  // The same as arrays (checkpoints, tests).
  const std::vector<std::size_t>& offset_array() const { return row_offset_; }
  const std::vector<std::uint32_t>& partner_array() const { return partner_; }
  const std::vector<Vec3>& tangential_overlap_array() const { return tangential_overlap_; }
  // Forgets the list (the next build carries no ξ over).
  void clear() { row_offset_.clear(), partner_.clear(), tangential_overlap_.clear(), ++generation_; }
  // Checkpoints: the positions of the last build decide the next one; restore() takes a saved
  // list back as it was, so that a resumed run rebuilds at the same steps.
  const std::vector<Vec3>& build_positions() const { return position_at_build_; }
  void restore(std::vector<std::size_t> offsets, std::vector<std::uint32_t> partners,
               std::vector<Vec3> tangential_overlap, std::vector<Vec3> build_positions, std::size_t builds,
               std::vector<double> allowances);
  std::size_t builds() const { return builds_; }
  // Changes at every build, restore, renumber, carry or clear: whoever keeps something planned
  // for the list (the contact loop's blocks) knows when to plan anew.
  std::size_t generation() const { return generation_; }
  double skin() const { return skin_; }

private:
  void fit_grid(const std::vector<Vec3>& position);  // cells over the beads' bounding box
  void make_grid(const std::vector<Vec3>& position); // fit_grid, then the beads binned into cells
  void find_wide_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius, std::size_t owned,
                       const std::uint32_t* id);
  std::uint32_t cell_index(const Vec3& p) const;
  int cell_of(const Vec3& p, int axis) const;
  int members() const { return team_ ? team_->size() : 1; }
  struct BuildInput;
  template <bool decomposed> void find_block_rows(std::size_t block, const BuildInput& in);
  void place_block_rows(std::size_t block, const BuildInput& in, bool have_old);
  void run_blocks(std::size_t blocks, const std::function<void(std::size_t)>& f);

  std::vector<std::size_t> row_offset_;   // N + 1
  std::vector<std::uint32_t> partner_;    // j of each entry (j > i), rows sorted
  std::vector<Vec3> tangential_overlap_;  // ξ of each entry's contact
  std::size_t generation_ = 0;
  ThreadTeam* team_ = nullptr;
  Vec3 lower_;
  double cell_size_ = 0, min_cell_size_ = 0, skin_ = 0;
  int dims_[3] = {1, 1, 1};
  std::size_t builds_ = 0;
  std::vector<Vec3> position_at_build_;
  std::vector<double> allowance_;
  double max_radius_ = 0;
  std::vector<std::uint8_t> wide_;                 // per bead: allowance above skin/2
  std::vector<std::uint32_t> wide_beads_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> wide_pairs_; // (row, j), sorted
  std::vector<std::uint32_t> wide_row_start_;      // N + 1 into wide_pairs_
  std::vector<std::uint32_t> cell_start_, cell_beads_, bead_cell_;
  std::size_t max_cell_beads_ = 0; // the most beads in one cell at the last build's binning
  std::vector<std::vector<std::uint32_t>> thread_entries_;
  std::vector<std::vector<std::uint32_t>> thread_row_counts_;
  // The next list is built into these and swapped in (no allocation once they have grown).
  std::vector<std::size_t> next_offset_;
  std::vector<std::uint32_t> next_neighbor_;
  std::vector<Vec3> next_tangential_overlap_;
};

} // namespace tumble
