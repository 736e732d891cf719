// The neighbour list against an all-pairs search on a random bed, with per-bead allowances (some
// beads "wide"); contact history carried across rebuilds and across a renumbering of the beads;
// a bed re-sorted in cell order against the same bed never sorted, and 1 against 2 threads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "core/bed_observables.h"
#include "core/contact_loop.h"
#include "core/random.h"
#include "core/simulation.h"
#include "neighbor/neighbor_list.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
using Pair = std::pair<std::uint32_t, std::uint32_t>;

std::set<Pair> list_pairs(const NeighborList& nl) {
  std::set<Pair> out;
  for (std::size_t i = 0; i + 1 < nl.offset_array().size(); ++i)
    for (std::size_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      CHECK(nl.partners()[k] > i);
      if (k > nl.offsets()[i]) CHECK(nl.partners()[k] > nl.partners()[k - 1]); // rows sorted
      out.emplace(static_cast<std::uint32_t>(i), nl.partners()[k]);
    }
  return out;
}

// Every pair closer than R_i + R_j + a_i + a_j (the list's definition), by brute force.
std::set<Pair> all_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, const std::vector<double>& a) {
  std::set<Pair> out;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() < r[i] + r[j] + a[i] + a[j]) out.emplace(i, j);
  return out;
}

struct Bed {
  std::vector<Vec3> x;
  std::vector<double> r;
};
Bed random_bed(std::size_t n, std::uint64_t seed) {
  Random rng(seed);
  Bed b;
  for (std::size_t i = 0; i < n; ++i) {
    b.x.emplace_back(rng.uniform(0, 0.03), rng.uniform(0, 0.03), rng.uniform(0, 0.012));
    b.r.push_back(rng.uniform() < 0.5 ? 0.0015 : 0.001);
  }
  return b;
}
} // namespace

TEST_CASE("the neighbour list holds exactly the pairs an all-pairs search finds, wide beads included",
          "[verification][neighbor]") {
  const Bed bed = random_bed(1500, 11);
  const double skin = 0.0006;
  for (int threads : {1, 2, 3}) {
    ThreadTeam team(threads);
    NeighborList nl;
    nl.configure(0.003, skin, &team);
    Random rng(5);
    std::vector<double> a(bed.x.size(), skin / 2);
    for (auto& v : a)
      if (rng.uniform() < 0.05) v = rng.uniform(skin / 2, nl.max_allowance());
    REQUIRE(nl.max_allowance() > skin / 2);
    nl.build(bed.x, bed.r, a);
    CHECK(list_pairs(nl) == all_pairs(bed.x, bed.r, a));
    nl.build(bed.x, bed.r); // uniform allowances
    CHECK(list_pairs(nl) == all_pairs(bed.x, bed.r, std::vector<double>(bed.x.size(), skin / 2)));
    ContactLoop loop{ContactModels{}};
    loop.plan_for(nl);
    const std::vector<std::size_t>& block_row = loop.block_rows();
    REQUIRE(block_row.size() == ContactLoop::block_count + 1);
    CHECK(block_row.front() == 0);
    CHECK(block_row.back() == bed.x.size());
    for (std::size_t b = 0; b + 1 < block_row.size(); ++b) // every partner of a block's rows in its reach
      for (std::size_t i = block_row[b]; i < block_row[b + 1]; ++i)
        for (std::size_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) CHECK(nl.partners()[k] < loop.window_ends()[b]);
  }
}

