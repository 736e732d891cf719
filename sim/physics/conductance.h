#pragma once
// Contact conductance laws (design.md, Heat; paper eqs. 3-5). Heat flows dQ_ij = K_ij (T_j - T_i).
#include <cmath>
#include <limits>

#include "physics/models.h"

namespace tumble {

inline double harmonic_mean(double a, double b) { // 2ab/(a+b); b infinite gives 2a
  return std::isinf(b) ? 2 * a : 2 * a * b / (a + b);
}

// Per species pair: K = coefficient * sqrt(delta) for the paper's and EDEM's laws.
//   paper eq. 3:  K = 2 lambda_ij sqrt(R_ij delta), lambda_ij, R_ij harmonic means (R_ij = 2R on a
//                 wall), i.e. the radius of the geometric overlap circle, twice the conductivity.
//   EDEM:         h = 4 k_i k_j/(k_i+k_j) (3 F_n R*/(4 E*))^(1/3); for the Hertz elastic force the
//                 cube root is the contact radius sqrt(R* delta) (Batchelor & O'Brien's 2 k a).
//   LIGGGHTS:     h = 4 k_i k_j/(k_i+k_j) sqrt(A_c), A_c = pi a^2 the area of the geometric
//                 overlap circle, a^2 = [distance-based exact formula] (see overlap_circle_area).
// The same from the contact's conductivity lambda_ij itself (a wall's: wall_contact_conductivity).
inline double law_coefficient(ConductanceModel model, double lambda, double r_i, double r_j) {
  switch (model) {
  case ConductanceModel::paper: return 2 * lambda * std::sqrt(harmonic_mean(r_i, r_j));
  case ConductanceModel::edem: {
    const double r_star = std::isinf(r_j) ? r_i : r_i * r_j / (r_i + r_j);
    return 2 * lambda * std::sqrt(r_star);
  }
  case ConductanceModel::liggghts: return 2 * lambda * std::sqrt(3.14159265358979323846);
  }
  return 0;
}
inline double conductance_coefficient(ConductanceModel model, double lambda_i, double lambda_j,
                                      double r_i, double r_j) {
  return law_coefficient(model, harmonic_mean(lambda_i, lambda_j), r_i, r_j);
}

// What a wall brings to a bead-wall contact's law (physics/models.h, heat.wall_conductivity and
// heat.wall_radius): the contact's conductivity lambda_ij, and the radius R_j put beside the
// bead's. lambda_ij = 2 lambda_b lambda_w / (lambda_b + lambda_w) (the paper's harmonic mean), the
// bead's own, or the wall's. The cylinder seen from inside is concave: its radius enters as -R_d,
// so that R_ij = 2 R R_d / (R_d - R) and R* = R R_d / (R_d - R), a little over the plane's 2 R and
// R (Johnson, Contact Mechanics, 1985, sec. 4.2: conforming surfaces).
inline double wall_contact_conductivity(WallConductivity mode, double lambda_bead, double lambda_wall) {
  switch (mode) {
  case WallConductivity::harmonic: return harmonic_mean(lambda_bead, lambda_wall);
  case WallConductivity::bead: return lambda_bead;
  case WallConductivity::wall: return lambda_wall;
  }
  return harmonic_mean(lambda_bead, lambda_wall);
}
inline double wall_radius_of(WallRadius mode, bool is_cylinder, double r_bead, double drum_radius) {
  switch (mode) {
  case WallRadius::plane: return std::numeric_limits<double>::infinity();
  case WallRadius::bead: return r_bead;
  case WallRadius::drum: return is_cylinder ? -drum_radius : std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

// Radius^2 of the circle where two spheres' surfaces intersect, a^2 = R_i^2 - x^2 with
// x = (d^2 + R_i^2 - R_j^2)/(2d), the distance from i's centre to the circle's plane; on a plane
// wall (R_j infinite) a^2 = 2 R_i delta - delta^2.
inline double overlap_circle_radius_squared(double r_i, double r_j, double overlap) {
  if (std::isinf(r_j)) return std::max(0.0, 2 * r_i * overlap - overlap * overlap);
  const double d = r_i + r_j - overlap;
  const double x = (d * d + r_i * r_i - r_j * r_j) / (2 * d);
  return std::max(0.0, r_i * r_i - x * x);
}

// Softened-modulus correction of conductance (design.md, Heat). Beds are simulated with a shear
// modulus far below the real one, and at a given contact force the Hertz contact radius
//   a = (3 F R* / (4 E*))^(1/3)                      (Johnson, Contact Mechanics, 1985, eq. 4.22)
// grows as E*^(-1/3). Every law here conducts in proportion to the contact radius (sqrt(R delta)
// is a), so scaling a to the real stiffness multiplies K by
//   c = a_real / a_sim = (E*_sim / E*_real)^(1/3).
// LIGGGHTS's area_correction (fix heat/gran/conduction) scales the overlap by (E*_sim/E*_real)^(2/3)
// for Hertz, which is the same c on a ~ sqrt(R delta). Morris et al. 2016 (AIChE J. 62, 4526) show
// that for brief collisions, whose overlap is set by the impact speed, other exponents apply; a
// drum's bed conducts mostly through enduring contacts, where this fixed-force form holds.
inline double softened_modulus_factor(double e_star_simulated, double e_star_real) {
  return std::cbrt(e_star_simulated / e_star_real);
}

// K for one contact, given the pair's coefficient.
inline double contact_conductance(ConductanceModel model, double coefficient, double sqrt_overlap,
                                  double r_i, double r_j, double overlap) {
  if (model == ConductanceModel::liggghts)
    return coefficient * std::sqrt(overlap_circle_radius_squared(r_i, r_j, overlap));
  return coefficient * sqrt_overlap;
}

} // namespace tumble
