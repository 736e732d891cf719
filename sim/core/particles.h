#pragma once
// Bead state as arrays per field (style.md; Chrono DEM-Engine's layout), named as in the paper.
#include <array>
#include <cstdint>
#include <vector>

#include "case/models.h"
#include "common/vec3.h"

namespace tumble {

struct Particles {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Vec3> force, torque;       // this step's totals
  std::vector<double> radius, mass, inverse_mass, inverse_inertia; // I = 2/5 m R^2
  std::vector<double> temperature;       // K
  std::vector<double> heat_flow;         // W, sum of K_ij (T_j - T_i) this step
  std::vector<double> thermal_mass;      // m c, J/K
  std::vector<std::int32_t> species;     // population index
  // The bead's number in the log (its place in every frame). The arrays are kept in spatial
  // (cell) order for the contact loop's caches, so index i is not bead i once they are sorted.
  std::vector<std::uint32_t> id;

  // Wall exposure since t = 0, per wall part (WallPart order): why a bead is hot.
  std::vector<std::array<double, wall_part_count>> wall_contact_time;          // s in contact
  std::vector<std::array<std::uint32_t, wall_part_count>> wall_contact_episodes; // separate contacts
  std::vector<double> wall_heat_received; // J from the walls (all parts)
  std::vector<double> wall_heat_flow;     // W from the walls this step
  std::vector<std::uint8_t> wall_parts_touching; // bit p: touched wall part p last step

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n) {
    for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) v->assign(n, Vec3::Zero());
    for (auto* v : {&radius, &mass, &inverse_mass, &inverse_inertia, &temperature, &heat_flow, &thermal_mass})
      v->assign(n, 0.0);
    species.assign(n, 0);
    wall_contact_time.assign(n, {});
    wall_contact_episodes.assign(n, {});
    wall_heat_received.assign(n, 0.0);
    wall_heat_flow.assign(n, 0.0);
    wall_parts_touching.assign(n, 0);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  }

  // Grows every per-bead array to n beads, keeping the first ones; the new beads all zero (a
  // decomposed run's arriving beads and ghosts, filled in by the caller).
  void extend(std::size_t n) {
    for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) v->resize(n, Vec3::Zero());
    for (auto* v : {&radius, &mass, &inverse_mass, &inverse_inertia, &temperature, &heat_flow, &thermal_mass})
      v->resize(n, 0.0);
    species.resize(n, 0);
    id.resize(n, 0);
    wall_contact_time.resize(n, {});
    wall_contact_episodes.resize(n, {});
    wall_heat_received.resize(n, 0.0);
    wall_heat_flow.resize(n, 0.0);
    wall_parts_touching.resize(n, 0);
  }

  // Reorders every per-bead array: the bead at new index i is the one at old index order[i]
  // (fewer indices than beads keep only those).
  void permute(const std::vector<std::uint32_t>& order) {
    for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) permute_one(*v, order);
    for (auto* v : {&radius, &mass, &inverse_mass, &inverse_inertia, &temperature, &heat_flow, &thermal_mass})
      permute_one(*v, order);
    permute_one(species, order);
    permute_one(id, order);
    permute_one(wall_contact_time, order);
    permute_one(wall_contact_episodes, order);
    permute_one(wall_heat_received, order);
    permute_one(wall_heat_flow, order);
    permute_one(wall_parts_touching, order);
  }

  // Copies a per-bead array into bead-id order (the log's order).
  template <class T> void in_id_order(const std::vector<T>& internal, std::vector<T>& out) const {
    out.resize(internal.size());
    for (std::size_t i = 0; i < internal.size(); ++i) out[id[i]] = internal[i];
  }

private:
  template <class T> static void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
    std::vector<T> out(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
    v.swap(out);
  }

};

} // namespace tumble
