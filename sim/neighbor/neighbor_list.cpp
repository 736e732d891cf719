#include "neighbor/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <type_traits>

namespace tumble {

void NeighborList::configure(double max_diameter, double skin, ThreadTeam* team) {
  skin_ = skin;
  min_cell_size_ = max_diameter + skin;
  max_radius_ = max_diameter / 2;
  team_ = team;
  builds_ = 0;
  position_at_build_.clear();
}

int NeighborList::cell_of(const Vec3& p, int axis) const {
  const int c = static_cast<int>(std::floor((p[axis] - lower_[axis]) / cell_size_));
  return std::clamp(c, 0, dims_[axis] - 1);
}

std::uint32_t NeighborList::cell_index(const Vec3& p) const {
  return static_cast<std::uint32_t>((cell_of(p, 2) * dims_[1] + cell_of(p, 1)) * dims_[0] + cell_of(p, 0));
}

// Cells over the beads' bounding box (not the drum's: a huge test drum must not cost memory),
// widened when that would make more cells than a few per bead.
void NeighborList::fit_grid(const std::vector<Vec3>& position) {
  const std::size_t n = position.size();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& p : position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (n == 0) lo = hi = Vec3::Zero();
  lower_ = lo;
  cell_size_ = min_cell_size_;
  while (true) {
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) / cell_size_)) + 1);
      cells *= static_cast<std::size_t>(dims_[a]);
    }
    if (cells <= 8 * n + 64) break;
    cell_size_ *= 1.25;
  }
}

void NeighborList::make_grid(const std::vector<Vec3>& position) {
  fit_grid(position);
  const std::size_t n = position.size();
  // Counting sort of the beads into cells (stable: a cell's beads in index order).
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  bead_cell_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    bead_cell_[i] = cell_index(position[i]);
    ++cell_start_[bead_cell_[i] + 1];
  }
  max_cell_beads_ = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    max_cell_beads_ = std::max<std::size_t>(max_cell_beads_, cell_start_[c + 1]);
    cell_start_[c + 1] += cell_start_[c];
  }
  cell_beads_.resize(n);
  std::vector<std::uint32_t>& fill = next_neighbor_; // scratch, rebuilt below
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_beads_[fill[bead_cell_[i]]++] = static_cast<std::uint32_t>(i);
}

// The wide search spans two cells each way: a pair's reach R_i + R_j + a_i + a_j must stay
// within 2 cells, R_i + R_j <= max diameter and a_j >= skin/2; and at most 8 times skin/2.
double NeighborList::max_allowance() const {
  return std::max(base_allowance(), std::min(8 * base_allowance(), 2 * min_cell_size_ - 2 * max_radius_ - base_allowance()));
}

// Every pair with a wide bead, as (row, partner) = (lower index, higher), each once.
void NeighborList::find_wide_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                   std::size_t owned, const std::uint32_t* id) {
  const std::size_t n = position.size();
  wide_pairs_.clear();
  for (const std::uint32_t w : wide_beads_) {
    const Vec3& p = position[w];
    const double reach_w = radius[w] + allowance_[w];
    const int cx = cell_of(p, 0), cy = cell_of(p, 1), cz = cell_of(p, 2);
    for (int z = std::max(0, cz - 2); z <= std::min(dims_[2] - 1, cz + 2); ++z)
      for (int y = std::max(0, cy - 2); y <= std::min(dims_[1] - 1, cy + 2); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0];
        const std::size_t c0 = row + static_cast<std::size_t>(std::max(0, cx - 2));
        const std::size_t c1 = row + static_cast<std::size_t>(std::min(dims_[0] - 1, cx + 2));
        for (std::uint32_t k = cell_start_[c0]; k < cell_start_[c1 + 1]; ++k) {
          const std::uint32_t j = cell_beads_[k];
          if (j == w || (wide_[j] && j < w)) continue; // a pair of two wide beads: from the lower one
          const double cutoff = reach_w + radius[j] + allowance_[j];
          const std::uint32_t row = std::min(w, j), partner = std::max(w, j);
          // A decomposed run: no ghost's row; an owned-ghost pair on the rank of its lower id.
          if (row >= owned || (partner >= owned && id[row] > id[partner])) continue;
          if ((p - position[j]).squaredNorm() < cutoff * cutoff) wide_pairs_.emplace_back(row, partner);
        }
      }
  }
  std::sort(wide_pairs_.begin(), wide_pairs_.end());
  wide_row_start_.assign(n + 1, 0);
  for (const auto& e : wide_pairs_) ++wide_row_start_[e.first + 1];
  for (std::size_t i = 0; i < n; ++i) wide_row_start_[i + 1] += wide_row_start_[i];
}

