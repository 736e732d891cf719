#pragma once
// The pieces of the contact loop (HOOMD's evaluator pattern, style.md): contact geometry, the
// bead-bead and bead-wall contacts, contact heat. Pure functions of one contact, each with its
// equation; the loop in core/simulation.cpp only finds contacts and adds the results up.
#include <array>
#include <cmath>
#include <cstdint>

#include "common/vec3.h"
#include "contact/contact_law.h"
#include "physics/conductance.h"
#include "walls/drum_walls.h"

namespace tumble {

// The pieces are templates on the 3-vector type V: Vec3 for one contact (the walls, the tests),
// Lane3 for one lane of a batch (contact/contact_batch.h), the same formulas in both.

// A bead's motion as a contact sees it.
template <class V> struct BeadMotionOf {
  V velocity, angular_velocity;
  double radius;
};
using BeadMotion = BeadMotionOf<Vec3>;

// Two spheres apart by d = x_i - x_j touch when |d| < R_i + R_j:
//   delta = R_i + R_j - |d|,  n = d/|d| (from j into i).
template <class V> struct ContactGeometryOf {
  double overlap;
  V normal;
};
using ContactGeometry = ContactGeometryOf<Vec3>;
// The geometry of a pair known to touch (dist2 = |d|^2 < reach^2).
template <class V>
[[gnu::always_inline]] inline ContactGeometryOf<V> touching_geometry(const V& d, double dist2, double reach) {
  const double dist = std::sqrt(dist2);
  return {reach - dist, d * (1.0 / dist)};
}
[[gnu::always_inline]] inline bool pair_geometry(const Vec3& d, double reach, ContactGeometry& g) {
  const double dist2 = d.squaredNorm();
  if (dist2 >= reach * reach) return false;
  g = touching_geometry(d, dist2, reach);
  return true;
}

// One contact's effect on bead i (and the reaction on j for a pair).
template <class V> struct ContactResultOf {
  V force;              // on i; j gets -force
  V torque_i, torque_j; // tau = -l n x F_t with lever l = R - delta/2 (both along -n x F_t)
  double roll_i, roll_j; // rolling-torque magnitudes mu_r F_n R (design.md), summed per bead later
};
using ContactResult = ContactResultOf<Vec3>;

// design.md, bead-bead contact: the contact point's relative velocity
//   v_rel = v_i - v_j - (l_i omega_i + l_j omega_j) x n,   l = R - delta/2,
// then Hertz-Mindlin (contact_law.h) with the pair's tangential overlap ξ, updated in place.
template <class V>
[[gnu::always_inline]] inline ContactResultOf<V> bead_bead_contact(const ContactLaw& law, const ContactGeometryOf<V>& g,
                                                                   const BeadMotionOf<V>& i, const BeadMotionOf<V>& j,
                                                                   V& tangential_overlap, double dt, bool clip) {
  const double lever_i = i.radius - 0.5 * g.overlap, lever_j = j.radius - 0.5 * g.overlap;
  const V vrel = i.velocity - j.velocity - (lever_i * i.angular_velocity + lever_j * j.angular_velocity).cross(g.normal);
  const ContactForceOf<V> cf = hertz_mindlin(law, g.overlap, g.normal, vrel, tangential_overlap, dt, clip);
  const V n_x_ft = g.normal.cross(cf.force - cf.normal_force * g.normal);
  return {cf.force, -lever_i * n_x_ft, -lever_j * n_x_ft,
          rolling_torque_magnitude(law.rolling_friction, cf.normal_force, i.radius),
          rolling_torque_magnitude(law.rolling_friction, cf.normal_force, j.radius)};
}

// design.md, bead-wall contact: the same law with the wall's radius and mass infinite; the wall
// turns with the drum, so its velocity at the contact point c, omega_d z x c, enters v_rel:
//   v_rel = v_i - l omega_i x n - omega_d z x c.
// (The torque on the wall is not needed: torque_j and roll_j are zero.)
template <class V>
[[gnu::always_inline]] inline ContactResultOf<V> bead_wall_contact(const ContactLaw& law, double overlap, const V& normal,
                                                                   const V& point, const BeadMotionOf<V>& i, double drum_speed,
                                                                   V& tangential_overlap, double dt, bool clip) {
  const double lever = i.radius - 0.5 * overlap;
  const V wall_velocity = drum_speed * V::UnitZ().cross(point);
  const V vrel = i.velocity - lever * i.angular_velocity.cross(normal) - wall_velocity;
  const ContactForceOf<V> cf = hertz_mindlin(law, overlap, normal, vrel, tangential_overlap, dt, clip);
  const V torque = -lever * normal.cross(cf.force - cf.normal_force * normal);
  return {cf.force, torque, V::Zero(), rolling_torque_magnitude(law.rolling_friction, cf.normal_force, i.radius), 0.0};
}
[[gnu::always_inline]] inline ContactResult bead_wall_contact(const ContactLaw& law, const WallContact& wc, const BeadMotion& i,
                                                              double drum_speed, Vec3& tangential_overlap, double dt, bool clip) {
  return bead_wall_contact(law, wc.overlap, wc.normal, wc.point, i, drum_speed, tangential_overlap, dt, clip);
}

// Paper eq. 4: the heat flow into i through one contact, Q = K (T_j - T_i), K the case's
// conductance law (physics/conductance.h) from the pair's coefficient; R_j infinite for a wall.
[[gnu::always_inline]] inline double contact_heat_flow(ConductanceModel model, double coefficient, double overlap, double r_i,
                                                       double r_j, double t_i, double t_j) {
  return contact_conductance(model, coefficient, std::sqrt(overlap), r_i, r_j, overlap) * (t_j - t_i);
}

// A bead's wall exposure (docs/notation.md: t_w, n_w): for each wall part p it touches this step,
//   t_w,p += dt,
// and an episode of p begins at a step where it touches p after a step where it did not,
//   n_w,p += 1  when  p in touching  and  p not in touched_before.
// Parts are bits of `touching` (bit p: WallPart p).
inline void accumulate_wall_exposure(std::uint8_t touching, std::uint8_t touched_before, double dt,
                                     std::array<double, wall_part_count>& contact_time,
                                     std::array<std::uint32_t, wall_part_count>& episodes) {
  for (std::size_t part = 0; part < wall_part_count; ++part) {
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << part);
    if (!(touching & bit)) continue;
    contact_time[part] += dt;
    if (!(touched_before & bit)) ++episodes[part];
  }
}

} // namespace tumble
