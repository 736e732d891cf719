// The contact loop's pieces alone (contact/contact_evaluator.h) against hand-computed values:
// geometry, a head-on and a sliding bead-bead contact, a bead dragged by the turning wall, heat.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact/contact_evaluator.h"

using namespace tumble;

namespace {
// CA beads of 3 mm (cases/mono.toml): E = 2.8 MPa, nu = 0.4, rho = 1280, e = 0.3, mu_s = 0.3, mu_r = 0.01.
ContactLaw ca_pair() {
  const double e = 2.8e6, nu = 0.4, r = 0.0015, m = 1280 * 4.0 / 3.0 * M_PI * r * r * r;
  return make_contact_law(effective_modulus(e, nu, e, nu), effective_shear_modulus(e, nu, e, nu), r / 2, m / 2, 0.3, 0.3, 0.01);
}
} // namespace

TEST_CASE("pair geometry: overlap and normal from j into i, nothing when apart", "[verification][contact]") {
  ContactGeometry g;
  REQUIRE(pair_geometry(Vec3(0.0029, 0, 0), 0.003, g));
  CHECK(g.overlap == Approx(1e-4).epsilon(1e-12));
  CHECK((g.normal - Vec3(1, 0, 0)).norm() < 1e-15);
  REQUIRE(pair_geometry(Vec3(0, -0.0018, 0.0023), 0.003, g)); // |d| = 2.92 mm: touching, along d/|d|
  CHECK(g.overlap == Approx(0.003 - std::sqrt(0.0018 * 0.0018 + 0.0023 * 0.0023)).epsilon(1e-12));
  CHECK((g.normal - Vec3(0, -0.0018, 0.0023).normalized()).norm() < 1e-15);
  CHECK_FALSE(pair_geometry(Vec3(0, 0, 0.0031), 0.003, g));
}

TEST_CASE("a head-on bead-bead contact: the Hertz force along n, no torque, rolling magnitude mu_r F R",
          "[verification][contact]") {
  const ContactLaw law = ca_pair();
  const ContactGeometry g{1e-4, Vec3(0, 0, 1)};
  const BeadMotion i{Vec3::Zero(), Vec3::Zero(), 0.0015}, j{Vec3::Zero(), Vec3::Zero(), 0.0015};
  Vec3 history = Vec3::Zero();
  const ContactResult c = bead_bead_contact(law, g, i, j, history, 1e-5, false);
  // F_n = 4/3 E* sqrt(R*) delta^(3/2), E* = E / (2 (1 - nu^2)), R* = R/2.
  const double e_star = 2.8e6 / (2 * (1 - 0.16)), fn = 4.0 / 3.0 * e_star * std::sqrt(0.00075) * std::pow(1e-4, 1.5);
  CHECK(c.force.z() == Approx(fn).epsilon(1e-12));
  CHECK(std::abs(c.force.x()) + std::abs(c.force.y()) == 0.0);
  CHECK(c.torque_i.norm() == 0.0);
  CHECK(c.torque_j.norm() == 0.0);
  CHECK(c.roll_i == Approx(0.01 * fn * 0.0015).epsilon(1e-12));
  CHECK(c.roll_j == c.roll_i);
  CHECK(history.norm() == 0.0);
}

TEST_CASE("a sticking tangential contact: spring xi = v_t dt, F_t = -S_t xi - damping, torques -l n x F_t",
          "[verification][contact]") {
  const ContactLaw law = ca_pair();
  const double delta = 1e-4, dt = 1e-5, vt = 0.01;
  const ContactGeometry g{delta, Vec3(0, 0, 1)};
  const BeadMotion i{Vec3(vt, 0, 0), Vec3::Zero(), 0.0015}, j{Vec3::Zero(), Vec3::Zero(), 0.0015};
  Vec3 history = Vec3::Zero();
  const ContactResult c = bead_bead_contact(law, g, i, j, history, dt, false);
  CHECK(history.x() == Approx(vt * dt).epsilon(1e-12));
  const double st = law.tangential_stiffness * std::sqrt(delta);
  const double ft = -st * vt * dt - law.tangential_damping * std::pow(delta, 0.25) * vt;
  const double fn = law.hertz * std::pow(delta, 1.5);
  REQUIRE(std::abs(ft) < 0.3 * fn); // sticking: below the Coulomb limit
  CHECK(c.force.x() == Approx(ft).epsilon(1e-12));
  // n x F_t = z x (ft x) = ft y; torque_i = -l_i ft y with l = R - delta/2.
  const double lever = 0.0015 - delta / 2;
  CHECK(c.torque_i.y() == Approx(-lever * ft).epsilon(1e-12));
  CHECK(c.torque_j.y() == Approx(-lever * ft).epsilon(1e-12));
}

