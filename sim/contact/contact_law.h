#pragma once
// Hertz-Mindlin with EDEM's damping, the tangential spring with contact history and Coulomb cap,
// and constant-directional-torque rolling friction, as pure functions. design.md, Physics; the
// formulas are EDEM's (EDEM 2017 theory reference guide), as the paper used them.
// Bead-wall contacts call the same functions with the wall's radius and mass infinite.
#include <algorithm>
#include <cmath>

#include "common/vec3.h"

namespace tumble {

// design.md: effective quantities of a contact (for a wall, R_j = m_j = infinity).
//   1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
//   1/G* = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j
//   1/R* = 1/R_i + 1/R_j,  1/m* = 1/m_i + 1/m_j
inline double effective_modulus(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / ((1 - nu_i * nu_i) / e_i + (1 - nu_j * nu_j) / e_j);
}
inline double effective_shear_modulus(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / (2 * (2 - nu_i) * (1 + nu_i) / e_i + 2 * (2 - nu_j) * (1 + nu_j) / e_j);
}
inline double effective_of(double a, double b) { // 1/x* = 1/a + 1/b, b may be infinite
  return std::isinf(b) ? a : a * b / (a + b);
}

// design.md: beta = ln e / sqrt(ln^2 e + pi^2); 0 for e = 1 (no damping).
inline double damping_ratio(double restitution) {
  constexpr double pi = 3.14159265358979323846;
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + pi * pi);
}

// Everything of a contact law that depends only on the two species: set up once per pair.
//   F_n = 4/3 E* sqrt(R*) delta^(3/2)                    (Hertz)
//   S_n = 2 E* sqrt(R* delta),  S_t = 8 G* sqrt(R* delta)
//   F_n^d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n  (and likewise tangential with S_t)
// so per contact only powers of delta remain: F_n = hertz * delta^(3/2), S = coeff * delta^(1/2),
// damping = coeff * delta^(1/4).
struct ContactLaw {
  double hertz = 0;              // 4/3 E* sqrt(R*)
  double tangential_stiffness = 0; // 8 G* sqrt(R*)
  double normal_damping = 0;     // -2 sqrt(5/6) beta sqrt(2 E* sqrt(R*) m*)  (>= 0)
  double tangential_damping = 0; // -2 sqrt(5/6) beta sqrt(8 G* sqrt(R*) m*)  (>= 0)
  double static_friction = 0;
  double rolling_friction = 0;
  bool cap_whole_tangential_force = true; // Coulomb caps spring + damping (false: the spring alone)
};

inline ContactLaw make_contact_law(double e_star, double g_star, double r_star, double m_star,
                                   double restitution, double static_friction, double rolling_friction) {
  const double beta = damping_ratio(restitution);
  const double sqrt_r = std::sqrt(r_star);
  const double c = -2 * std::sqrt(5.0 / 6.0) * beta;
  ContactLaw law;
  law.hertz = 4.0 / 3.0 * e_star * sqrt_r;
  law.tangential_stiffness = 8 * g_star * sqrt_r;
  law.normal_damping = c * std::sqrt(2 * e_star * sqrt_r * m_star);
  law.tangential_damping = c * std::sqrt(law.tangential_stiffness * m_star);
  law.static_friction = static_friction;
  law.rolling_friction = rolling_friction;
  return law;
}

// One contact's force on bead i (the bead the normal points into) and its signed normal force
// (negative: the attractive end of a damped contact). V is the 3-vector type: Vec3 for one
// contact, Lane3 for a lane of a batch (contact/contact_batch.h); the formulas are the same.
template <class V> struct ContactForceOf {
  V force;
  double normal_force;
};
using ContactForce = ContactForceOf<Vec3>;

