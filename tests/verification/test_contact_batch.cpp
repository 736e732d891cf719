// The contact loop's batches (contact/contact_batch.h: bead-bead contacts evaluated in one vector
// loop) against one contact at a time (contact_evaluator.h): random touching pairs, sticking and
// sliding, spinning, with fresh and stretched springs, for two species pairs, every conductance
// law, both Coulomb limits, with and without the attractive force clipped, full and part-full;
// and the same for bead-wall contacts on a heated and an adiabatic wall. Compiled with the core's
// flags, so the loops are the vectorised ones the simulator runs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "contact/contact_batch.h"

using namespace tumble;

namespace {
ContactLaw law_of(double e_i, double e_j, double r_i, double r_j, double rho_i, double rho_j, double restitution,
                  double friction, double rolling, bool cap_whole) {
  constexpr double nu = 0.4;
  const double m_i = rho_i * 4.0 / 3.0 * M_PI * r_i * r_i * r_i, m_j = rho_j * 4.0 / 3.0 * M_PI * r_j * r_j * r_j;
  ContactLaw law = make_contact_law(effective_modulus(e_i, nu, e_j, nu), effective_shear_modulus(e_i, nu, e_j, nu),
                                    effective_of(r_i, r_j), effective_of(m_i, m_j), restitution, friction, rolling);
  law.cap_whole_tangential_force = cap_whole;
  return law;
}

bool close_to(double batch, double one) { return std::abs(batch - one) <= 1e-12 * std::abs(one) + 1e-300; }
bool close_to(const Vec3& batch, const Vec3& one) { return (batch - one).norm() <= 1e-12 * one.norm() + 1e-300; }
} // namespace

