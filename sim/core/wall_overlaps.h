#pragma once
// Each bead's tangential overlap ξ with the walls, one slot per wall it may touch (the cylinder,
// the two plates, each baffle: walls/drum_walls.h), and whether it touched a wall last step: only
// such a bead may hold a non-zero ξ, so the contact loop skips the others' slots.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/vec3.h"

namespace tumble {

struct WallOverlaps {
  int slots = 0;
  std::vector<Vec3> tangential_overlap; // [bead * slots + slot]
  std::vector<std::uint8_t> touching;   // per bead: touched a wall last step

  std::size_t width() const { return static_cast<std::size_t>(slots); }
  Vec3* of(std::size_t bead) { return &tangential_overlap[bead * width()]; }
  const Vec3* of(std::size_t bead) const { return &tangential_overlap[bead * width()]; }
  // n beads, none touching.
  void reset(std::size_t n) {
    tangential_overlap.assign(n * width(), Vec3::Zero());
    touching.assign(n, 0);
  }
  // The bead at new index i is the one at old index order[i] (fewer indices: only those kept).
  void permute(const std::vector<std::uint32_t>& order) {
    std::vector<Vec3> out;
    out.reserve(std::max(order.size() * width(), tangential_overlap.size())); // as Particles::permute
    if (width() > 0)
      for (const std::uint32_t i : order) out.insert(out.end(), of(i), of(i) + width());
    tangential_overlap.swap(out);
  }
  // After ξ was set from outside (a checkpoint, a migration): which beads may hold one.
  void refresh_touching() {
    const std::size_t n = width() ? tangential_overlap.size() / width() : 0;
    touching.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t s = 0; s < width(); ++s)
        if (!of(i)[s].isZero(0)) touching[i] = 1;
  }
};

} // namespace tumble
