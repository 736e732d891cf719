#include "neighbor/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace tumble {

void NeighborList::configure(const Vec3& lower, const Vec3& upper, double max_diameter, double skin,
                             int threads) {
  (void)lower, (void)upper;
  skin_ = skin;
  min_cell_size_ = max_diameter + skin;
  threads_ = std::max(1, threads);
  builds_ = 0;
  position_at_build_.clear();
}

int NeighborList::cell_of(const Vec3& p, int axis) const {
  const double width = cell_size_;
  const int c = static_cast<int>(std::floor((p[axis] - lower_[axis]) / width));
  return std::clamp(c, 0, dims_[axis] - 1);
}

bool NeighborList::needs_rebuild(const std::vector<Vec3>& position) const {
  if (position_at_build_.size() != position.size()) return true;
  const double limit = 0.25 * skin_ * skin_; // (skin/2)^2
  const std::size_t n = position.size();
  int moved = 0;
#pragma omp parallel for num_threads(threads_) reduction(| : moved) schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if ((position[i] - position_at_build_[i]).squaredNorm() > limit) moved = 1;
  return moved != 0;
}

void NeighborList::build(const std::vector<Vec3>& position, const std::vector<double>& radius) {
  const std::size_t n = position.size();
  // Cells over the beads' bounding box (not the drum's: a huge test drum must not cost memory),
  // widened when that would make more cells than a few per bead.
  {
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
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  // Counting sort of beads into cells.
  std::vector<std::uint32_t> cell(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = position[i];
    cell[i] = static_cast<std::uint32_t>((cell_of(p, 2) * dims_[1] + cell_of(p, 1)) * dims_[0] + cell_of(p, 0));
    ++cell_start_[cell[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_beads_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_beads_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Rows in contiguous per-thread blocks of beads, so the result does not depend on scheduling.
  thread_entries_.resize(threads_);
  thread_row_counts_.resize(threads_);
#pragma omp parallel num_threads(threads_)
  {
    const int t = omp_get_thread_num();
    const std::size_t begin = n * t / threads_, end = n * (t + 1) / threads_;
    auto& entries = thread_entries_[t];
    auto& counts = thread_row_counts_[t];
    entries.clear();
    counts.assign(end - begin, 0);
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3& p = position[i];
      const int cx = cell_of(p, 0), cy = cell_of(p, 1), cz = cell_of(p, 2);
      const std::size_t row_start = entries.size();
      for (int z = std::max(0, cz - 1); z <= std::min(dims_[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(dims_[1] - 1, cy + 1); ++y)
          for (int x = std::max(0, cx - 1); x <= std::min(dims_[0] - 1, cx + 1); ++x) {
            const std::size_t c = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
              const std::uint32_t j = cell_beads_[k];
              if (j <= i) continue;
              const double cutoff = radius[i] + radius[j] + skin_;
              if ((p - position[j]).squaredNorm() < cutoff * cutoff) entries.push_back(j);
            }
          }
      std::sort(entries.begin() + static_cast<std::ptrdiff_t>(row_start), entries.end());
      counts[i - begin] = static_cast<std::uint32_t>(entries.size() - row_start);
    }
  }

  // New CSR, then carry history over from the old list by merging sorted rows.
  std::vector<std::size_t> new_offset(n + 1, 0);
  {
    std::size_t i = 0;
    for (int t = 0; t < threads_; ++t)
      for (auto c : thread_row_counts_[t]) new_offset[i + 1] = new_offset[i] + c, ++i;
  }
  std::vector<std::uint32_t> new_neighbor(new_offset[n]);
  {
    std::size_t at = 0;
    for (int t = 0; t < threads_; ++t) {
      std::copy(thread_entries_[t].begin(), thread_entries_[t].end(), new_neighbor.begin() + static_cast<std::ptrdiff_t>(at));
      at += thread_entries_[t].size();
    }
  }
  std::vector<Vec3> new_history(new_neighbor.size(), Vec3::Zero());
  if (row_offset.size() == n + 1) {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t a = row_offset[i], b = new_offset[i];
      const std::size_t a_end = row_offset[i + 1], b_end = new_offset[i + 1];
      while (a < a_end && b < b_end) {
        if (neighbor[a] < new_neighbor[b]) ++a;
        else if (neighbor[a] > new_neighbor[b]) ++b;
        else new_history[b++] = tangential_overlap[a++];
      }
    }
  }
  row_offset = std::move(new_offset);
  neighbor = std::move(new_neighbor);
  tangential_overlap = std::move(new_history);

  balance_threads();
  position_at_build_ = position;
  ++builds_;
}

void NeighborList::restore(std::vector<std::size_t> offsets, std::vector<std::uint32_t> neighbors,
                           std::vector<Vec3> history, std::vector<Vec3> build_positions, std::size_t builds) {
  row_offset = std::move(offsets);
  neighbor = std::move(neighbors);
  tangential_overlap = std::move(history);
  position_at_build_ = std::move(build_positions);
  builds_ = builds;
  balance_threads();
}

// Balance the force loop: split rows so that each thread gets as many entries + beads.
void NeighborList::balance_threads() {
  const std::size_t n = row_offset.empty() ? 0 : row_offset.size() - 1;
  thread_row.assign(threads_ + 1, n);
  thread_row[0] = 0;
  const double total = static_cast<double>(neighbor.size() + n);
  for (int t = 1; t < threads_; ++t) {
    const double target = total * t / threads_;
    std::size_t lo = 0, hi = n;
    while (lo < hi) { // first row whose cumulative work reaches the target
      const std::size_t mid = (lo + hi) / 2;
      if (static_cast<double>(row_offset[mid] + mid) < target) lo = mid + 1; else hi = mid;
    }
    thread_row[t] = std::max(lo, thread_row[t - 1]);
  }
}

} // namespace tumble
