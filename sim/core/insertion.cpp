// Random insertion: beads placed one by one at random points of the lower part of the still drum,
// rejected when they would overlap a placed bead or a wall; the populations are shuffled first,
// so the bed starts randomly mixed (design.md). The region grows upward if it fills up.
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// Every bead's species, the populations shuffled: Fisher-Yates with our own generator
// (std::shuffle's use of it is unspecified).
std::vector<int> shuffled_species(const BedParameters& r, Random& rng) {
  std::vector<int> species;
  for (std::size_t s = 0; s < r.species.size(); ++s) species.insert(species.end(), r.species[s].count, static_cast<int>(s));
  for (std::size_t i = species.size(); i > 1; --i) std::swap(species[i - 1], species[rng.below(i)]);
  return species;
}

// The beads placed so far in a coarse grid, for the overlap test: cells at least a bead pair wide,
// and no more of them than a few per bead (tiny beads in a big drum must not cost memory): a
// wider cell only holds more candidates.
class PlacedBeads {
public:
  PlacedBeads(const DrumGeometry& drum, double max_r, double gap, std::size_t beads)
      : radius_m_(drum.inner_radius_m), gap_(gap),
        cell_(std::max(2 * max_r + gap, std::cbrt(4 * drum.inner_radius_m * drum.inner_radius_m * drum.depth_m /
                                                  (4 * static_cast<double>(beads) + 64)))),
        nx_(static_cast<int>(std::ceil(2 * drum.inner_radius_m / cell_)) + 1),
        nz_(static_cast<int>(std::ceil(drum.depth_m / cell_)) + 1),
        grid_(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_)) {
    position.reserve(beads);
  }
  // Places a bead of radius r at c unless it would overlap one placed already (within the gap).
  bool place(const Vec3& c, double r) {
    int cx, cy, cz;
    cell_of(c, cx, cy, cz);
    for (int k = std::max(0, cz - 1); k <= std::min(nz_ - 1, cz + 1); ++k)
      for (int j = std::max(0, cy - 1); j <= std::min(nx_ - 1, cy + 1); ++j)
        for (int i = std::max(0, cx - 1); i <= std::min(nx_ - 1, cx + 1); ++i)
          for (auto o : grid_[(static_cast<std::size_t>(k) * nx_ + j) * nx_ + i]) {
            const double reach = r + radius[o] + gap_;
            if ((position[o] - c).squaredNorm() < reach * reach) return false;
          }
    grid_[(static_cast<std::size_t>(cz) * nx_ + cy) * nx_ + cx].push_back(static_cast<std::uint32_t>(position.size()));
    position.push_back(c);
    radius.push_back(r);
    return true;
  }
  // The placed beads' order by cell (y, then x, then z), so that neighbours sit close in memory.
  std::vector<std::size_t> cell_order() const {
    std::vector<std::size_t> order(position.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::size_t i) {
      int cx, cy, cz;
      cell_of(position[i], cx, cy, cz);
      return (static_cast<long long>(cy) * nx_ + cx) * nz_ + cz;
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    return order;
  }

  std::vector<Vec3> position;
  std::vector<double> radius;

private:
  void cell_of(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = std::clamp(static_cast<int>((x.x() + radius_m_) / cell_), 0, nx_ - 1);
    cy = std::clamp(static_cast<int>((x.y() + radius_m_) / cell_), 0, nx_ - 1);
    cz = std::clamp(static_cast<int>(x.z() / cell_), 0, nz_ - 1);
  }
  double radius_m_, gap_, cell_;
  int nx_, nz_;
  std::vector<std::vector<std::uint32_t>> grid_;
};

} // namespace

