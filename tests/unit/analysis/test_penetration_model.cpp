// The penetration model's pieces against values worked out independently: the penetration
// coefficient against a finite-difference solution of the semi-infinite slab, the contact
// network's conductivity on a simple cubic lattice (K / d), the wetted arc of beads spread along
// it, the wall layer's conductance, and the time constant of an exponential.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "penetration/penetration_model.h"

using namespace tumble;

namespace {
constexpr double pi = 3.14159265358979323846;
}

TEST_CASE("the penetration coefficient is the mean flux into a semi-infinite slab held at a step for t_c", "[analysis][penetration]") {
  // dT/dt = a d2T/dx2 on 0 < x < 2 cm, T(0) = 1 K for t_c, T = 0 at first; the heat taken in over
  // t_c per unit area and kelvin, over t_c, is alpha_bed. Explicit steps, dt = 0.4 dx^2 / a.
  const double lambda = 0.2, rho_c = 1.0e6, t_c = 5.0, a = lambda / rho_c;
  const double length = 0.02, dx = 1.0e-5, dt = 0.4 * dx * dx / a;
  const std::size_t cells = static_cast<std::size_t>(length / dx);
  std::vector<double> t(cells + 1, 0.0), next(t);
  t[0] = next[0] = 1.0;
  const auto steps = static_cast<std::size_t>(std::lround(t_c / dt));
  double heat = 0; // the flux through the surface, J/m^2 per kelvin
  for (std::size_t s = 0; s < steps; ++s) {
    heat += lambda * (t[0] - t[1]) / dx * dt * 0.5; // the half step's flux at each end of the step
    for (std::size_t i = 1; i < cells; ++i) next[i] = t[i] + a * dt / (dx * dx) * (t[i + 1] - 2 * t[i] + t[i - 1]);
    t.swap(next);
    heat += lambda * (t[0] - t[1]) / dx * dt * 0.5;
  }
  double held = 0; // the heat the slab holds: the same, counted in the slab
  for (std::size_t i = 1; i < cells; ++i) held += rho_c * t[i] * dx;
  const double alpha_fd = held / (static_cast<double>(steps) * dt);
  CHECK(penetration_coefficient(lambda, rho_c, t_c) == Approx(alpha_fd).epsilon(0.01));
  CHECK(heat / (static_cast<double>(steps) * dt) == Approx(alpha_fd).epsilon(0.02));
  // Its scalings: sqrt(lambda rho c), 1 / sqrt(t_c).
  CHECK(penetration_coefficient(4 * lambda, rho_c, t_c) == Approx(2 * penetration_coefficient(lambda, rho_c, t_c)).epsilon(1e-14));
  CHECK(penetration_coefficient(lambda, rho_c, 4 * t_c) == Approx(0.5 * penetration_coefficient(lambda, rho_c, t_c)).epsilon(1e-14));
  CHECK(series_coefficient(10.0, 10.0) == Approx(5.0).epsilon(1e-15));
  CHECK(series_coefficient(15.0, 60.0) == Approx(12.0).epsilon(1e-14));
}

TEST_CASE("the contact network of a simple cubic lattice conducts as K / d", "[analysis][penetration]") {
  // n^3 beads of radius R, d = 2R - delta apart: 3 n^2 (n - 1) contacts, each K = c sqrt(delta)
  // (the paper's law), so sum K d^2 = 3 n^2 (n - 1) K d^2, and over the lattice's n^3 d^3
  // lambda = (n - 1)/n K / d, the infinite lattice's K / d for its bonds.
  const int n = 6;
  const double r = 1.5e-3, delta = 1.2e-5, d = 2 * r - delta, coefficient = 0.7;
  std::vector<float> xyz;
  std::vector<double> radius;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        xyz.push_back(static_cast<float>(0.01 + i * d)), xyz.push_back(static_cast<float>(-0.02 + j * d));
        xyz.push_back(static_cast<float>(0.004 + k * d));
        radius.push_back(r);
      }
  const std::vector<std::int32_t> species(radius.size(), 0);
  const ContactNetwork net = contact_network(xyz, radius, species, {coefficient}, ConductanceModel::paper);
  CHECK(net.contacts == static_cast<std::size_t>(3 * n * n * (n - 1)));
  // float positions: the overlap to about 1e-9 m of 1.2e-5 m.
  const double k = coefficient * std::sqrt(delta);
  CHECK(net.sum_conductance_length2 == Approx(3.0 * n * n * (n - 1) * k * d * d).epsilon(1e-3));
  const double lambda = network_conductivity(net.sum_conductance_length2, n * n * n * d * d * d);
  CHECK(lambda * n / (n - 1) == Approx(k / d).epsilon(1e-3));
  // Two species: the pair's own coefficient (row a * species + b).
  std::vector<std::int32_t> two(radius.size(), 0);
  for (std::size_t i = 0; i < two.size(); i += 2) two[i] = 1;
  const ContactNetwork mixed = contact_network(xyz, radius, two, {1.0, 2.0, 2.0, 4.0}, ConductanceModel::paper);
  CHECK(mixed.contacts == net.contacts);
  // Along z neighbours alternate species (n even, i counts along k fastest): every bond is 0-1 at 2.0, except
  // the x and y bonds, which join beads of the same parity: 0-0 (1.0) and 1-1 (4.0) in equal numbers.
  const double bonds_z = n * n * (n - 1), bonds_xy = 2.0 * n * n * (n - 1);
  CHECK(mixed.sum_conductance_length2 ==
        Approx((bonds_z * 2.0 + bonds_xy / 2 * 1.0 + bonds_xy / 2 * 4.0) * std::sqrt(delta) * d * d).epsilon(1e-3));
  // Beads apart by more than 2R: no contact.
  const ContactNetwork none = contact_network({0, 0, 0, 0.0031f, 0, 0}, {r, r}, {0, 0}, {coefficient}, ConductanceModel::paper);
  CHECK(none.contacts == 0);
  CHECK(none.sum_conductance_length2 == 0);
}

