#pragma once
// Linked-cell neighbour search with a Verlet skin: a half list (j > i) in CSR form, each entry
// carrying its contact's tangential history, rebuilt only when a bead has moved half the skin.
// History follows a pair across rebuilds (rows are sorted by j and merged).
#include <cstdint>
#include <vector>

#include "common/vec3.h"

namespace tumble {

class NeighborList {
public:
  // Cells are at least max_diameter + skin wide and cover the beads' bounding box at each build
  // (lower/upper: the region the beads are expected in; kept for the interface).
  void configure(const Vec3& lower, const Vec3& upper, double max_diameter, double skin, int threads);

  void build(const std::vector<Vec3>& position, const std::vector<double>& radius);
  // Largest displacement since the last build exceeds skin/2?
  bool needs_rebuild(const std::vector<Vec3>& position) const;

  std::size_t size() const { return neighbor.size(); }
  // Checkpoints: the positions of the last build decide the next one; restore() takes a saved
  // list back as it was, so that a resumed run rebuilds at the same steps.
  const std::vector<Vec3>& build_positions() const { return position_at_build_; }
  void restore(std::vector<std::size_t> offsets, std::vector<std::uint32_t> neighbors, std::vector<Vec3> history,
               std::vector<Vec3> build_positions, std::size_t builds);
  std::size_t builds() const { return builds_; }

  std::vector<std::size_t> row_offset;   // N + 1
  std::vector<std::uint32_t> neighbor;   // j of each entry (j > i), rows sorted
  std::vector<Vec3> tangential_overlap;  // history of each entry's contact
  std::vector<std::size_t> thread_row;   // T + 1 row bounds, balanced by work

private:
  int cell_of(const Vec3& p, int axis) const;
  void balance_threads();
  Vec3 lower_;
  double cell_size_ = 0, min_cell_size_ = 0, skin_ = 0;
  int dims_[3] = {1, 1, 1};
  int threads_ = 1;
  std::size_t builds_ = 0;
  std::vector<Vec3> position_at_build_;
  std::vector<std::uint32_t> cell_start_, cell_beads_;
  std::vector<std::vector<std::uint32_t>> thread_entries_;
  std::vector<std::vector<std::uint32_t>> thread_row_counts_;
};

} // namespace tumble
