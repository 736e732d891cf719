#pragma once
// Bead-bead contacts in batches (arrays per field), evaluated in one loop that the compiler turns
// into vector instructions, four contacts at a time with AVX2. The contact loop (core/
// simulation.cpp) gathers its rows' touching pairs into a batch, evaluates it, and adds the
// results up. Each lane runs the very pieces of one contact (contact_evaluator.h: the geometry,
// bead_bead_contact, contact_heat_flow) on Lane3, a plain 3-vector of doubles that the vectoriser
// can widen (Eigen's Vec3 it cannot: Eigen writes its own SSE code for parts of it). One contact is
// latency-bound (a chain of four roots and three divisions); a batch is throughput-bound.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "common/vec3.h"
#include "contact/contact_evaluator.h"

namespace tumble {

// A 3-vector with the part of Eigen's interface the contact pieces use.
struct Lane3 {
  double x, y, z;
  static Lane3 Zero() { return {0.0, 0.0, 0.0}; }
  static Lane3 UnitZ() { return {0.0, 0.0, 1.0}; }
  double dot(const Lane3& o) const { return x * o.x + y * o.y + z * o.z; }
  double squaredNorm() const { return dot(*this); }
  Lane3 cross(const Lane3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  Lane3& operator+=(const Lane3& o) { return x += o.x, y += o.y, z += o.z, *this; }
  Lane3& operator-=(const Lane3& o) { return x -= o.x, y -= o.y, z -= o.z, *this; }
  Lane3& operator*=(double s) { return x *= s, y *= s, z *= s, *this; }
};
inline Lane3 operator+(const Lane3& a, const Lane3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Lane3 operator-(const Lane3& a, const Lane3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Lane3 operator-(const Lane3& a) { return {-a.x, -a.y, -a.z}; }
inline Lane3 operator*(double s, const Lane3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Lane3 operator*(const Lane3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }

inline constexpr int batch_capacity = 64;

// Each lane's contact law (ContactLaw, less the case-wide Coulomb choice), as arrays per field:
// stored from the pair's tables, read back per lane inside the vector loop (fields gather; a
// ContactLaw with its bool does not).
struct LaneLaws {
  double hertz[batch_capacity], tangential_stiffness[batch_capacity], normal_damping[batch_capacity];
  double tangential_damping[batch_capacity], static_friction[batch_capacity], rolling_friction[batch_capacity];
  void store(int l, const ContactLaw& law) {
    hertz[l] = law.hertz, tangential_stiffness[l] = law.tangential_stiffness;
    normal_damping[l] = law.normal_damping, tangential_damping[l] = law.tangential_damping;
    static_friction[l] = law.static_friction, rolling_friction[l] = law.rolling_friction;
  }
  ContactLaw at(int l, bool cap_whole_tangential_force) const {
    ContactLaw law;
    law.hertz = hertz[l], law.tangential_stiffness = tangential_stiffness[l];
    law.normal_damping = normal_damping[l], law.tangential_damping = tangential_damping[l];
    law.static_friction = static_friction[l], law.rolling_friction = rolling_friction[l];
    law.cap_whole_tangential_force = cap_whole_tangential_force;
    return law;
  }
};

// Runs heat_lanes(m) with m a form of K the loop can carry without a branch: the liggghts law's
// overlap circle, or coefficient * sqrt(delta) (paper, edem).
template <class HeatLanes> void for_conductance_form(ConductanceModel model, HeatLanes&& heat_lanes) {
  if (model == ConductanceModel::liggghts) heat_lanes(ConductanceModel::liggghts);
  else heat_lanes(model);
}

// Up to `capacity` touching pairs: what each lane reads, and what it gives back.
struct BeadBeadBatch {
  static constexpr int capacity = batch_capacity;
  int size = 0;
  // The pair: beads i < j, its neighbour-list entry (its ξ's place), its species pair
  // (a * species + b: its place in a heat model's tables).
  std::uint32_t i[capacity], j[capacity], species_pair[capacity];
  std::size_t entry[capacity];
  LaneLaws laws; // the species pair's
  // In: d = x_i - x_j with |d|^2, the reach R_i + R_j, the radii, v_i - v_j, both spins, the
  // tangential overlap ξ (updated in place).
  double dx[capacity], dy[capacity], dz[capacity], dist2[capacity], reach[capacity];
  double radius_i[capacity], radius_j[capacity];
  double dvx[capacity], dvy[capacity], dvz[capacity];
  double wix[capacity], wiy[capacity], wiz[capacity], wjx[capacity], wjy[capacity], wjz[capacity];
  double hx[capacity], hy[capacity], hz[capacity];
  // Out: the force on i, both torques, both rolling magnitudes, the overlap (which the heat
  // flows of each heat model then read: pair_heat_flows).
  double fx[capacity], fy[capacity], fz[capacity];
  double tix[capacity], tiy[capacity], tiz[capacity], tjx[capacity], tjy[capacity], tjz[capacity];
  double roll_i[capacity], roll_j[capacity], overlap[capacity];

  bool full() const { return size == capacity; }
  // Writes a listed pair's geometry into the next lane and keeps it there only if it touches
  // (|d|^2 < reach^2): no branch, as about a third of the listed pairs do not touch, in no order
  // a predictor could learn. complete() then fills in the rest of each kept lane. Not when full().
  void propose(std::uint32_t bead_i, std::uint32_t bead_j, std::size_t list_entry, const Vec3& d, double d2, double r_ij,
               bool touching) {
    const int l = size;
    i[l] = bead_i, j[l] = bead_j, entry[l] = list_entry;
    dx[l] = d.x(), dy[l] = d.y(), dz[l] = d.z(), dist2[l] = d2, reach[l] = r_ij;
    size += touching;
  }
  void complete(int l, std::size_t pair, const ContactLaw& law, double r_i, double r_j, const Vec3& v_i, const Vec3& v_j,
                const Vec3& w_i, const Vec3& w_j, const Vec3& xi) {
    species_pair[l] = static_cast<std::uint32_t>(pair);
    laws.store(l, law);
    radius_i[l] = r_i, radius_j[l] = r_j;
    dvx[l] = v_i.x() - v_j.x(), dvy[l] = v_i.y() - v_j.y(), dvz[l] = v_i.z() - v_j.z();
    wix[l] = w_i.x(), wiy[l] = w_i.y(), wiz[l] = w_i.z(), wjx[l] = w_j.x(), wjy[l] = w_j.y(), wjz[l] = w_j.z();
    hx[l] = xi.x(), hy[l] = xi.y(), hz[l] = xi.z();
  }
  Vec3 force(int l) const { return {fx[l], fy[l], fz[l]}; }
  Vec3 torque_i(int l) const { return {tix[l], tiy[l], tiz[l]}; }
  Vec3 torque_j(int l) const { return {tjx[l], tjy[l], tjz[l]}; }
  Vec3 tangential_overlap(int l) const { return {hx[l], hy[l], hz[l]}; }
};

// Every contact of the batch, lane by lane: the geometry of a touching pair and bead_bead_contact
// (design.md, paper eqs. 2-3) with the species pair's law. j's velocity enters as v_i - v_j;
// cap_whole_tangential_force is the case's Coulomb choice, the same for every pair.
inline void evaluate_bead_bead(BeadBeadBatch& b, bool cap_whole_tangential_force, double dt, bool clip) {
  const int n = b.size;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const ContactLaw law = b.laws.at(l, cap_whole_tangential_force);
    const ContactGeometryOf<Lane3> g = touching_geometry(Lane3{b.dx[l], b.dy[l], b.dz[l]}, b.dist2[l], b.reach[l]);
    const BeadMotionOf<Lane3> bi{{b.dvx[l], b.dvy[l], b.dvz[l]}, {b.wix[l], b.wiy[l], b.wiz[l]}, b.radius_i[l]};
    const BeadMotionOf<Lane3> bj{Lane3::Zero(), {b.wjx[l], b.wjy[l], b.wjz[l]}, b.radius_j[l]};
    Lane3 xi{b.hx[l], b.hy[l], b.hz[l]};
    const ContactResultOf<Lane3> c = bead_bead_contact(law, g, bi, bj, xi, dt, clip);
    b.overlap[l] = g.overlap;
    b.hx[l] = xi.x, b.hy[l] = xi.y, b.hz[l] = xi.z;
    b.fx[l] = c.force.x, b.fy[l] = c.force.y, b.fz[l] = c.force.z;
    b.tix[l] = c.torque_i.x, b.tiy[l] = c.torque_i.y, b.tiz[l] = c.torque_i.z;
    b.tjx[l] = c.torque_j.x, b.tjy[l] = c.torque_j.y, b.tjz[l] = c.torque_j.z;
    b.roll_i[l] = c.roll_i, b.roll_j[l] = c.roll_j;
  }
}

// The batch's contact conductances under one conductance law with the species pairs'
// coefficients (physics/conductance.h, contact_conductance), lane by lane: K[l]. One loop for each
// form of K, so that neither carries the other's branch. Heat models whose bead-bead law and
// coefficients are the same share one K per contact (HeatChannel::pair_conductance_of).
// With each lane's place in the coefficient table given (a heat model whose classes are not the
// species: physics/heat_model.h, dealt thermal materials); the same arithmetic. `sqrt_overlap`:
// each lane's √δ when the caller has it (the K of several heat models of one batch: one root a
// contact, the same correctly rounded value).
inline void pair_conductances_at(const BeadBeadBatch& b, ConductanceModel model,
                                 const double* coefficient, const std::uint32_t* place, double* k,
                                 const double* sqrt_overlap = nullptr) {
  const int n = b.size;
  for_conductance_form(model, [&](ConductanceModel m) {
    if (sqrt_overlap) {
#pragma omp simd
      for (int l = 0; l < n; ++l)
        k[l] = contact_conductance(m, coefficient[place[l]], sqrt_overlap[l], b.radius_i[l],
                                   b.radius_j[l], b.overlap[l]);
      return;
    }
#pragma omp simd
    for (int l = 0; l < n; ++l)
      k[l] = contact_conductance(m, coefficient[place[l]], std::sqrt(b.overlap[l]), b.radius_i[l], b.radius_j[l], b.overlap[l]);
  });
}
inline void pair_conductances(const BeadBeadBatch& b, ConductanceModel model,
                              const double* coefficient, double* k,
                              const double* sqrt_overlap = nullptr) {
  pair_conductances_at(b, model, coefficient, b.species_pair, k, sqrt_overlap);
}

// The batch's heat flows in one heat model, lane by lane: paper eq. 4 into i, q[l] = K[l] (T_j - T_i),
// with the lanes' conductances (pair_conductances) and the beads' temperatures in that model: the
// same arithmetic as contact_heat_flow, bit for bit. Every heat model (the run's own and each heat
// variant) goes through this same loop.
inline void pair_heat_flows(const BeadBeadBatch& b, const double* k, const double* temperature, double* q) {
  const int n = b.size;
#pragma omp simd
  for (int l = 0; l < n; ++l) q[l] = k[l] * (temperature[b.j[l]] - temperature[b.i[l]]);
}

// Up to `capacity` bead-wall contacts: what each lane reads, and what it gives back.
struct BeadWallBatch {
  static constexpr int capacity = batch_capacity;
  int size = 0;
  // The contact: the bead, its wall part (WallPart), its species-wall pair (species *
  // wall_part_count + part: its place in a heat model's tables) and the slot's ξ (updated through it).
  std::uint32_t bead[capacity];
  std::int32_t part[capacity];
  std::uint32_t species_wall[capacity];
  Vec3* overlap_slot[capacity];
  // In: the bead-wall law; the overlap, normal and contact point; the bead's velocity, spin and
  // radius; ξ.
  LaneLaws laws;
  double overlap[capacity], nx[capacity], ny[capacity], nz[capacity], px[capacity], py[capacity], pz[capacity];
  double vx[capacity], vy[capacity], vz[capacity], wx[capacity], wy[capacity], wz[capacity];
  double radius[capacity];
  double hx[capacity], hy[capacity], hz[capacity];
  // Out: the force and torque on the bead, its rolling magnitude.
  double fx[capacity], fy[capacity], fz[capacity], tx[capacity], ty[capacity], tz[capacity];
  double roll[capacity];

  bool full() const { return size == capacity; }
  void add(std::uint32_t i, int species, WallPart wall_part, Vec3* slot, const ContactLaw& law, const WallContact& wc,
           const Vec3& v, const Vec3& w, double r) {
    const int l = size++;
    bead[l] = i, part[l] = static_cast<std::int32_t>(wall_part), overlap_slot[l] = slot;
    species_wall[l] = static_cast<std::uint32_t>(species) * static_cast<std::uint32_t>(wall_part_count) + static_cast<std::uint32_t>(wall_part);
    laws.store(l, law);
    overlap[l] = wc.overlap, nx[l] = wc.normal.x(), ny[l] = wc.normal.y(), nz[l] = wc.normal.z();
    px[l] = wc.point.x(), py[l] = wc.point.y(), pz[l] = wc.point.z();
    vx[l] = v.x(), vy[l] = v.y(), vz[l] = v.z(), wx[l] = w.x(), wy[l] = w.y(), wz[l] = w.z();
    radius[l] = r;
    hx[l] = slot->x(), hy[l] = slot->y(), hz[l] = slot->z();
  }
  Vec3 force(int l) const { return {fx[l], fy[l], fz[l]}; }
  Vec3 torque(int l) const { return {tx[l], ty[l], tz[l]}; }
  Vec3 tangential_overlap(int l) const { return {hx[l], hy[l], hz[l]}; }
};

// Every contact of the batch, lane by lane: bead_wall_contact (design.md) with the species-wall
// law and the drum's speed.
inline void evaluate_bead_wall(BeadWallBatch& b, bool cap_whole_tangential_force, double drum_speed, double dt, bool clip) {
  const int n = b.size;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const ContactLaw law = b.laws.at(l, cap_whole_tangential_force);
    const BeadMotionOf<Lane3> bead{{b.vx[l], b.vy[l], b.vz[l]}, {b.wx[l], b.wy[l], b.wz[l]}, b.radius[l]};
    Lane3 xi{b.hx[l], b.hy[l], b.hz[l]};
    const ContactResultOf<Lane3> c = bead_wall_contact(law, b.overlap[l], Lane3{b.nx[l], b.ny[l], b.nz[l]},
                                                       Lane3{b.px[l], b.py[l], b.pz[l]}, bead, drum_speed, xi, dt, clip);
    b.hx[l] = xi.x, b.hy[l] = xi.y, b.hz[l] = xi.z;
    b.fx[l] = c.force.x, b.fy[l] = c.force.y, b.fz[l] = c.force.z;
    b.tx[l] = c.torque_i.x, b.ty[l] = c.torque_i.y, b.tz[l] = c.torque_i.z;
    b.roll[l] = c.roll_i;
  }
}

// The batch's heat flows under one heat model: for a wall part at a fixed temperature,
// contact_heat_flow with R_j infinite (paper eq. 4) with the species-wall coefficient, the bead's
// temperature in that model and the part's; an adiabatic part gives none.
// `place`: each lane's place in the coefficient table (b.species_wall, or a class's:
// pair_conductances_at); `stride`: the temperatures' bead stride (a heat channel's values among all
// the channels': Channels).
inline void wall_heat_flows(const BeadWallBatch& b, ConductanceModel model,
                            const double* coefficient, const bool* fixed,
                            const double* wall_temperature, const double* temperature, double* q,
                            const std::uint32_t* place = nullptr, std::size_t stride = 1) {
  const int n = b.size;
  const std::uint32_t* const at = place ? place : b.species_wall;
  for_conductance_form(model, [&](ConductanceModel m) {
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      const auto part = static_cast<std::size_t>(b.part[l]);
      const double flow =
          contact_heat_flow(m, coefficient[at[l]], b.overlap[l], b.radius[l], HUGE_VAL,
                            temperature[b.bead[l] * stride], wall_temperature[part]);
      q[l] = fixed[part] ? flow : 0.0;
    }
  });
}

} // namespace tumble