TEST_CASE("the wetted arc of beads spread along the cylinder, and the wall layer's conductance", "[analysis][penetration]") {
  const double r_d = 0.15, r = 1.5e-3, delta = 8e-6, eps = 0.9, coefficient = 0.5;
  for (double centre : {-pi / 2, pi, 0.3}) {
    std::vector<float> xyz;
    std::vector<double> radius;
    const int touching = 1001;
    for (int k = 0; k < touching; ++k) { // evenly along the arc, touching the wall by delta
      const double th = centre - eps + 2 * eps * k / (touching - 1), rho = r_d - r + delta;
      xyz.push_back(static_cast<float>(rho * std::cos(th))), xyz.push_back(static_cast<float>(rho * std::sin(th)));
      xyz.push_back(0.02f), radius.push_back(r);
    }
    for (int k = 0; k < 500; ++k) { // beads inside the bed, off the wall
      const double th = centre - eps + 2 * eps * k / 499.0, rho = r_d - 3 * r;
      xyz.push_back(static_cast<float>(rho * std::cos(th))), xyz.push_back(static_cast<float>(rho * std::sin(th)));
      xyz.push_back(0.02f), radius.push_back(r);
    }
    const std::vector<std::int32_t> species(radius.size(), 0);
    WallLayer layer = cylinder_layer(xyz, radius, species, {coefficient}, ConductanceModel::paper, r_d);
    REQUIRE(layer.angles_rad.size() == static_cast<std::size_t>(touching));
    CHECK(layer.conductance_w_k == Approx(touching * coefficient * std::sqrt(delta)).epsilon(2e-3)); // float positions
    CHECK(wetted_half_angle(layer.angles_rad) == Approx(eps).epsilon(2e-3));
    // Ten beads carried up, far along the wall (1 % of them): the arc moves by about 1 %, not to them.
    for (int k = 0; k < 10; ++k) layer.angles_rad.push_back(centre + pi * 0.8);
    CHECK(wetted_half_angle(layer.angles_rad) == Approx(eps).epsilon(0.015));
  }
  CHECK(std::isnan(wetted_half_angle({0.1, 0.2})));
  CHECK(segment_area(1.0, pi / 2) == Approx(pi / 2).epsilon(1e-15)); // a half disc
  CHECK(segment_area(1.0, pi) == Approx(pi).epsilon(1e-15));        // the whole disc
}

TEST_CASE("the time constant of an exponential approach to the wall's temperature", "[analysis][penetration]") {
  const double t0 = 298.15, tw = 323.15, tau = 1800.0;
  std::vector<double> t, temp;
  for (int k = 0; k <= 600; ++k) t.push_back(0.1 * k), temp.push_back(model_mean_temperature(t0, tw, tau, 0.1 * k));
  CHECK(model_mean_temperature(t0, tw, tau, tau) == Approx(t0 + (tw - t0) * (1 - std::exp(-1.0))).epsilon(1e-15));
  CHECK(fitted_time_constant(t, temp, t0, tw) == Approx(tau).epsilon(1e-9));
  CHECK(std::isnan(fitted_time_constant({0.0}, {t0}, t0, tw))); // no frame after the start
}
