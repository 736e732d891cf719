#pragma once
// The drum, one description for the case, the walls, the log, the analysis and the renderer
// (design.md, Drum): the inner cylinder of radius R_d about z, from the rear plate z = 0 to the
// front plate z = depth, turning at omega_d, with straight baffles on the cylinder. The case
// loader resolves it once (R_d from the case's inner diameter, omega_d from its rpm); the case's
// Drum adds the packing and the walls' materials to it; the log stores it as it is.

namespace tumble {

// The most baffles a drum may have (the case loader's and the log reader's limit; wall slots and
// baffle tables are sized from it).
inline constexpr int max_baffles = 64;

struct DrumGeometry {
  double inner_radius_m = 0; // R_d
  double depth_m = 0;
  double speed_rad_s = 0;    // omega_d, counter-clockwise about +z
  int baffle_count = 0;
  double baffle_height_m = 0;
  double baffle_thickness_m = 0;
};

// omega_d = 2 pi n / 60 for n in rpm, and back.
inline double rad_s_of_rpm(double rpm) { return rpm * 2 * 3.14159265358979323846 / 60; }
inline double rpm_of_rad_s(double omega) { return omega * 60 / (2 * 3.14159265358979323846); }

} // namespace tumble