TEST_CASE("a decomposed bed's blocks: each partner in the block's rows, its window of later owned beads or its ghost window",
          "[verification][neighbor]") {
  // The beads with x above the middle are ghosts, after the owned ones (as a rank holds them);
  // ids at random, so that an owned-ghost pair is listed only where the owned bead's id is lower.
  Bed bed = random_bed(1500, 13);
  std::vector<std::size_t> order(bed.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return bed.x[i].x() < 0.015; });
  Bed ranked;
  for (std::size_t i : order) ranked.x.push_back(bed.x[i]), ranked.r.push_back(bed.r[i]);
  const std::size_t owned = static_cast<std::size_t>(
      std::count_if(ranked.x.begin(), ranked.x.end(), [](const Vec3& x) { return x.x() < 0.015; }));
  REQUIRE(owned > 0);
  REQUIRE(owned < ranked.x.size());
  std::vector<std::uint32_t> id(ranked.x.size());
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::uint32_t>(i);
  Random rng(3);
  for (std::size_t i = id.size() - 1; i > 0; --i) std::swap(id[i], id[static_cast<std::size_t>(rng.uniform() * (i + 1)) % (i + 1)]);
  ThreadTeam team(1);
  NeighborList nl;
  nl.configure(0.003, 0.0006, &team);
  nl.build(ranked.x, ranked.r, {}, owned, id.data());
  ContactLoop loop{ContactModels{}};
  loop.plan_for(nl, owned);
  const std::vector<std::size_t>& block_row = loop.block_rows();
  std::size_t ghost_partners = 0, window_total = 0, one_span_total = 0;
  for (std::size_t b = 0; b + 1 < block_row.size(); ++b) {
    const auto [ghost_begin, ghost_end] = loop.ghost_windows()[b];
    CHECK(loop.window_ends()[b] <= std::max(owned, block_row[b + 1])); // the owned window never reaches the ghosts
    CHECK(ghost_begin >= owned);
    window_total += loop.window_ends()[b] - block_row[b + 1] + (ghost_end > ghost_begin ? ghost_end - ghost_begin : 0);
    std::size_t reach = block_row[b + 1]; // one span: from the rows to the farthest partner
    for (std::size_t i = block_row[b]; i < block_row[b + 1]; ++i)
      for (std::size_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
        const std::size_t j = nl.partners()[k];
        reach = std::max(reach, j + 1);
        if (j >= owned) ++ghost_partners;
        const bool in_rows = j < block_row[b + 1], in_window = j < loop.window_ends()[b],
                   in_ghost_window = j >= ghost_begin && j < ghost_end;
        CHECK((in_rows || in_window || in_ghost_window));
      }
    one_span_total += reach - block_row[b + 1];
  }
  CHECK(ghost_partners > 0);
  // The two spans leave out the owned beads between a block's reach and the ghosts.
  CHECK(window_total < one_span_total);
}

TEST_CASE("contact tangential overlap ξ follows its pair across rebuilds and a renumbering of the beads", "[verification][neighbor]") {
  Bed bed = random_bed(800, 12);
  ThreadTeam team(2);
  NeighborList nl;
  nl.configure(0.003, 0.0006, &team);
  nl.build(bed.x, bed.r);
  // A distinct history for every pair, a function of the two beads' ids (antisymmetric).
  auto history_of = [](std::uint32_t a, std::uint32_t b) { return Vec3(a, b, 1.0 * a * b + 1); };
  std::map<Pair, Vec3> expected;
  for (std::size_t i = 0; i + 1 < nl.offset_array().size(); ++i)
    for (std::size_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k)
      if ((i + nl.partners()[k]) % 3 == 0) {
        nl.tangential_overlaps()[k] = history_of(static_cast<std::uint32_t>(i), nl.partners()[k]);
        expected[{static_cast<std::uint32_t>(i), nl.partners()[k]}] = nl.tangential_overlaps()[k];
      }
  REQUIRE(expected.size() > 100);
  // Move the beads a little and rebuild: every pair still in range keeps its history.
  Random rng(9);
  for (auto& p : bed.x) p += Vec3(rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4));
  nl.build(bed.x, bed.r);
  // Renumber the beads (reverse order) and rebuild: pair (i, j) is now (n-1-j, n-1-i) with the
  // roles swapped, so its history is negated.
  const std::size_t n = bed.x.size();
  std::vector<std::uint32_t> new_of_old(n);
  for (std::size_t i = 0; i < n; ++i) new_of_old[i] = static_cast<std::uint32_t>(n - 1 - i);
  std::reverse(bed.x.begin(), bed.x.end());
  std::reverse(bed.r.begin(), bed.r.end());
  nl.renumber(new_of_old);
  nl.build(bed.x, bed.r);
  std::size_t found = 0, zero = 0;
  for (std::size_t i = 0; i + 1 < nl.offset_array().size(); ++i)
    for (std::size_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      const std::uint32_t old_i = new_of_old[nl.partners()[k]], old_j = new_of_old[i]; // old_i < old_j
      const auto it = expected.find({old_i, old_j});
      if (it != expected.end()) {
        CHECK(nl.tangential_overlaps()[k] == Vec3(-it->second));
        ++found;
      } else {
        CHECK(nl.tangential_overlaps()[k] == Vec3::Zero());
        ++zero;
      }
    }
  CHECK(found > expected.size() * 9 / 10); // the beads moved 0.1 mm at most: nearly all pairs stay
  CHECK(zero > 0);
}

