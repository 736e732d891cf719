#pragma once
// Bead state as arrays per field (style.md; Chrono DEM-Engine's layout), named as in the paper.
#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <type_traits>
#include <vector>

#include "physics/models.h"
#include "common/vec3.h"
#include "core/bead_fields.h"

namespace tumble {

struct Particles {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Vec3> force, torque;       // this step's totals
  std::vector<double> radius, mass, inverse_mass, inverse_inertia; // I = 2/5 m R^2
  std::vector<double> temperature;       // K
  std::vector<double> heat_flow;         // W, sum of K_ij (T_j - T_i) this step
  // (m c is the heat model's, per species: Simulation::thermal_mass)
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

  // Per-bead doubles registered at run time, each with its sets (core/bead_fields.h).
  struct ExtraField {
    std::string name;
    unsigned sets = 0;
    std::vector<double> values;
    std::string unit = "1";
  };
  std::deque<ExtraField> extra_fields; // a deque: add_field's references stay good as more are added

  std::size_t size() const { return position.size(); }
  // Every per-bead array to n beads, all zero; the log numbers 0..n-1.
  void resize(std::size_t n) {
    bead_field::for_each(*this, [&](const char*, auto& v, unsigned) { v.assign(n, bead_field::zero<std::decay_t<decltype(v[0])>>()); });
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  }

  // Grows every per-bead array to n beads, keeping the first ones; the new beads all zero (a
  // decomposed run's arriving beads and ghosts, filled in by the caller).
  void extend(std::size_t n) {
    bead_field::for_each(*this, [&](const char*, auto& v, unsigned) { v.resize(n, bead_field::zero<std::decay_t<decltype(v[0])>>()); });
  }

  // Reorders every per-bead array: the bead at new index i is the one at old index order[i]
  // (fewer indices than beads keep only those).
  void permute(const std::vector<std::uint32_t>& order) {
    bead_field::for_each(*this, [&](const char*, auto& v, unsigned) { permute_one(v, order); });
  }

  // A per-bead double registered now (all zero), in the given sets, with its unit; its values.
  std::vector<double>& add_field(const std::string& name, unsigned sets, const std::string& unit = "1") {
    extra_fields.push_back({name, sets, std::vector<double>(size(), 0.0), unit});
    return extra_fields.back().values;
  }

  // Copies a per-bead array into bead-id order (the log's order).
  template <class T> void in_id_order(const std::vector<T>& internal, std::vector<T>& out) const {
    out.resize(internal.size());
    for (std::size_t i = 0; i < internal.size(); ++i) out[id[i]] = internal[i];
  }

private:
  // The new array keeps the old one's length as its capacity: a decomposed run's ghosts, put
  // back after the owned beads at every build, then take no reallocation.
  template <class T> static void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
    std::vector<T> out;
    out.reserve(std::max(order.size(), v.size()));
    for (const std::uint32_t i : order) out.push_back(v[i]);
    v.swap(out);
  }

};

} // namespace tumble
