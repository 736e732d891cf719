// Random insertion: beads placed one by one at random points of the lower part of the still drum,
// rejected when they would overlap a placed bead or a wall; the populations are shuffled first,
// so the bed starts randomly mixed (design.md). The region grows upward if it fills up.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "case/derived.h"
#include "common/error.h"
#include "core/random.h"
#include "core/simulation.h"

namespace tumble {

namespace {
// Area of the circle segment of radius R below the chord y = h (-R <= h <= R).
double segment_area(double radius, double h) {
  const double c = std::clamp(h / radius, -1.0, 1.0);
  return radius * radius * (std::acos(-c) + c * std::sqrt(1 - c * c));
}
} // namespace

void Simulation::insert_beads() {
  Random rng(case_.seed);
  std::vector<int> species;
  for (std::size_t s = 0; s < case_.populations.size(); ++s)
    species.insert(species.end(), case_.populations[s].count, static_cast<int>(s));
  // Fisher-Yates with our own generator (std::shuffle's use of it is unspecified).
  for (std::size_t i = species.size(); i > 1; --i) std::swap(species[i - 1], species[rng.below(i)]);

  double max_r = 0;
  for (const auto& p : case_.populations) max_r = std::max(max_r, p.diameter_m / 2);
  const double gap = 0.02 * max_r;
  const double baffle_reach = drum_.baffle_count > 0 ? drum_.baffle_height_m : 0.0;
  const double r_free = drum_.inner_radius_m - baffle_reach - gap; // clear of the baffles at any angle
  const double z0 = gap, z1 = drum_.depth_m - gap;
  // Insertion region: the part of the disc below y = top that holds the solid at a loose packing.
  constexpr double loose_packing = 0.25;
  const double solid = derive(case_).solid_volume_m3;
  const double area_needed = solid / loose_packing / (z1 - z0 - 2 * max_r);
  double top = -r_free;
  while (top < r_free && segment_area(r_free - max_r, top) < area_needed) top += 0.001 * r_free;

  // A coarse grid of placed beads for the overlap test.
  // Cells at least a bead pair wide, and no more of them than a few per bead (tiny beads in a
  // big drum must not cost memory): a wider cell only holds more candidates.
  const double n_beads = static_cast<double>(species.size());
  const double cell = std::max(2 * max_r + gap, std::cbrt(4 * drum_.inner_radius_m * drum_.inner_radius_m * drum_.depth_m / (4 * n_beads + 64)));
  const int nx = static_cast<int>(std::ceil(2 * drum_.inner_radius_m / cell)) + 1;
  const int nz = static_cast<int>(std::ceil(drum_.depth_m / cell)) + 1;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
  auto cell_index = [&](const Vec3& x, int& cx, int& cy, int& cz) {
    cx = std::clamp(static_cast<int>((x.x() + drum_.inner_radius_m) / cell), 0, nx - 1);
    cy = std::clamp(static_cast<int>((x.y() + drum_.inner_radius_m) / cell), 0, nx - 1);
    cz = std::clamp(static_cast<int>(x.z() / cell), 0, nz - 1);
  };
  std::vector<Vec3> position;
  std::vector<double> radius;
  position.reserve(species.size());
  for (std::size_t b = 0; b < species.size(); ++b) {
    const double r = case_.populations[static_cast<std::size_t>(species[b])].diameter_m / 2;
    bool placed = false;
    for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) top = std::min(r_free, top + 0.01 * r_free);
      const double rmax = r_free - r;
      const double x = rng.uniform(-rmax, rmax), y = rng.uniform(-rmax, std::min(top, rmax));
      const double z = rng.uniform(z0 + r, z1 - r);
      if (x * x + y * y > rmax * rmax) continue;
      const Vec3 c(x, y, z);
      int cx, cy, cz;
      cell_index(c, cx, cy, cz);
      bool free = true;
      for (int k = std::max(0, cz - 1); k <= std::min(nz - 1, cz + 1) && free; ++k)
        for (int j = std::max(0, cy - 1); j <= std::min(nx - 1, cy + 1) && free; ++j)
          for (int i = std::max(0, cx - 1); i <= std::min(nx - 1, cx + 1) && free; ++i)
            for (auto o : grid[(static_cast<std::size_t>(k) * nx + j) * nx + i]) {
              const double reach = r + radius[o] + gap;
              if ((position[o] - c).squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
      if (!free) continue;
      grid[(static_cast<std::size_t>(cz) * nx + cy) * nx + cx].push_back(static_cast<std::uint32_t>(position.size()));
      position.push_back(c);
      radius.push_back(r);
      placed = true;
    }
    if (!placed)
      throw InputError(case_.source_path + ": populations: could not insert bead " + std::to_string(b) +
                       " without overlap: the bed is too dense for random insertion");
  }
  // Order beads by cell (y, then x, then z) so that neighbours sit close in memory.
  std::vector<std::size_t> order(position.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) {
    int cx, cy, cz;
    cell_index(position[i], cx, cy, cz);
    return (static_cast<long long>(cy) * nx + cx) * nz + cz;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<int> sorted_species(order.size());
  std::vector<Vec3> sorted_position(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted_species[i] = species[order[i]];
    sorted_position[i] = position[order[i]];
  }
  place_beads(sorted_species, sorted_position);
}

} // namespace tumble
