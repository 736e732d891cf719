// The rotating drum with a small bed: no bead escapes, the bed's centre of mass is carried in the
// direction of rotation, and the free surface's dynamic angle of repose lies in a plausible band.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/bed_observables.h"
#include "core/simulation.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
Vec3 centre_of_mass(const BeadState& p) {
  Vec3 c = Vec3::Zero();
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) c += p.mass[i] * p.position[i], m += p.mass[i];
  return c / m;
}

// Slope angle (degrees) of the bed's free surface: the highest bead per 6 mm column, fitted by
// least squares over the middle half of the bed's width.
double surface_angle_deg(const BeadState& p) {
  std::map<int, double> top;
  double xmin = 1e9, xmax = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int col = static_cast<int>(std::floor(p.position[i].x() / 0.006));
    auto it = top.find(col);
    if (it == top.end() || p.position[i].y() > it->second) top[col] = p.position[i].y();
    xmin = std::min(xmin, p.position[i].x()), xmax = std::max(xmax, p.position[i].x());
  }
  const double lo = xmin + 0.25 * (xmax - xmin), hi = xmax - 0.25 * (xmax - xmin);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (auto [col, y] : top) {
    const double x = (col + 0.5) * 0.006;
    if (x < lo || x > hi) continue;
    sx += x, sy += y, sxx += x * x, sxy += x * y, n += 1;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return std::atan(slope) * 180 / M_PI;
}
} // namespace

TEST_CASE("rotating drum, small bed: no escape, bed carried along, plausible angle of repose", "[verification][drum]") {
  TestCaseSpec spec;
  spec.drum_diameter_m = 0.12;
  spec.depth_m = 0.012;
  spec.baffles = 4;
  spec.baffle_height_m = 0.008;
  spec.count = 700;
  spec.gravity = 9.81;
  spec.speed_rpm = 6;
  spec.static_friction = 0.3;
  spec.wall_static_friction = 0.3;
  spec.rolling_friction = 0.01;
  spec.wall_rolling_friction = 0.01;
  const Case c = test_case(spec);
  Simulation sim(resolve_run(c), 2);
  sim.insert_beads();
  for (int s = 0; s < 12000; ++s) sim.step(); // settle
  REQUIRE(escaped_bead(sim) < 0);
  const Vec3 before = centre_of_mass(sim.beads());
  const double settled_angle = surface_angle_deg(sim.beads());
  sim.set_drum_speed(c.drum.speed_rad_s);
  const double steps_per_second = 1.0 / sim.time_step();
  double angles = 0;
  int samples = 0;
  for (int s = 1; s <= static_cast<int>(2.5 * steps_per_second); ++s) {
    sim.step();
    if (s % 500 == 0)
      REQUIRE(escaped_bead(sim) < 0);
    if (s > static_cast<int>(1.5 * steps_per_second) && s % 400 == 0)
      angles += surface_angle_deg(sim.beads()), ++samples;
  }
  const Vec3 after = centre_of_mass(sim.beads());
  const double dynamic_angle = angles / samples;
  INFO("settled surface " << settled_angle << " deg, dynamic angle of repose " << dynamic_angle << " deg, centre of mass x "
                          << before.x() << " -> " << after.x() << " m");
  CHECK(std::abs(settled_angle) < 12);
  // Counter-clockwise rotation (+z) carries the bottom of the bed towards +x, raising that side.
  CHECK(after.x() - before.x() > 0.002);
  CHECK(dynamic_angle > 15);
  CHECK(dynamic_angle < 45);
}
