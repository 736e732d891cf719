#pragma once
// The one bead store (issue 47, item 1): every per-bead array of a run, as arrays per field
// (style.md; Chrono DEM-Engine's layout), named as in the paper, each registered once in
// state/bead_fields.h (LAMMPS's AtomVec): the motion, the heat, the wall exposure, the wall ξ
// slots (a width set at run time), whether a bead touched a wall, this step's rolling sums, and
// how many of the beads are this rank's own. Growing, reordering, migrating, the ghosts,
// checkpoints and the log's frames all walk that registry; nothing packs a field by hand.
#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <type_traits>
#include <vector>

#include "common/vec3.h"
#include "physics/models.h"
#include "state/bead_fields.h"

namespace tumble {

struct BeadState {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Vec3> force, torque;                                 // this step's totals
  std::vector<double> radius, mass, inverse_mass, inverse_inertia; // I = 2/5 m R^2
  // The heat, in every heat channel (core/heat_channel.h), channel-interleaved
  // (bead_field::Channels: at(i) the run's own, at(i, c) heat channel c's).
  bead_field::Channels temperature; // K
  bead_field::Channels heat_flow;   // W, sum of K_ij (T_j - T_i) this step
  // (m c is the heat model's, per class: thermal_mass in core/bed_observables.h)
  std::vector<std::int32_t> species; // population index
  // The bead's number in the log (its place in every frame). The arrays are kept in spatial
  // (cell) order for the contact loop's caches, so index i is not bead i once they are sorted.
  std::vector<std::uint32_t> id;

  // Wall exposure since t = 0, per wall part (WallPart order): why a bead is hot.
  std::vector<std::array<double, wall_part_count>> wall_contact_time; // s in contact
  std::vector<std::array<std::uint32_t, wall_part_count>>
      wall_contact_episodes;                     // separate contacts
  bead_field::Channels wall_heat_received;       // J from the walls (all parts), per heat channel
  bead_field::Channels wall_heat_flow;           // W from the walls this step, per heat channel
  std::vector<std::uint8_t> wall_parts_touching; // bit p: touched wall part p last step

  // Each bead's tangential overlap ξ with the walls, one slot per wall it may touch (the
  // cylinder, the two plates, each baffle: walls/drum_walls.h; the width set once by the drum),
  // and whether it touched a wall last step: only such a bead may hold a non-zero ξ, so the
  // contact loop skips the others' slots.
  bead_field::Slots<Vec3> wall_tangential_overlap;
  std::vector<std::uint8_t> wall_touching;
  std::vector<double> rolling; // this step's summed rolling-torque magnitude (core/contact_loop.h)

  // Beads [0, owned) are this rank's own (the whole bed without a decomposition); the rest are
  // ghosts, copies of other ranks' beads within the halo.
  std::size_t owned = 0;

  // Per-bead doubles registered at run time, each with its sets (state/bead_fields.h).
  struct ExtraField {
    std::string name;
    unsigned sets = 0;
    std::vector<double> values;
    std::string unit = "1";
  };
  std::deque<ExtraField>
      extra_fields; // a deque: add_field's references stay good as more are added

  std::size_t size() const { return position.size(); }
  // The heat channels: "" (the run's own), then each heat variant's name; before resize().
  void name_heat_channels(const std::vector<std::string>& names) {
    for (bead_field::Channels* c : {&temperature, &heat_flow, &wall_heat_received, &wall_heat_flow})
      c->name_channels(names);
  }
  std::size_t heat_channel_count() const { return temperature.width; }
  // Every per-bead array to n beads, all zero; the log numbers 0..n-1.
  void resize(std::size_t n) {
    bead_field::for_each(*this,
                         [&](const char*, auto& v, unsigned) { bead_field::assign_zero(v, n); });
    for (std::size_t i = 0; i < n; ++i)
      id[i] = static_cast<std::uint32_t>(i);
  }

  // Grows every per-bead array to n beads, keeping the first ones; the new beads all zero (a
  // decomposed run's arriving beads and ghosts, filled in by the caller).
  void extend(std::size_t n) {
    bead_field::for_each(*this,
                         [&](const char*, auto& v, unsigned) { bead_field::resize_zero(v, n); });
  }

  // Reorders every per-bead array: the bead at new index i is the one at old index order[i]
  // (fewer indices than beads keep only those).
  void permute(const std::vector<std::uint32_t>& order) {
    bead_field::for_each(*this,
                         [&](const char*, auto& v, unsigned) { bead_field::permute(v, order); });
  }

  // After ξ was set from outside (a checkpoint, a migration, a re-sort): which beads may hold one.
  void refresh_wall_touching() {
    const std::size_t n = size(), w = wall_tangential_overlap.width;
    wall_touching.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t s = 0; s < w; ++s)
        if (!wall_tangential_overlap.of(i)[s].isZero(0))
          wall_touching[i] = 1;
  }

  // A per-bead double registered now (all zero), in the given sets, with its unit; its values.
  std::vector<double>& add_field(const std::string& name, unsigned sets,
                                 const std::string& unit = "1") {
    extra_fields.push_back({name, sets, std::vector<double>(size(), 0.0), unit});
    return extra_fields.back().values;
  }

  // Copies a per-bead array (or one heat channel's values) into bead-id order (the log's order).
  void in_id_order(const bead_field::Channels& internal, std::vector<double>& out,
                   std::size_t channel = 0) const {
    in_id_order(internal.channel(channel), out);
  }
  template <class T> void in_id_order(const std::vector<T>& internal, std::vector<T>& out) const {
    out.resize(internal.size());
    for (std::size_t i = 0; i < internal.size(); ++i)
      out[id[i]] = internal[i];
  }
};

} // namespace tumble