// Beads in the order of their cells with the depth (z) fastest, then x, then y: a drum is thin
// along its axis, so a bead's neighbours across z are next to it in memory and those across x a
// column of cells away (cell order with x fastest put the z neighbours a whole layer away: 1.5
// times slower on a lattice of the mono bed's size). Within a cell the present order is kept.
// (A Z-order curve over x and y measured no better on a 200 000-bead bed.)
std::vector<std::uint32_t> NeighborList::spatial_order(const std::vector<Vec3>& position) {
  fit_grid(position); // the grid's shape only: the build that follows bins the beads
  const std::size_t n = position.size();
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::uint32_t> key(n), start(cells + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = position[i];
    key[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cell_of(p, 1)) * dims_[0] + cell_of(p, 0)) * dims_[2] + cell_of(p, 2));
    ++start[key[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  for (std::size_t i = 0; i < n; ++i) order[start[key[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

void NeighborList::renumber(const std::vector<std::uint32_t>& new_of_old) {
  const std::size_t n = new_of_old.size();
  const bool have_list = row_offset_.size() == n + 1;
  next_offset_.assign(n + 1, 0);
  auto live = [](const Vec3& h) { return h.x() != 0 || h.y() != 0 || h.z() != 0; };
  if (have_list)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = row_offset_[i]; k < row_offset_[i + 1]; ++k)
        if (live(tangential_overlap_[k])) ++next_offset_[std::min(new_of_old[i], new_of_old[partner_[k]]) + 1];
  for (std::size_t i = 0; i < n; ++i) next_offset_[i + 1] += next_offset_[i];
  next_neighbor_.resize(next_offset_[n]);
  next_tangential_overlap_.resize(next_offset_[n]);
  if (have_list) {
    std::vector<std::size_t> at(next_offset_.begin(), next_offset_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = row_offset_[i]; k < row_offset_[i + 1]; ++k) {
        if (!live(tangential_overlap_[k])) continue;
        const std::uint32_t a = new_of_old[i], b = new_of_old[partner_[k]];
        // ξ is i's surface displacement relative to j's: it changes sign with the roles.
        const std::size_t slot = at[std::min(a, b)]++;
        next_neighbor_[slot] = std::max(a, b);
        next_tangential_overlap_[slot] = a < b ? tangential_overlap_[k] : Vec3(-tangential_overlap_[k]);
      }
  }
  // Rows sorted by partner, as build() expects (rows hold a few contacts: insertion sort).
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = next_offset_[i] + 1; k < next_offset_[i + 1]; ++k)
      for (std::size_t m = k; m > next_offset_[i] && next_neighbor_[m - 1] > next_neighbor_[m]; --m) {
        std::swap(next_neighbor_[m - 1], next_neighbor_[m]);
        std::swap(next_tangential_overlap_[m - 1], next_tangential_overlap_[m]);
      }
  row_offset_.swap(next_offset_);
  partner_.swap(next_neighbor_);
  tangential_overlap_.swap(next_tangential_overlap_);
  position_at_build_.clear();
  ++generation_;
}

// Counted into rows, then each row (a few entries) sorted by partner.
void NeighborList::carry(std::size_t n, std::vector<Carried> contacts) {
  row_offset_.assign(n + 1, 0);
  for (const auto& c : contacts) ++row_offset_[c.row + 1];
  for (std::size_t i = 0; i < n; ++i) row_offset_[i + 1] += row_offset_[i];
  partner_.resize(contacts.size());
  tangential_overlap_.resize(contacts.size());
  std::vector<std::size_t> at(row_offset_.begin(), row_offset_.end() - 1);
  for (const Carried& c : contacts) {
    const std::size_t k = at[c.row]++;
    partner_[k] = c.partner, tangential_overlap_[k] = c.tangential_overlap;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = row_offset_[i] + 1; k < row_offset_[i + 1]; ++k) // insertion sort of the row
      for (std::size_t m = k; m > row_offset_[i] && partner_[m - 1] > partner_[m]; --m)
        std::swap(partner_[m - 1], partner_[m]), std::swap(tangential_overlap_[m - 1], tangential_overlap_[m]);
  position_at_build_.clear();
  ++generation_;
}

// The build's input, and how its rows are cut into fixed blocks (4 per thread, one for one
// thread, so that a slow thread holds up little), each taken by whichever thread is free: the
// result does not depend on which thread built a block.
struct NeighborList::BuildInput {
  const Vec3* x;
  const double* r;
  std::size_t n, owned;
  const std::uint32_t* id;
  std::size_t blocks;
  std::size_t begin(std::size_t block) const { return ThreadTeam::block_begin(n, block, blocks); }
};

void NeighborList::build(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         const std::vector<double>& allowance, std::size_t owned, const std::uint32_t* id) {
  const std::size_t n = position.size();
  owned = std::min(owned, n);
  make_grid(position);
  const double base = base_allowance();
  if (allowance.size() == n) allowance_ = allowance; else allowance_.assign(n, base);
  wide_.assign(n, 0);
  wide_beads_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (allowance_[i] > base) wide_[i] = 1, wide_beads_.push_back(static_cast<std::uint32_t>(i));
  find_wide_pairs(position, radius, owned, id);
  const BuildInput in{position.data(), radius.data(), n, owned, id, members() == 1 ? std::size_t{1} : 4 * static_cast<std::size_t>(members())};
  thread_entries_.resize(in.blocks);
  thread_row_counts_.resize(in.blocks);
  const bool have_old = row_offset_.size() == n + 1;
  auto find_block = [&](std::size_t block) {
    if (owned < n) find_block_rows<true>(block, in);
    else find_block_rows<false>(block, in);
  };
  run_blocks(in.blocks, find_block);
  // The new CSR offsets.
  next_offset_.resize(n + 1);
  std::size_t i = 0;
  next_offset_[0] = 0;
  for (std::size_t t = 0; t < in.blocks; ++t)
    for (auto c : thread_row_counts_[t]) next_offset_[i + 1] = next_offset_[i] + c, ++i;
  next_neighbor_.resize(next_offset_[n]);
  next_tangential_overlap_.resize(next_offset_[n]);
  run_blocks(in.blocks, [&](std::size_t block) { place_block_rows(block, in, have_old); });
  row_offset_.swap(next_offset_);
  partner_.swap(next_neighbor_);
  tangential_overlap_.swap(next_tangential_overlap_);
  position_at_build_ = position;
  ++builds_;
  ++generation_;
  if (wide_beads_.empty()) allowance_.clear(); // uniform: skin/2 for all
}

void NeighborList::run_blocks(std::size_t blocks, const std::function<void(std::size_t)>& f) {
  if (team_) team_->run_chunks(blocks, f);
  else for (std::size_t b = 0; b < blocks; ++b) f(b);
}

// One block's rows, in contiguous blocks of beads (so the result does not depend on
// scheduling): each row scans the 27 cells around its bead. A decomposed run's ghosts have
// empty rows, and an owned-ghost pair is kept where the owned bead has the lower log number.
template <bool decomposed> void NeighborList::find_block_rows(std::size_t block, const BuildInput& in) {
  const std::size_t begin = in.begin(block), end = in.begin(block + 1);
  auto& entries = thread_entries_[block];
  auto& counts = thread_row_counts_[block];
  std::size_t used = 0; // entries[0, used) hold this block's rows so far
  counts.assign(end - begin, 0);
  const Vec3* const x = in.x;
  const double* const r = in.r;
  const std::uint32_t* const beads = cell_beads_.data();
  const std::uint32_t* const start = cell_start_.data();
  const std::uint8_t* const wide = wide_.data();
  for (std::size_t i = begin; i < end; ++i) {
    if (decomposed && i >= in.owned) continue; // a ghost's row is empty (its count 0)
    const Vec3 p = x[i];
    const std::uint32_t id_i = decomposed ? in.id[i] : 0;
    const double reach_i = r[i] + skin_; // R_i + R_j + a_i + a_j with a = skin/2 for both
    const int cx = cell_of(p, 0), cy = cell_of(p, 1), cz = cell_of(p, 2);
    const std::size_t row_start = used;
    const std::size_t wide_begin = wide_row_start_[i], wide_end = wide_row_start_[i + 1];
    // Room for every bead the 27 cells can hold and the wide pairs, so that the scan below
    // writes without a check.
    const std::size_t room = 27 * max_cell_beads_ + (wide_end - wide_begin);
    if (entries.size() < used + room) entries.resize(std::max(2 * entries.size(), used + room));
    std::uint32_t* const out = entries.data();
    if (!wide[i]) { // a wide bead's row is all wide pairs
      const std::size_t c_lo = static_cast<std::size_t>(std::max(0, cx - 1));
      const std::size_t c_hi = static_cast<std::size_t>(std::min(dims_[0] - 1, cx + 1));
      for (int z = std::max(0, cz - 1); z <= std::min(dims_[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(dims_[1] - 1, cy + 1); ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0];
          // Three adjacent cells. Every bead there is written to the next place and kept (the
          // count advanced by 0 or 1) only if it is a later, narrow bead within reach: no branch,
          // as about half are earlier beads, in no order a predictor could learn.
          for (std::uint32_t k = start[row + c_lo]; k < start[row + c_hi + 1]; ++k) {
            const std::uint32_t j = beads[k];
            const double cutoff = reach_i + r[j];
            bool keep = (j > i) & (wide[j] == 0) & ((p - x[j]).squaredNorm() < cutoff * cutoff);
            if constexpr (decomposed) keep &= (j < in.owned) | (id_i < in.id[j]);
            out[used] = j;
            used += keep;
          }
        }
    }
    for (std::size_t e = wide_begin; e < wide_end; ++e) out[used++] = wide_pairs_[e].second;
    // Rows sorted by partner (a few entries, mostly in order already: insertion sort).
    if (!wide[i])
      for (std::size_t a = row_start + 1; a < used; ++a)
        for (std::size_t b = a; b > row_start && out[b - 1] > out[b]; --b) std::swap(out[b - 1], out[b]);
    counts[i - begin] = static_cast<std::uint32_t>(used - row_start);
  }
  entries.resize(used);
}

// One block's entries into the new list, and ξ carried over from the old list by merging sorted rows.
void NeighborList::place_block_rows(std::size_t block, const BuildInput& in, bool have_old) {
  const std::size_t begin = in.begin(block), end = in.begin(block + 1);
  const auto& entries = thread_entries_[block];
  std::copy(entries.begin(), entries.end(), next_neighbor_.begin() + static_cast<std::ptrdiff_t>(next_offset_[begin]));
  for (std::size_t i = begin; i < end; ++i) {
    std::size_t b = next_offset_[i];
    const std::size_t b_end = next_offset_[i + 1];
    if (have_old) {
      std::size_t a = row_offset_[i];
      const std::size_t a_end = row_offset_[i + 1];
      while (a < a_end && b < b_end) {
        if (partner_[a] < next_neighbor_[b]) ++a;
        else if (partner_[a] > next_neighbor_[b]) next_tangential_overlap_[b++] = Vec3::Zero();
        else next_tangential_overlap_[b++] = tangential_overlap_[a++];
      }
    }
    for (; b < b_end; ++b) next_tangential_overlap_[b] = Vec3::Zero();
  }
}

void NeighborList::restore(std::vector<std::size_t> offsets, std::vector<std::uint32_t> neighbors,
                           std::vector<Vec3> tangential_overlap, std::vector<Vec3> build_positions, std::size_t builds,
                           std::vector<double> allowances) {
  allowance_ = std::move(allowances);
  row_offset_ = std::move(offsets);
  partner_ = std::move(neighbors);
  tangential_overlap_ = std::move(tangential_overlap);
  position_at_build_ = std::move(build_positions);
  builds_ = builds;
  ++generation_;
}

} // namespace tumble
