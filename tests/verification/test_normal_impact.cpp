// Normal impact of two spheres and of a sphere on a plane: contact duration against Hertz theory
// (undamped: t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5)) and rebound restitution against the case's e.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact/contact_law.h"
#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
struct Impact {
  double duration_s;
  double restitution;
};

// Runs one head-on impact at relative speed v; `wall` hits the rear plate z = 0 instead of a bead.
Impact impact(const Case& c, double v, bool wall) {
  Simulation sim(resolve_run(c), 1);
  const double r = c.populations[0].diameter_m / 2, gap = 1e-5, zc = c.drum.depth_m / 2;
  if (wall) {
    sim.place_beads({0}, {Vec3(0, 0, r + gap)});
    sim.beads().velocity[0] = Vec3(0, 0, -v);
  } else {
    sim.place_beads({0, 0}, {Vec3(-r - gap, 0, zc), Vec3(r + gap, 0, zc)});
    sim.beads().velocity[0] = Vec3(v / 2, 0, 0);
    sim.beads().velocity[1] = Vec3(-v / 2, 0, 0);
  }
  sim.refresh();
  std::int64_t in_contact = 0;
  bool touched = false;
  for (int s = 0; s < 2000000; ++s) {
    sim.step();
    if (sim.contact_count() > 0) touched = true, ++in_contact;
    else if (touched) break;
  }
  REQUIRE(touched);
  const auto& p = sim.beads();
  const double after = wall ? p.velocity[0].z() : p.velocity[1].x() - p.velocity[0].x();
  return {static_cast<double>(in_contact) * sim.time_step(), after / v};
}

double hertz_duration(const Case& c, double v, bool wall) {
  const Material& m = c.materials[c.populations[0].material];
  const Material& steel = c.materials[c.drum.walls[static_cast<int>(WallPart::rear)].material];
  const double r = c.populations[0].diameter_m / 2;
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
  const double e_star = wall ? effective_modulus(m.youngs_modulus_pa, m.poisson_ratio, steel.youngs_modulus_pa, steel.poisson_ratio)
                             : effective_modulus(m.youngs_modulus_pa, m.poisson_ratio, m.youngs_modulus_pa, m.poisson_ratio);
  const double r_star = wall ? r : r / 2, m_star = wall ? mass : mass / 2;
  return 2.87 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
}
} // namespace

TEST_CASE("Hertz contact duration of two spheres and of a sphere on a plane, undamped", "[verification][contact]") {
  TestCaseSpec spec;
  spec.restitution = 1.0; // beta = 0
  spec.static_friction = spec.wall_static_friction = 0;
  spec.rayleigh_fraction = 0.01; // about 300 steps per contact: the count resolves 0.3 %
  const Case c = test_case(spec);
  for (double v : {0.1, 1.0}) {
    for (bool wall : {false, true}) {
      INFO("v = " << v << (wall ? " on the plane" : " sphere on sphere"));
      const Impact i = impact(c, v, wall);
      CHECK(i.duration_s == Approx(hertz_duration(c, v, wall)).epsilon(0.02));
      CHECK(i.restitution == Approx(1.0).epsilon(0.002)); // elastic: no energy lost
    }
  }
}

TEST_CASE("rebound restitution equals the case's e within 2 percent", "[verification][contact]") {
  for (double e : {0.3, 0.5, 0.8}) {
    TestCaseSpec spec;
    spec.restitution = e;
    spec.static_friction = spec.wall_static_friction = 0;
    spec.rayleigh_fraction = 0.01;
    const Case c = test_case(spec);
    for (bool wall : {false, true}) {
      INFO("e = " << e << (wall ? " on the plane" : " sphere on sphere"));
      CHECK(impact(c, 0.5, wall).restitution == Approx(e).epsilon(0.02));
    }
  }
}

TEST_CASE("clipping the attractive damped normal force raises the restitution", "[verification][contact]") {
  TestCaseSpec spec;
  spec.restitution = 0.3;
  spec.static_friction = spec.wall_static_friction = 0;
  spec.rayleigh_fraction = 0.01;
  spec.clip = true;
  // design.md: clipping at zero lifts e = 0.3 to about 0.40.
  const double e = impact(test_case(spec), 0.5, false).restitution;
  CHECK(e > 0.35);
  CHECK(e < 0.45);
}
