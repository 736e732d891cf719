// Values derived from a case once (case/derived.h).
#include "case/derived.h"

#include <algorithm>
#include <limits>

namespace tumble {

// About 320 bytes of per-bead state (the wall exposure included), 24 per wall slot (its spring),
// ~30 neighbour entries of 28 bytes at most, log and checkpoint buffers: a bound, not a measurement.
double estimated_bytes_per_bead(const Case& c) {
  // each heat variant: four doubles a bead, with its ghosts, windows and frame buffers
  return 320.0 + 24.0 * (3 + c.drum.baffle_count) + 30 * 28.0 + 200.0 + 96.0 * static_cast<double>(c.heat.variants.size());
}

DerivedCase derive(const Case& c) {
  constexpr double pi = 3.14159265358979323846;
  DerivedCase d{};
  d.time_step_s = std::numeric_limits<double>::max();
  for (const auto& p : c.populations) {
    const Material& m = c.material_of(p);
    const double tr = rayleigh_time_s(p.diameter_m / 2, m.density_kg_m3, m.shear_modulus_pa, m.poisson_ratio);
    d.rayleigh_time_s.push_back(tr);
    d.time_step_s = std::min(d.time_step_s, c.time.rayleigh_fraction * tr);
    d.solid_volume_m3 += static_cast<double>(p.count) * pi / 6 * std::pow(p.diameter_m, 3);
    d.bead_count += p.count;
  }
  const double r = c.drum.inner_radius_m;
  d.drum_volume_m3 = (pi * r * r - c.drum.baffle_count * c.drum.baffle_height_m * c.drum.baffle_thickness_m) *
                     c.drum.depth_m;
  d.fill_fraction = d.solid_volume_m3 / c.drum.bulk_packing_fraction / d.drum_volume_m3;
  d.steps_per_revolution = c.drum.speed_rad_s > 0 ? 60.0 / rpm_of_rad_s(c.drum.speed_rad_s) / d.time_step_s : 0.0;
  d.drum_speed_rad_s = c.drum.speed_rad_s;
  return d;
}

} // namespace tumble