namespace {
// A flowing little drum: beads tumbling against four baffles for a few hundred steps.
std::unique_ptr<Simulation> tumbling(const Case& c, int threads, int steps) {
  auto sim = std::make_unique<Simulation>(resolve_run(c), threads);
  sim->insert_beads();
  sim->set_drum_speed(30.0 * 2 * M_PI / 60);
  sim->set_heat(true);
  for (int s = 0; s < steps; ++s) sim->step();
  return sim;
}
std::vector<Vec3> by_id(const BeadState& p, const std::vector<Vec3>& v) {
  std::vector<Vec3> out;
  p.in_id_order(v, out);
  return out;
}
} // namespace

TEST_CASE("re-sorting the beads and per-bead allowances change no physics beyond round-off; 1 and 2 threads agree bit for bit",
          "[verification][neighbor]") {
  TestCaseSpec spec;
  spec.drum_diameter_m = 0.06;
  spec.depth_m = 0.012;
  spec.baffles = 4;
  spec.baffle_height_m = 0.006;
  spec.count = 400;
  spec.gravity = 9.81;
  spec.rolling_friction = 0.01;
  spec.sort_interval_steps = 50;
  const Case sorted_case = test_case(spec);
  spec.sort_interval_steps = 0;
  const Case unsorted_case = test_case(spec);
  const int steps = 600;
  const auto sorted_run = tumbling(sorted_case, 2, steps), unsorted_run = tumbling(unsorted_case, 2, steps),
             single_run = tumbling(sorted_case, 1, steps);
  const Simulation &sorted = *sorted_run, &unsorted = *unsorted_run, &single = *single_run;
  // The sorted bed really was reordered.
  const auto& id = sorted.beads().id;
  CHECK(!std::is_sorted(id.begin(), id.end()));
  CHECK(std::is_sorted(unsorted.beads().id.begin(), unsorted.beads().id.end()));
  // Beads fall and collide, so round-off differences grow; over 600 steps they stay tiny.
  const auto a = by_id(sorted.beads(), sorted.beads().position);
  const auto b = by_id(unsorted.beads(), unsorted.beads().position);
  const auto c1 = by_id(single.beads(), single.beads().position);
  double worst_sorting = 0, worst_threads = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst_sorting = std::max(worst_sorting, (a[i] - b[i]).norm());
    worst_threads = std::max(worst_threads, (a[i] - c1[i]).norm());
  }
  INFO("largest position difference: sorting " << worst_sorting << " m, threads " << worst_threads << " m");
  CHECK(worst_sorting < 1e-9);
  CHECK(worst_threads == 0.0); // the contact loop's blocks do not depend on the thread count: bit for bit
  CHECK(std::abs(kinetic_energy(sorted) - kinetic_energy(unsorted)) <=
        1e-6 * kinetic_energy(unsorted));
  CHECK(std::abs(energy_residual(sorted)) <
        1e-9 * std::max(1e-30, std::abs(bed_heat_content(sorted))) + 1e-15);
  CHECK(sorted.contact_count() == unsorted.contact_count());
}