TEST_CASE("a batch of bead-bead contacts gives what each contact gives alone", "[verification][contact]") {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
  auto random_vector = [&](double scale) -> Vec3 { return Vec3(unit(rng), unit(rng), unit(rng)) * scale; };
  const double dt = 7e-5;
  int sliding = 0, sticking = 0, fresh = 0, pulled_apart = 0;
  for (const ConductanceModel model : {ConductanceModel::paper, ConductanceModel::edem, ConductanceModel::liggghts})
    for (const bool cap_whole : {true, false})
      for (const bool clip : {false, true})
        for (const int lanes : {BeadBeadBatch::capacity, 37}) {
          // CA-CA 3 mm and CA-PP 2 mm / 3 mm (cases/bi-*.toml), the second with a fifth of the friction.
          const ContactLaw laws[2] = {law_of(2.8e6, 2.8e6, 0.0015, 0.0015, 1280, 1280, 0.3, 0.3, 0.01, cap_whole),
                                      law_of(2.8e6, 2.84e6, 0.001, 0.0015, 1280, 910, 0.3, 0.06, 0.01, cap_whole)};
          const double conductance[2] = {0.72 * std::sqrt(0.0015), 0.55 * std::sqrt(0.0012)};
          BeadBeadBatch batch;
          std::vector<double> temperature(100 + BeadBeadBatch::capacity, 300.0); // bead l is lane l's i, 100 + l its j
          struct Pair {
            int law;
            Vec3 d, v_i, v_j, w_i, w_j, history;
            double r_i, r_j, t_i, t_j;
          } pairs[BeadBeadBatch::capacity];
          for (int l = 0; l < lanes; ++l) {
            // A listed pair that does not touch is proposed, not kept: the next one takes its lane.
            if (l % 7 == 3) batch.propose(99, 100, 99, Vec3(0.004, 0, 0), 0.004 * 0.004, 0.003, false);
            Pair& q = pairs[l];
            q.law = l % 2;
            q.r_i = q.law == 0 ? 0.0015 : 0.001, q.r_j = 0.0015;
            // Overlaps up to 2 % of R*, and a few just touching; the spring fresh, small or stretched
            // past the Coulomb limit; speeds of a cascade (0.5 m/s) and spins to 200 rad/s.
            const double overlap = l % 9 == 0 ? 1e-9 : 3e-5 * share(rng);
            q.d = Vec3(unit(rng), unit(rng), unit(rng)).normalized() * (q.r_i + q.r_j - overlap);
            q.v_i = random_vector(0.5), q.v_j = random_vector(0.5);
            q.w_i = random_vector(200), q.w_j = random_vector(200);
            q.history = l % 5 == 0 ? Vec3(Vec3::Zero()) : random_vector(l % 3 == 0 ? 1e-4 : 1e-6);
            q.t_i = 298 + 30 * share(rng), q.t_j = 298 + 30 * share(rng);
            batch.propose(static_cast<std::uint32_t>(l), static_cast<std::uint32_t>(100 + l), static_cast<std::size_t>(l), q.d,
                          q.d.squaredNorm(), q.r_i + q.r_j, true);
            batch.complete(l, static_cast<std::size_t>(q.law), laws[q.law], q.r_i, q.r_j, q.v_i, q.v_j, q.w_i, q.w_j, q.history);
            temperature[static_cast<std::size_t>(l)] = q.t_i, temperature[static_cast<std::size_t>(100 + l)] = q.t_j;
          }
          REQUIRE(batch.size == lanes);
          evaluate_bead_bead(batch, cap_whole, dt, clip);
          double heat_flow[BeadBeadBatch::capacity];
          double pair_conductance[BeadBeadBatch::capacity];
          pair_conductances(batch, model, conductance, pair_conductance);
          pair_heat_flows(batch, pair_conductance, temperature.data(), heat_flow);

          for (int l = 0; l < lanes; ++l) {
            const Pair& q = pairs[l];
            ContactGeometry g{0.0, Vec3::Zero()};
            REQUIRE(pair_geometry(q.d, q.r_i + q.r_j, g));
            Vec3 history = q.history;
            const ContactResult one =
                bead_bead_contact(laws[q.law], g, BeadMotion{q.v_i, q.w_i, q.r_i}, BeadMotion{q.v_j, q.w_j, q.r_j}, history, dt, clip);
            const double heat = contact_heat_flow(model, conductance[q.law], g.overlap, q.r_i, q.r_j, q.t_i, q.t_j);
            INFO("lane " << l << " of " << lanes << ", conductance law " << static_cast<int>(model));
            CHECK(close_to(batch.force(l), one.force));
            CHECK(close_to(batch.torque_i(l), one.torque_i));
            CHECK(close_to(batch.torque_j(l), one.torque_j));
            CHECK(close_to(batch.roll_i[l], one.roll_i));
            CHECK(close_to(batch.roll_j[l], one.roll_j));
            CHECK(close_to(batch.tangential_overlap(l), history));
            CHECK(close_to(heat_flow[l], heat));
            CHECK(batch.i[l] == static_cast<std::uint32_t>(l));
            CHECK(batch.entry[l] == static_cast<std::size_t>(l));
            const double fn = one.force.dot(g.normal), ft = (one.force - fn * g.normal).norm();
            const double spring = laws[q.law].tangential_stiffness * std::sqrt(g.overlap) * history.norm();
            if (q.history.isZero(0)) ++fresh;
            if (fn < 0) ++pulled_apart;
            if (spring >= laws[q.law].static_friction * std::abs(fn) * (1 - 1e-9) && ft > 0) ++sliding;
            else ++sticking;
          }
        }
  // The random pairs covered every path of the law.
  CHECK(sliding > 100);
  CHECK(sticking > 100);
  CHECK(fresh > 50);
  CHECK(pulled_apart > 10);
}

