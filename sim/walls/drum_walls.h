#pragma once
// The drum's walls as exact analytic shapes: the inner cylinder r = R_d about z, the rear plate
// z = 0, the front plate z = depth, and straight baffles (thin boxes on the cylinder, radial,
// spanning the depth) turning with the drum. A bead touching several walls gets every contact.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "physics/models.h"
#include "common/drum_geometry.h"
#include "common/vec3.h"

namespace tumble {

// Wall slots of one bead: each can hold one contact and its tangential overlap ξ.
inline constexpr int slot_cylinder = 0, slot_front = 1, slot_rear = 2, slot_first_baffle = 3;
inline constexpr int max_wall_slots = slot_first_baffle + max_baffles;
inline int wall_slot_count(const DrumGeometry& d) { return slot_first_baffle + d.baffle_count; }
inline WallPart wall_part_of_slot(int slot) {
  switch (slot) {
  case slot_cylinder: return WallPart::cylinder;
  case slot_front: return WallPart::front;
  case slot_rear: return WallPart::rear;
  default: return WallPart::baffles;
  }
}

struct WallContact {
  int slot;
  double overlap;   // delta > 0
  Vec3 normal;      // from the wall into the bead
  Vec3 point;       // contact point (middle of the overlap)
};

// Closest point of baffle k's box to a bead centre, in the baffle's frame: radial coordinate a
// along u = (cos phi, sin phi, 0), tangential b along w = (-sin phi, cos phi, 0); the box spans
// a in [R_d - h, R_d + h] (its outer part lies beyond the cylinder), b in [-t/2, t/2], all z.
// Returns the overlap (<= 0: no contact) and fills the normal.
inline double baffle_overlap(const DrumGeometry& d, double c, double s, const Vec3& p, double bead_radius,
                             Vec3& normal) {
  const double a = p.x() * c + p.y() * s;
  const double b = -p.x() * s + p.y() * c;
  const double a0 = d.inner_radius_m - d.baffle_height_m, a1 = d.inner_radius_m + d.baffle_height_m;
  const double half = d.baffle_thickness_m / 2;
  const double qa = std::clamp(a, a0, a1), qb = std::clamp(b, -half, half);
  double da = a - qa, db = b - qb;
  double dist = std::sqrt(da * da + db * db);
  double overlap;
  if (dist > 0) {
    overlap = bead_radius - dist;
    da /= dist, db /= dist;
  } else { // centre inside the box: push out through the nearest face
    const double to_inner = a - a0, to_side = half - std::abs(b);
    if (to_inner < to_side) {
      da = -1, db = 0, overlap = bead_radius + to_inner;
    } else {
      da = 0, db = b >= 0 ? 1 : -1, overlap = bead_radius + to_side;
    }
  }
  normal = Vec3(da * c - db * s, da * s + db * c, 0);
  return overlap;
}

// Whether a bead centre at p can touch baffle k at all: the box is t/2 thick about its plane and
// starts at a = R_d - h, so a bead with |b| >= t/2 + R or a <= R_d - h - R does not reach it. A
// cheap, exact test that spares the others' roots: a bead near the rim is beside one baffle at most.
inline bool may_touch_baffle(const DrumGeometry& d, double c, double s, const Vec3& p, double bead_radius) {
  const double a = p.x() * c + p.y() * s, b = -p.x() * s + p.y() * c;
  return std::abs(b) < d.baffle_thickness_m / 2 + bead_radius && a > d.inner_radius_m - d.baffle_height_m - bead_radius;
}

// The baffles' directions (cos phi_k, sin phi_k) at drum angle theta, computed once a step.
struct BaffleDirections {
  double cos_phi[max_baffles]{}, sin_phi[max_baffles]{};
  BaffleDirections(const DrumGeometry& d, double theta) {
    constexpr double two_pi = 6.28318530717958647692;
    for (int k = 0; k < d.baffle_count; ++k) {
      cos_phi[k] = std::cos(theta + two_pi * k / d.baffle_count);
      sin_phi[k] = std::sin(theta + two_pi * k / d.baffle_count);
    }
  }
};

// Every wall contact of a bead at p with radius R. Returns the count written to `out` (at most
// wall_slot_count).
inline int find_wall_contacts(const DrumGeometry& d, const BaffleDirections& baffles, const Vec3& p,
                              double bead_radius, WallContact* out) {
  int n = 0;
  auto add = [&](int slot, double overlap, const Vec3& normal) {
    out[n++] = {slot, overlap, normal, p - (bead_radius - overlap / 2) * normal};
  };
  // Most beads are far from the rim: no root for them. Within (R_d - h - R) of the axis a bead
  // reaches neither the cylinder nor a baffle.
  const double r2 = p.x() * p.x() + p.y() * p.y();
  const double inner = d.inner_radius_m - bead_radius - (d.baffle_count > 0 ? d.baffle_height_m : 0.0);
  if (inner > 0 && r2 < inner * inner) {
    if (const double delta = bead_radius - p.z(); delta > 0) add(slot_rear, delta, Vec3(0, 0, 1));
    if (const double delta = p.z() + bead_radius - d.depth_m; delta > 0) add(slot_front, delta, Vec3(0, 0, -1));
    return n;
  }
  const double r = std::sqrt(r2);
  if (const double delta = r + bead_radius - d.inner_radius_m; delta > 0 && r > 0)
    add(slot_cylinder, delta, Vec3(-p.x() / r, -p.y() / r, 0));
  if (const double delta = bead_radius - p.z(); delta > 0) add(slot_rear, delta, Vec3(0, 0, 1));
  if (const double delta = p.z() + bead_radius - d.depth_m; delta > 0) add(slot_front, delta, Vec3(0, 0, -1));
  if (d.baffle_count > 0 && r > d.inner_radius_m - d.baffle_height_m - bead_radius) {
    for (int k = 0; k < d.baffle_count; ++k) {
      if (!may_touch_baffle(d, baffles.cos_phi[k], baffles.sin_phi[k], p, bead_radius)) continue;
      Vec3 normal;
      if (const double delta = baffle_overlap(d, baffles.cos_phi[k], baffles.sin_phi[k], p, bead_radius, normal);
          delta > 0)
        add(slot_first_baffle + k, delta, normal);
    }
  }
  return n;
}

// Whether a bead centre lies inside the drum's free volume (with a tolerance of `slack`).
inline bool inside_drum(const DrumGeometry& d, const Vec3& p, double slack) {
  const double r2 = p.x() * p.x() + p.y() * p.y();
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
         r2 <= (d.inner_radius_m + slack) * (d.inner_radius_m + slack) && p.z() >= -slack && p.z() <= d.depth_m + slack;
}

} // namespace tumble
