// A bead pressed against a baffle's edge and a bead in the corner between a baffle and the
// cylinder get the right normals and forces (closest point on the box; one contact per wall).
#include <catch2/catch.hpp>

#include <cmath>

#include "core/bed_observables.h"
#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("a bead at a baffle's inner edge gets the normal from the edge to its centre", "[verification][walls]") {
  TestCaseSpec spec;
  spec.baffles = 4;
  spec.count = 1;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const DrumGeometry& d = sim.parameters().drum;
  const double r = 0.0015, overlap = 1e-5;
  // Baffle 0 lies along +x; its inner edge (a = R - h) has corners at b = +-t/2. Put the bead
  // beyond the corner (a < R - h, b > t/2) on the 45-degree diagonal.
  const double a0 = d.inner_radius_m - d.baffle_height_m, half = d.baffle_thickness_m / 2;
  const double s = (r - overlap) / std::sqrt(2.0);
  const Vec3 centre(a0 - s, half + s, 0.02);
  WallContact contacts[8];
  const int n = find_wall_contacts(d, BaffleDirections(d, 0.0), centre, r, contacts);
  REQUIRE(n == 1);
  CHECK(contacts[0].slot == slot_first_baffle);
  CHECK(contacts[0].overlap == Approx(overlap).epsilon(1e-6));
  CHECK(contacts[0].normal.x() == Approx(-1 / std::sqrt(2.0)).epsilon(1e-9));
  CHECK(contacts[0].normal.y() == Approx(1 / std::sqrt(2.0)).epsilon(1e-9));
  CHECK(contacts[0].normal.z() == Approx(0).margin(1e-12));

  // The same through the simulator, the drum turned by 90 degrees: baffle 0 now lies along +y.
  sim.place_beads({0}, {Vec3(-(half + s), a0 - s, 0.02)});
  sim.set_drum_speed(0);
  const double theta = M_PI / 2;
  sim.restore(restarted(sim.counters(), 0, 0, theta));
  sim.refresh();
  const Vec3 expected_normal = Vec3(-1, -1, 0).normalized();
  const double hertz = sim.parameters().tables.wall(0, WallPart::baffles).hertz;
  const Vec3 f = sim.beads().force[0]; // gravity 0 in this case: the contact alone
  CHECK(f.norm() == Approx(hertz * std::pow(overlap, 1.5)).epsilon(1e-6));
  CHECK(f.normalized().dot(expected_normal) == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("a bead in the corner of baffle and cylinder gets both contacts", "[verification][walls]") {
  TestCaseSpec spec;
  spec.baffles = 4;
  spec.count = 1;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const DrumGeometry& d = sim.parameters().drum;
  const double r = 0.0015, overlap = 2e-5;
  // Against baffle 0's +b face (b = t/2 + r - overlap) and the cylinder (r_c = R - r + overlap).
  const double b = d.baffle_thickness_m / 2 + r - overlap;
  const double rc = d.inner_radius_m - r + overlap;
  const double a = std::sqrt(rc * rc - b * b);
  sim.place_beads({0}, {Vec3(a, b, 0.02)});
  sim.refresh();
  WallContact contacts[8];
  const int n = find_wall_contacts(d, BaffleDirections(d, 0.0), Vec3(a, b, 0.02), r, contacts);
  REQUIRE(n == 2);
  const WallContact& cyl = contacts[0].slot == slot_cylinder ? contacts[0] : contacts[1];
  const WallContact& baf = contacts[0].slot == slot_cylinder ? contacts[1] : contacts[0];
  CHECK(cyl.slot == slot_cylinder);
  CHECK(baf.slot == slot_first_baffle);
  CHECK(cyl.overlap == Approx(overlap).epsilon(1e-6));
  CHECK(baf.overlap == Approx(overlap).epsilon(1e-6));
  CHECK(cyl.normal.dot(Vec3(-a, -b, 0).normalized()) == Approx(1.0).epsilon(1e-12));
  CHECK(baf.normal.dot(Vec3(0, 1, 0)) == Approx(1.0).epsilon(1e-12));
  // The force is the sum of the two Hertz forces along their normals.
  const double f_cyl =
      sim.parameters().tables.wall(0, WallPart::cylinder).hertz * std::pow(overlap, 1.5);
  const double f_baf =
      sim.parameters().tables.wall(0, WallPart::baffles).hertz * std::pow(overlap, 1.5);
  const Vec3 expected = f_cyl * cyl.normal + f_baf * baf.normal;
  CHECK((sim.beads().force[0] - expected).norm() < 1e-9 * expected.norm());
  CHECK(sim.contact_count() == 2);
}

TEST_CASE("a bead centre inside a thin baffle is pushed out through the nearest face", "[verification][walls]") {
  DrumGeometry d{0.15, 0.042, 0.0, 4, 0.015, 0.002};
  WallContact contacts[8];
  const int n = find_wall_contacts(d, BaffleDirections(d, 0.0), Vec3(0.14, 0.0004, 0.02), 0.0015, contacts);
  REQUIRE(n == 1);
  CHECK(contacts[0].normal.y() == Approx(1.0));
  CHECK(contacts[0].overlap == Approx(0.0015 + 0.0006).epsilon(1e-9));
}

TEST_CASE("64 baffles: the last baffle's contact keeps its spring in the last slot and forgets it after",
          "[verification][walls]") {
  TestCaseSpec spec;
  spec.baffles = max_baffles;
  spec.baffle_height_m = 0.01;
  spec.baffle_thickness_m = 0.001;
  spec.count = 1;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 1);
  const DrumGeometry& d = sim.parameters().drum;
  REQUIRE(wall_slot_count(d) == slot_first_baffle + max_baffles);
  // A bead sliding along baffle 63's side, pressed into it.
  const int k = max_baffles - 1;
  const double phi = 2 * M_PI * k / max_baffles, r = 0.0015, overlap = 1e-5;
  const Vec3 u(std::cos(phi), std::sin(phi), 0), w(-std::sin(phi), std::cos(phi), 0);
  const Vec3 x = (d.inner_radius_m - d.baffle_height_m / 2) * u + (d.baffle_thickness_m / 2 + r - overlap) * w + Vec3(0, 0, 0.02);
  sim.place_beads({0}, {x});
  sim.beads().velocity[0] = 0.01 * u; // along the baffle: a tangential spring builds up
  sim.refresh();
  for (int s = 0; s < 5; ++s) sim.step();
  const std::size_t last = static_cast<std::size_t>(slot_first_baffle + k);
  CHECK(sim.beads().wall_tangential_overlap.values[last].norm() > 0);
  for (std::size_t s = 0; s < last; ++s)
    CHECK(sim.beads().wall_tangential_overlap.values[s].norm() == 0);
  // Moved away from every wall, the bead forgets the spring.
  sim.beads().position[0] = Vec3(0, 0, 0.02);
  sim.beads().velocity[0] = Vec3::Zero();
  sim.step();
  CHECK(sim.beads().wall_tangential_overlap.values[last].norm() == 0);
}