TEST_CASE("a batch of bead-wall contacts gives what each contact gives alone", "[verification][contact]") {
  std::mt19937_64 rng(1214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
  auto random_vector = [&](double scale) -> Vec3 { return Vec3(unit(rng), unit(rng), unit(rng)) * scale; };
  const double dt = 7e-5, drum_speed = 0.314;
  int sliding = 0, sticking = 0, heated = 0, adiabatic = 0;
  for (const ConductanceModel model : {ConductanceModel::paper, ConductanceModel::edem, ConductanceModel::liggghts})
    for (const bool cap_whole : {true, false})
      for (const bool clip : {false, true})
        for (const int lanes : {BeadWallBatch::capacity, 23}) {
          // CA on steel (the cylinder, heated) and CA on glass (the front plate, adiabatic: its
          // temperature is NaN, which must not reach the bead).
          const ContactLaw laws[2] = {law_of(2.8e6, 2.1e11, 0.0015, HUGE_VAL, 1280, HUGE_VAL, 0.3, 0.3, 0.01, cap_whole),
                                      law_of(2.8e6, 7.0e10, 0.0015, HUGE_VAL, 1280, HUGE_VAL, 0.3, 0.2, 0.01, cap_whole)};
          BeadWallBatch batch;
          // One species; the cylinder at 50 C, the front plate adiabatic with a NaN temperature.
          const double coefficient[wall_part_count] = {0.6, 0.0, 0.3, 0.0};
          const bool fixed[wall_part_count] = {true, false, false, false};
          const double wall_temperature[wall_part_count] = {323.15, 0.0, NAN, 0.0};
          double temperature[BeadWallBatch::capacity];
          struct Contact {
            WallContact wc;
            Vec3 v, w, spring;
            double t;
            int law;
          } contacts[BeadWallBatch::capacity];
          Vec3 springs[BeadWallBatch::capacity];
          for (int l = 0; l < lanes; ++l) {
            Contact& q = contacts[l];
            q.law = l % 2;
            const double overlap = 2e-5 * share(rng) + 1e-10;
            const Vec3 normal = random_vector(1).normalized(), centre = random_vector(0.15);
            q.wc = {q.law == 0 ? slot_cylinder : slot_front, overlap, normal, centre - (0.0015 - overlap / 2) * normal};
            q.v = random_vector(0.5), q.w = random_vector(200), q.t = 298 + 30 * share(rng);
            q.spring = l % 4 == 0 ? Vec3(Vec3::Zero()) : random_vector(l % 3 == 0 ? 1e-4 : 1e-6);
            springs[l] = q.spring;
            batch.add(static_cast<std::uint32_t>(l), 0, q.law == 0 ? WallPart::cylinder : WallPart::front, &springs[l],
                      laws[q.law], q.wc, q.v, q.w, 0.0015);
            temperature[l] = q.t;
          }
          REQUIRE(batch.size == lanes);
          evaluate_bead_wall(batch, cap_whole, drum_speed, dt, clip);
          double heat_flow[BeadWallBatch::capacity];
          wall_heat_flows(batch, model, coefficient, fixed, wall_temperature, temperature, heat_flow);

          for (int l = 0; l < lanes; ++l) {
            const Contact& q = contacts[l];
            INFO("lane " << l << " of " << lanes << ", conductance law " << static_cast<int>(model));
            Vec3 spring = q.spring;
            const ContactResult one = bead_wall_contact(laws[q.law], q.wc, BeadMotion{q.v, q.w, 0.0015}, drum_speed, spring, dt, clip);
            const double heat = q.law == 0 ? contact_heat_flow(model, 0.6, q.wc.overlap, 0.0015, HUGE_VAL, q.t, 323.15) : 0.0;
            CHECK(close_to(batch.force(l), one.force));
            CHECK(close_to(batch.torque(l), one.torque_i));
            CHECK(close_to(batch.roll[l], one.roll_i));
            CHECK(close_to(batch.tangential_overlap(l), spring));
            CHECK(close_to(heat_flow[l], heat));
            CHECK(batch.overlap_slot[l] == &springs[l]);
            const double fn = one.force.dot(q.wc.normal), ft = (one.force - fn * q.wc.normal).norm();
            const double limit = laws[q.law].static_friction * std::abs(fn);
            if (laws[q.law].tangential_stiffness * std::sqrt(q.wc.overlap) * spring.norm() >= limit * (1 - 1e-9) && ft > 0) ++sliding;
            else ++sticking;
            ++(q.law == 0 ? heated : adiabatic);
          }
        }
  CHECK(sliding > 50);
  CHECK(sticking > 50);
  CHECK(heated > 100);
  CHECK(adiabatic > 100);
}
