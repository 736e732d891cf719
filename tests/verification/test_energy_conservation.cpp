// Energy is conserved with e = 1 and no friction over many collisions in a closed box (the still
// drum): kinetic plus Hertz elastic energy, U = 2/5 * (4/3 E* sqrt(R*)) delta^(5/2) per contact.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/bed_observables.h"
#include "core/random.h"
#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
double elastic_energy(const Simulation& sim) {
  const BeadState& p = sim.beads();
  double u = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
      if (overlap > 0)
        u += 0.4 * sim.parameters().tables.pair(p.species[i], p.species[j]).hertz *
             std::pow(overlap, 2.5);
    }
    WallContact contacts[8];
    const int n = find_wall_contacts(sim.parameters().drum,
                                     BaffleDirections(sim.parameters().drum, sim.drum_angle()),
                                     p.position[i], p.radius[i], contacts);
    for (int c = 0; c < n; ++c)
      u += 0.4 *
           sim.parameters().tables.wall(p.species[i], wall_part_of_slot(contacts[c].slot)).hertz *
           std::pow(contacts[c].overlap, 2.5);
  }
  return u;
}
} // namespace

TEST_CASE("energy is conserved with e = 1 and no friction in a closed box", "[verification][contact]") {
  TestCaseSpec spec;
  spec.restitution = 1.0;
  spec.static_friction = spec.wall_static_friction = 0;
  spec.drum_diameter_m = 0.04;
  spec.depth_m = 0.02;
  spec.count = 120;
  spec.second_count = 60; // two sizes
  spec.rayleigh_fraction = 0.1;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 2);
  sim.insert_beads();
  Random rng(3);
  for (auto& v : sim.beads().velocity)
    v = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
  sim.refresh();
  const double e0 = kinetic_energy(sim) + elastic_energy(sim);
  std::int64_t collisions = 0;
  double worst = 0;
  for (int s = 0; s < 60000; ++s) {
    sim.step();
    if (s % 100 == 0) {
      collisions += static_cast<std::int64_t>(sim.contact_count());
      worst = std::max(worst, std::abs(kinetic_energy(sim) + elastic_energy(sim) - e0) / e0);
    }
  }
  INFO("contacts seen in samples: " << collisions << ", worst relative drift " << worst);
  CHECK(collisions > 1000);  // many collisions
  CHECK(worst < 5e-4);       // Verlet's bounded error, no drift
  CHECK(std::abs(kinetic_energy(sim) + elastic_energy(sim) - e0) / e0 < 5e-4);
}