TEST_CASE("the cylinder and both plates: slot, overlap, normal into the bead and the contact point, each alone and together",
          "[verification][walls]") {
  const DrumGeometry d{0.15, 0.042, 0.0, 0, 0.0, 0.0}; // no baffles: only the cylinder and the plates
  const BaffleDirections none(d, 0.0);
  const double r = 0.0015, overlap = 2e-5;
  WallContact w[max_wall_slots];
  // Far from every wall: nothing.
  CHECK(find_wall_contacts(d, none, Vec3(0.05, 0.0, 0.02), r, w) == 0);
  // Against the cylinder at 30 degrees: delta = |x_xy| + R - R_d, n = -x_xy/|x_xy|, point at R - delta/2 along -n.
  const double phi = M_PI / 6, rc = d.inner_radius_m - r + overlap;
  const Vec3 at_wall(rc * std::cos(phi), rc * std::sin(phi), 0.02);
  REQUIRE(find_wall_contacts(d, none, at_wall, r, w) == 1);
  CHECK(w[0].slot == slot_cylinder);
  CHECK(w[0].overlap == Approx(overlap).epsilon(1e-9));
  CHECK((w[0].normal - Vec3(-std::cos(phi), -std::sin(phi), 0)).norm() < 1e-12);
  CHECK((w[0].point - (at_wall - (r - overlap / 2) * w[0].normal)).norm() < 1e-15);
  // The middle of the overlap: between the wall (R_d) and the bead surface past it (R_d + delta).
  CHECK(std::hypot(w[0].point.x(), w[0].point.y()) == Approx(d.inner_radius_m + overlap / 2).epsilon(1e-12));
  // The rear plate z = 0 pushes along +z, the front plate z = depth along -z.
  REQUIRE(find_wall_contacts(d, none, Vec3(0.01, -0.02, r - overlap), r, w) == 1);
  CHECK(w[0].slot == slot_rear);
  CHECK(w[0].overlap == Approx(overlap).epsilon(1e-9));
  CHECK((w[0].normal - Vec3(0, 0, 1)).norm() == 0.0);
  REQUIRE(find_wall_contacts(d, none, Vec3(0.01, -0.02, d.depth_m - r + overlap), r, w) == 1);
  CHECK(w[0].slot == slot_front);
  CHECK((w[0].normal - Vec3(0, 0, -1)).norm() == 0.0);
  // In the corner of the cylinder and the rear plate: both, each in its own slot.
  REQUIRE(find_wall_contacts(d, none, Vec3(at_wall.x(), at_wall.y(), r - overlap), r, w) == 2);
  CHECK(((w[0].slot == slot_cylinder && w[1].slot == slot_rear) || (w[0].slot == slot_rear && w[1].slot == slot_cylinder)));
  CHECK(wall_part_of_slot(slot_cylinder) == WallPart::cylinder);
  CHECK(wall_part_of_slot(slot_rear) == WallPart::rear);
  CHECK(wall_part_of_slot(slot_front) == WallPart::front);
  CHECK(wall_part_of_slot(slot_first_baffle + 3) == WallPart::baffles);
  // Inside the drum's free volume, and not once past a wall.
  CHECK(inside_drum(d, at_wall, 0.0));
  CHECK_FALSE(inside_drum(d, Vec3(0.0, 0.0, -1e-6), 0.0));
  CHECK_FALSE(inside_drum(d, Vec3(0.1501, 0.0, 0.02), 0.0));
}