// The inserted bed in log order; with a split, only the beads of this rank's sub-domain (cut
// from these positions) are placed, with their log numbers.
void Simulation::place_own_beads(const std::vector<std::int32_t>& species_by_id, std::vector<Vec3> position_by_id, DomainLink* split) {
  const std::size_t n = species_by_id.size();
  std::vector<int> mine_species;
  std::vector<Vec3> mine_position;
  std::vector<std::uint32_t> mine_id;
  const std::vector<int> owner = split ? split->cut_for(position_by_id) : std::vector<int>();
  for (std::size_t i = 0; i < n; ++i) {
    if (split && owner[i] != split->rank()) continue;
    mine_species.push_back(species_by_id[i]), mine_position.push_back(position_by_id[i]);
    mine_id.push_back(static_cast<std::uint32_t>(i));
  }
  position_by_id = {};
  place_beads(mine_species, mine_position, mine_id, split != nullptr); // a split bed's list and sums: attach_share's
}

std::vector<std::int32_t> Simulation::insert_beads(DomainLink* split) {
  const DrumGeometry& drum = params_.drum;
  Random rng(params_.seed);
  const std::vector<int> species = shuffled_species(params_, rng);
  double max_r = 0;
  for (const auto& s : params_.species) max_r = std::max(max_r, s.radius_m);
  const double gap = 0.02 * max_r;
  const double baffle_reach = drum.baffle_count > 0 ? drum.baffle_height_m : 0.0;
  const double r_free = drum.inner_radius_m - baffle_reach - gap; // clear of the baffles at any angle
  const double z0 = gap, z1 = drum.depth_m - gap;
  // Insertion region: the part of the disc below y = top that holds the solid at a loose packing.
  constexpr double loose_packing = 0.25;
  const double area_needed = params_.solid_volume_m3 / loose_packing / (z1 - z0 - 2 * max_r);
  double top = -r_free;
  while (top < r_free && segment_area(r_free - max_r, top) < area_needed) top += 0.001 * r_free;

  // Each bead at a random point of the region, in the shuffled order; where that jams (random
  // sequential addition of mixed sizes fills up near a packing of 0.2 in a thin slice, as the
  // small beads take the gaps the large ones need), once more with the largest beads first, which
  // packs denser and leaves the bed as randomly mixed (each bead still at a uniform random point).
  // A bed that inserts the first way is placed as it always was.
  auto insert_in = [&](const std::vector<int>& order_species, PlacedBeads& placed, double region_top) -> std::size_t {
    double top = region_top;
    for (std::size_t b = 0; b < order_species.size(); ++b) {
      const double r = params_.species[static_cast<std::size_t>(order_species[b])].radius_m;
      bool done = false;
      for (int attempt = 0; attempt < 200000 && !done; ++attempt) {
        if (attempt > 0 && attempt % 2000 == 0) top = std::min(r_free, top + 0.01 * r_free);
        const double rmax = r_free - r;
        const double x = rng.uniform(-rmax, rmax), y = rng.uniform(-rmax, std::min(top, rmax));
        const double z = rng.uniform(z0 + r, z1 - r);
        if (x * x + y * y > rmax * rmax) continue;
        done = placed.place(Vec3(x, y, z), r);
      }
      if (!done) return b;
    }
    return order_species.size();
  };
  std::vector<int> placed_species = species;
  PlacedBeads placed(drum, max_r, gap, species.size());
  if (const std::size_t failed = insert_in(placed_species, placed, top); failed < species.size()) {
    std::stable_sort(placed_species.begin(), placed_species.end(), [&](int a, int b) {
      return params_.species[static_cast<std::size_t>(a)].radius_m > params_.species[static_cast<std::size_t>(b)].radius_m;
    });
    placed = PlacedBeads(drum, max_r, gap, species.size());
    if (insert_in(placed_species, placed, top) < species.size())
      throw InputError(params_.source + ": populations: could not insert bead " + std::to_string(failed) +
                       " without overlap, even with the largest beads first: the bed is too dense for random insertion");
  }
  // Log numbers in cell order; with a split, this rank's beads alone placed here.
  const std::vector<std::size_t> order = placed.cell_order();
  std::vector<std::int32_t> species_by_id(order.size());
  std::vector<Vec3> position_by_id(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) species_by_id[i] = placed_species[order[i]], position_by_id[i] = placed.position[order[i]];
  placed = PlacedBeads(drum, max_r, gap, 0); // freed before the beads' state is made
  place_own_beads(species_by_id, std::move(position_by_id), split);
  return species_by_id;
}

} // namespace tumble
