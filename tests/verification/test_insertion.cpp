// Random insertion: every bead placed inside the drum without overlap, and tiny beads in a big
// drum cost no more memory than a few cells per bead (0.1 mm beads in a 0.3 m drum once asked
// for 3.5e9 cells).
#include <catch2/catch.hpp>

#include "core/simulation.h"
#include "support/test_case.h"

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
  const Particles& p = sim.particles();
  REQUIRE(p.size() == 300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(inside_drum(sim.drum(), p.position[i], 0.0));
    for (std::size_t j = i + 1; j < p.size(); ++j) CHECK((p.position[i] - p.position[j]).norm() >= p.radius[i] + p.radius[j]);
  }
}