TEST_CASE("Coulomb caps the whole tangential force: a sticking spring whose damping would exceed mu_s F_n",
          "[verification][contact]") {
  const ContactLaw law = ca_pair();
  // A fresh contact (spring v_t dt, far below the limit) slipping at 1 m/s: the damping alone,
  // eta_t delta^(1/4) v_t, is several times mu_s F_n, so the force is mu_s F_n against v_t and the
  // spring keeps its v_t dt (only a spring above the limit is cut back).
  const double delta = 2e-5, dt = 1e-6, vt = 1.0;
  const ContactGeometry g{delta, Vec3(0, 0, 1)};
  const BeadMotion i{Vec3(vt, 0, 0), Vec3::Zero(), 0.0015}, j{Vec3::Zero(), Vec3::Zero(), 0.0015};
  Vec3 history = Vec3::Zero();
  const double fn = law.hertz * std::pow(delta, 1.5), cap = law.static_friction * fn;
  const double spring = law.tangential_stiffness * std::sqrt(delta) * vt * dt;
  const double damping = law.tangential_damping * std::pow(delta, 0.25) * vt;
  REQUIRE(spring < cap);        // sticking by the spring
  REQUIRE(damping > 2 * cap);   // but spring + damping far above the limit
  const ContactResult c = bead_bead_contact(law, g, i, j, history, dt, false);
  CHECK(c.force.x() == Approx(-cap).epsilon(1e-12));
  CHECK(c.force.y() == 0.0);
  CHECK(c.force.z() == Approx(fn).epsilon(1e-12));
  CHECK(history.x() == Approx(vt * dt).epsilon(1e-12));
  // Below the limit nothing changes: the sticking test above holds spring + damping exactly.

  // contact.coulomb_limit = "spring" (LIGGGHTS): the spring alone is capped, the damping on top is not.
  ContactLaw liggghts = law;
  liggghts.cap_whole_tangential_force = false;
  Vec3 history2 = Vec3::Zero();
  const ContactResult c2 = bead_bead_contact(liggghts, g, i, j, history2, dt, false);
  CHECK(c2.force.x() == Approx(-spring - damping).epsilon(1e-12));
  CHECK(history2.x() == Approx(vt * dt).epsilon(1e-12));
}

TEST_CASE("a bead at rest on the turning cylinder is dragged along the wall's velocity", "[verification][contact]") {
  const double e_steel = 182e9, nu_steel = 0.3, e = 2.8e6, nu = 0.4, r = 0.0015, m = 1280 * 4.0 / 3.0 * M_PI * r * r * r;
  const ContactLaw law = make_contact_law(effective_modulus(e, nu, e_steel, nu_steel),
                                          effective_shear_modulus(e, nu, e_steel, nu_steel), r, m, 0.3, 0.3, 0.005);
  // At the bottom of a 0.15 m drum, the wall moves at +x (omega_d z x c, c = (0, -0.15, z)).
  const WallContact wc{slot_cylinder, 1e-5, Vec3(0, 1, 0), Vec3(0, -0.15, 0.02)};
  const BeadMotion bead{Vec3::Zero(), Vec3::Zero(), r};
  Vec3 history = Vec3::Zero();
  const double omega = 0.314, dt = 1e-5;
  const ContactResult c = bead_wall_contact(law, wc, bead, omega, history, dt, false);
  CHECK(history.x() == Approx(-omega * 0.15 * dt).epsilon(1e-12)); // the bead slips back relative to the wall
  CHECK(c.force.x() > 0);                                           // so the wall drags it forward
  CHECK(c.force.y() > 0);                                           // and pushes it out of the wall
  CHECK(c.torque_j.norm() == 0.0);
  CHECK(c.roll_j == 0.0);
}

TEST_CASE("contact heat: Q = K (T_j - T_i), K = coefficient sqrt(delta) for the paper's law", "[verification][heat]") {
  const double coefficient = conductance_coefficient(ConductanceModel::paper, 0.36, 0.36, 0.0015, 0.0015);
  const double q = contact_heat_flow(ConductanceModel::paper, coefficient, 1e-4, 0.0015, 0.0015, 300.0, 310.0);
  // paper eq. 3: K = 2 lambda sqrt(R delta), lambda and R the harmonic means (here 0.36, 1.5 mm).
  CHECK(q == Approx(2 * 0.36 * std::sqrt(0.0015 * 1e-4) * 10.0).epsilon(1e-12));
  CHECK(contact_heat_flow(ConductanceModel::paper, coefficient, 1e-4, 0.0015, 0.0015, 310.0, 300.0) == Approx(-q));
}