// One contact's force. `normal` points from j (or the wall) into i; `relative_velocity` is that of
// i's surface relative to j's at the contact point; `tangential_overlap` is the contact's history
// xi, updated in place: projected onto the tangent plane, advanced by v_t dt, and, when the
// spring exceeds the Coulomb limit mu_s |F_n|, cut back to it. The whole tangential force,
// spring and damping, is capped by Coulomb (design.md: "capped by Coulomb mu_s F_n"; EDEM 2017
// theory guide; LAMMPS pair_style granular, F_t = -min(mu_s F_n, |-S_t xi - eta_t v_t|) t).
// Every choice is a select, not a branch (factors of exactly 1 where nothing changes), so that a
// batch of contacts runs as one vector loop.
template <class V>
[[gnu::always_inline]] inline ContactForceOf<V> hertz_mindlin(const ContactLaw& law, double overlap, const V& normal,
                                                              const V& relative_velocity, V& tangential_overlap, double dt,
                                                              bool clip_attractive) {
  const bool cap_whole = law.cap_whole_tangential_force; // read unconditionally: a select, not a branch
  const double eta_t = law.tangential_damping;
  const double sqrt_overlap = std::sqrt(overlap);
  const double quarter_overlap = std::sqrt(sqrt_overlap);
  const double normal_speed = relative_velocity.dot(normal);
  double fn = law.hertz * overlap * sqrt_overlap - law.normal_damping * quarter_overlap * normal_speed;
  fn = clip_attractive & (fn < 0) ? 0.0 : fn;

  const V tangential_velocity = relative_velocity - normal_speed * normal;
  // Keep the spring in the current tangent plane, with its length (the contact has turned).
  const double before = tangential_overlap.squaredNorm();
  tangential_overlap -= tangential_overlap.dot(normal) * normal;
  const double after = tangential_overlap.squaredNorm();
  tangential_overlap *= (before > 0) & (after > 0) ? std::sqrt(before / after) : 1.0;
  tangential_overlap += tangential_velocity * dt;
  const double st = law.tangential_stiffness * sqrt_overlap;
  // Coulomb, |F_t| <= mu_s |F_n|. The spring alone is compared with the limit first (LIGGGHTS's
  // tangential history model): sliding, it is cut back to the limit and the force is the spring
  // alone. (Storing the damping in the spring while sliding, as we first did, turns dissipation
  // into a stored force that is released when the contact sticks again; with mu_s = 0.6 that made
  // bead spins grow without bound.) Sticking, the force is spring + damping, itself capped at the
  // limit without touching the spring: uncapped, the damping of a stiff, strongly damped contact
  // (restitution 0.3) overshoots within a step and feeds the beads' spin, and at the paper's 40 %
  // of the Rayleigh step a jammed cluster ahead of a baffle blew up (docs/results.md, stability).
  // (`contact.coulomb_limit = "spring"` leaves the damping uncapped, as LIGGGHTS does.)
  const double cap = law.static_friction * std::abs(fn);
  const double spring2 = st * st * tangential_overlap.squaredNorm();
  const bool sliding = spring2 > cap * cap;
  tangential_overlap *= sliding ? cap / std::sqrt(spring2) : 1.0;
  const double damping = sliding ? 0.0 : eta_t * quarter_overlap;
  V ft = -st * tangential_overlap - damping * tangential_velocity;
  const double ft2 = ft.squaredNorm();
  ft *= !sliding & cap_whole & (ft2 > cap * cap) ? cap / std::sqrt(ft2) : 1.0;
  return {fn * normal + ft, fn};
}

// design.md: constant directional torque, tau_i = -mu_r F_n R_i omega_i/|omega_i|. Every contact
// of bead i pushes along the same -omega_i/|omega_i|, so the contacts' magnitudes
// (rolling_torque_magnitude) are summed per bead and the sum is limited once, so that it stops a
// spin rather than reverses it within a step: |tau| <= I |omega| / dt (SpinState::stop_torque),
// omega taken when the torque is computed (mid-step in velocity Verlet: the torque then acts for
// the half kicks on either side of it, dt in all).
// (Limiting each contact alone lets k contacts turn omega into (1 - k) omega: unstable for k > 2.)
struct SpinState {
  Vec3 direction;     // omega/|omega|, zero when not spinning
  double stop_torque; // I |omega| / dt
};
inline SpinState spin_state(const Vec3& omega, double inverse_inertia, double dt) {
  const double w = omega.norm();
  if (w == 0) return {Vec3::Zero(), 0.0};
  return {omega / w, w / (inverse_inertia * dt)};
}
[[gnu::always_inline]] inline double rolling_torque_magnitude(double rolling_friction, double normal_force, double lever) {
  return normal_force > 0 ? rolling_friction * normal_force * lever : 0.0;
}
inline Vec3 rolling_torque(double summed_magnitude, const SpinState& spin) {
  return -std::min(summed_magnitude, spin.stop_torque) * spin.direction;
}

} // namespace tumble
