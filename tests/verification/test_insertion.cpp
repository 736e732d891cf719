// Random insertion: every bead placed inside the drum without overlap, and tiny beads in a big
// drum cost no more memory than a few cells per bead (0.1 mm beads in a 0.3 m drum once asked
// for 3.5e9 cells).
#include <catch2/catch.hpp>

#include <cmath>

#include "case/case_loader.h"
#include "core/bed_observables.h"
#include "core/simulation.h"
#include "support/paths.h"
#include "support/test_case.h"
#include "walls/drum_walls.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("insertion places tiny beads in a big drum inside it and without overlap", "[verification][insertion]") {
  TestCaseSpec spec;
  spec.diameter_m = 1e-4;
  spec.count = 300;
  spec.skin_m = 2e-5;
  spec.drum_diameter_m = 0.3;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  sim.insert_beads();
  const BeadState& p = sim.beads();
  REQUIRE(p.size() == 300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(inside_drum(sim.parameters().drum, p.position[i], 0.0));
    for (std::size_t j = i + 1; j < p.size(); ++j) CHECK((p.position[i] - p.position[j]).norm() >= p.radius[i] + p.radius[j]);
  }
}

// Random sequential addition of a size mixture jams near a packing of 0.2 in a thin slice: the
// small-drum bed at 35 % fill (cases/campaigns/sweep-small-drum.toml) stops at about bead 2750 of
// 3780 in the shuffled order. Placed again with the largest beads first it goes in: inside the
// drum, no overlap, and still mixed (each bead at a uniform random point of the same region), so
// each population's mean height is the bed's within a few bead diameters.
TEST_CASE("a bi-size bed too dense for the shuffled order goes in with the largest beads first, mixed",
          "[verification][insertion]") {
  const Case c = load_case_file(source_path("cases/small-drum.toml"), {"populations.small.count=3360", "populations.large.count=420"});
  Simulation sim(resolve_run(c), 1);
  sim.insert_beads();
  const BeadState& p = sim.beads();
  REQUIRE(p.size() == 3780);
  double height[2] = {0, 0};
  std::size_t count[2] = {0, 0};
  std::size_t outside = 0, overlaps = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!inside_drum(sim.parameters().drum, p.position[i], 0.0))
      ++outside;
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j]) ++overlaps;
    const int s = p.radius[i] > 1.5e-3 ? 1 : 0;
    height[s] += p.position[i].y();
    ++count[s];
  }
  CHECK(outside == 0);
  CHECK(overlaps == 0);
  REQUIRE(count[0] == 3360);
  REQUIRE(count[1] == 420);
  // The bed spans about 45 mm of height; the means of 3360 and 420 uniform points differ by
  // about 1 mm (one sd); 4 mm (a large bead's diameter) would be a layered bed.
  CHECK(std::abs(height[0] / count[0] - height[1] / count[1]) < 4e-3);
}
