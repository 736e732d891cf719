#pragma once
// The per-bead fields, listed once (LAMMPS's AtomVec field lists: fields_grow, fields_exchange,
// fields_border, fields_comm, fields_reverse, fields_restart). Every loop over "all the fields"
// walks this list: growing and reordering the arrays (BeadState), a bead's migration to another
// rank and its ghosts (sim/parallel), its checkpoint records (core/checkpoint). Adding a field is
// one line here plus its physics; a field left out of a set it belongs to is a one-word fix here,
// not a silent difference in one of ten hand-written lists.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "common/vec3.h"

namespace tumble::bead_field {

// A per-bead field of a width set at run time: `width` values of T a bead, [bead * width + k]
// (the wall ξ: one slot per wall a bead may touch, the cylinder, the plates and each baffle).
template <class T> struct Slots {
  std::size_t width = 0;
  std::vector<T> values;
  T* of(std::size_t bead) { return values.data() + bead * width; }
  const T* of(std::size_t bead) const { return values.data() + bead * width; }
};
// A per-bead double in every heat channel (core/heat_channel.h), channel-interleaved:
// [bead * width + c], channel 0 the run's own and channel c the c-th heat variant's, so that one
// cache line holds a bead's value in every channel and the contact loop and the heat step run
// across the channels in vector lanes (issue 48). A bead moves, has ghosts and hands sums back
// with all its channels; a checkpoint and the log keep one record or series per channel, named
// as the run's own with "@<variant>" (log/log_types.h, channel_name), as when each channel was a
// field of its own.
struct Channels : Slots<double> {
  std::vector<std::string> channel_names{""}; // "" for the run's own, then each variant's
  Channels() { width = 1; }
  void name_channels(const std::vector<std::string>& names) {
    channel_names = names, width = names.size();
  }
  // Bead i's value in channel c.
  double& at(std::size_t i, std::size_t c = 0) { return values[i * width + c]; }
  double at(std::size_t i, std::size_t c = 0) const { return values[i * width + c]; }
  // Channel c of every bead, and back.
  std::vector<double> channel(std::size_t c) const {
    const std::size_t n = width ? values.size() / width : 0;
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = values[i * width + c];
    return out;
  }
  void set_channel(std::size_t c, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      values[i * width + c] = v[i];
  }
};

template <class V> inline constexpr bool is_slots = false;
template <class T> inline constexpr bool is_slots<Slots<T>> = true;
template <> inline constexpr bool is_slots<Channels> = true;
template <class V>
inline constexpr bool is_channels = std::is_same_v<std::remove_const_t<V>, Channels>;

// The sets a field is in.
enum Set : unsigned {
  migrate = 1u << 0,     // a bead's state, carried whole when it moves to another rank
  ghost_build = 1u << 1, // what a ghost of the bead needs, sent at each neighbour-list build
  ghost_step = 1u << 2,  // refreshed on the ghosts every step (their motion and temperature)
  sums_back = 1u << 3,   // a step's sums the ghosts hand back to the owner (added there)
  checkpoint = 1u << 4,  // stored in checkpoints, by its record name
  since_exposure =
      1u << 5,     // a checkpoint record absent before the wall exposure (kept as it is then)
  frame = 1u << 6, // a per-bead series of every run frame of the log, by its name and unit
  frame_velocities = 1u << 7, // the same, when the case logs velocities (log.write_velocities)
};

// Each field: its record name, its array, its sets and its unit (SI; the log's, for a frame
// field), in one call of visit(name, array, sets, unit). `P` is BeadState or const BeadState
// (state/bead_state.h); its extra_fields (per-bead doubles registered at run time, e.g. by a test)
// come last. The order is the log's order of its frame fields.
template <class P, class Visit> void for_each_entry(P& p, Visit&& visit) {
  constexpr unsigned motion = migrate | ghost_build | ghost_step | checkpoint;
  visit("position", p.position, motion, "m");
  visit("temperature", p.temperature, migrate | ghost_build | ghost_step | checkpoint | frame, "K");
  visit("velocity", p.velocity, motion | frame_velocities, "m s-1");
  visit("angular_velocity", p.angular_velocity, motion | frame_velocities, "rad s-1");
  visit("force", p.force, migrate | sums_back | checkpoint, "N");
  visit("torque", p.torque, migrate | sums_back | checkpoint, "N m");
  visit("radius", p.radius, migrate | ghost_build, "m");
  visit("mass", p.mass, migrate | ghost_build, "kg");
  visit("inverse_mass", p.inverse_mass, migrate | ghost_build, "kg-1");
  visit("inverse_inertia", p.inverse_inertia, migrate | ghost_build, "kg-1 m-2");
  visit("heat_flow", p.heat_flow, migrate | sums_back, "W");
  visit("species", p.species, migrate | ghost_build | checkpoint, "1");
  visit("bead_id", p.id, migrate | ghost_build | checkpoint, "1");
  visit("wall_contact_time", p.wall_contact_time, migrate | checkpoint | since_exposure | frame,
        "s");
  visit("wall_contact_episodes", p.wall_contact_episodes,
        migrate | checkpoint | since_exposure | frame, "1");
  visit("wall_heat_received", p.wall_heat_received, migrate | checkpoint | since_exposure | frame,
        "J");
  visit("wall_heat_flow", p.wall_heat_flow, migrate, "W");
  visit("wall_parts_touching", p.wall_parts_touching, migrate | checkpoint | since_exposure, "1");
  visit("wall_history", p.wall_tangential_overlap, migrate | checkpoint,
        "m"); // ξ per wall slot (its record's old name)
  visit("wall_touching", p.wall_touching, 0u,
        "1"); // derived from ξ (BeadState::refresh_wall_touching)
  visit("rolling", p.rolling, sums_back, "N m"); // this step's summed rolling-torque magnitude
  for (auto& f : p.extra_fields)
    visit(f.name.c_str(), f.values, f.sets, f.unit.c_str()); // registered at run time
}

// The same without the units: visit(name, array, sets).
template <class P, class Visit> void for_each(P& p, Visit&& visit) {
  for_each_entry(
      p, [&](const char* name, auto& v, unsigned sets, const char*) { visit(name, v, sets); });
}

// ---- one element as doubles (how the MPI layer packs them: every value exact) ----

template <class T> struct Packing;
template <> struct Packing<double> {
  static constexpr std::size_t doubles = 1;
  static void write(double*& w, double v) { *w++ = v; }
  static double get(const double*& q) { return *q++; }
};
template <> struct Packing<Vec3> {
  static constexpr std::size_t doubles = 3;
  static void write(double*& w, const Vec3& v) {
    w[0] = v.x(), w[1] = v.y(), w[2] = v.z();
    w += 3;
  }
  static Vec3 get(const double*& q) {
    const Vec3 v(q[0], q[1], q[2]);
    q += 3;
    return v;
  }
};
template <class I>
requires std::is_integral_v<I>
struct Packing<I> { // integers of up to 32 bits are exact as doubles
  static_assert(sizeof(I) <= 4);
  static constexpr std::size_t doubles = 1;
  static void write(double*& w, I v) { *w++ = static_cast<double>(v); }
  static I get(const double*& q) { return static_cast<I>(*q++); }
};
template <class T, std::size_t W> struct Packing<std::array<T, W>> {
  static constexpr std::size_t doubles = W * Packing<T>::doubles;
  static void write(double*& w, const std::array<T, W>& v) {
    for (const T& x : v)
      Packing<T>::write(w, x);
  }
  static std::array<T, W> get(const double*& q) {
    std::array<T, W> v;
    for (T& x : v)
      x = Packing<T>::get(q);
    return v;
  }
};

// The value a new bead's slot starts with.
template <class T> T zero() {
  if constexpr (std::is_same_v<T, Vec3>)
    return Vec3::Zero();
  else
    return T{};
}

// ---- one field, whatever its form: an array of one element a bead, or Slots ----

template <class V> struct ElementOf { using type = typename V::value_type; };
template <class T> struct ElementOf<Slots<T>> { using type = T; };
template <> struct ElementOf<Channels> { using type = double; };
template <class V> using element_of = typename ElementOf<V>::type;

// The elements one bead holds.
template <class V> std::size_t per_bead(const V& v) {
  if constexpr (is_slots<V>)
    return v.width;
  else
    return 1;
}
// The field's contiguous elements (per_bead of them a bead).
template <class V> auto& elements_of(V& v) {
  if constexpr (is_slots<std::remove_const_t<V>>)
    return v.values;
  else
    return v;
}
// n beads, all zero; n beads keeping the first ones, the new ones zero.
template <class V> void assign_zero(V& v, std::size_t n) {
  elements_of(v).assign(n * per_bead(v), zero<element_of<V>>());
}
template <class V> void resize_zero(V& v, std::size_t n) {
  elements_of(v).resize(n * per_bead(v), zero<element_of<V>>());
}
// The bead at new index i is the one at old index order[i] (fewer indices keep only those). The
// new array keeps the old one's length as its capacity: a decomposed run's ghosts, put back after
// the owned beads at every build, then take no reallocation.
template <class V> void permute(V& v, const std::vector<std::uint32_t>& order) {
  auto& old = elements_of(v);
  const std::size_t w = per_bead(v);
  std::remove_reference_t<decltype(old)> out;
  out.reserve(std::max(order.size() * w, old.size()));
  for (const std::uint32_t i : order)
    out.insert(out.end(), old.begin() + static_cast<std::ptrdiff_t>(i * w),
               old.begin() + static_cast<std::ptrdiff_t>((i + 1) * w));
  old.swap(out);
}

// How many doubles one bead's fields of a set take.
template <class P> std::size_t doubles_in(const P& p, unsigned set) {
  std::size_t n = 0;
  for_each(p, [&](const char*, const auto& v, unsigned sets) {
    if (sets & set)
      n += per_bead(v) * Packing<element_of<std::decay_t<decltype(v)>>>::doubles;
  });
  return n;
}

// The fields of a set, one bead at a time, into and out of a buffer of doubles: into one already
// sized for it (doubles_in per bead), as the per-step exchanges pack ...
template <class P> void pack_into(const P& p, std::size_t i, unsigned set, double*& w) {
  for_each(p, [&](const char*, const auto& v, unsigned sets) {
    if (!(sets & set))
      return;
    using T = element_of<std::decay_t<decltype(v)>>;
    const std::size_t k = per_bead(v);
    for (std::size_t e = 0; e < k; ++e)
      Packing<T>::write(w, elements_of(v)[i * k + e]);
  });
}
// ... or appended to a growing one (migration, the ghosts at a build).
template <class P> void pack(const P& p, std::size_t i, unsigned set, std::vector<double>& b) {
  const std::size_t at = b.size();
  b.resize(at + doubles_in(p, set));
  double* w = b.data() + at;
  pack_into(p, i, set, w);
}
template <class P> void unpack(P& p, std::size_t i, unsigned set, const double*& q) {
  for_each(p, [&](const char*, auto& v, unsigned sets) {
    if (!(sets & set))
      return;
    using T = element_of<std::decay_t<decltype(v)>>;
    const std::size_t k = per_bead(v);
    for (std::size_t e = 0; e < k; ++e)
      elements_of(v)[i * k + e] = Packing<T>::get(q);
  });
}
// The same for sums: each field of the set added to the bead's own.
template <class P> void unpack_adding(P& p, std::size_t i, unsigned set, const double*& q) {
  for_each(p, [&](const char*, auto& v, unsigned sets) {
    using V = std::decay_t<decltype(v)>;
    using T = element_of<V>;
    if constexpr (is_channels<V>) {
      if (sets & set)
        for (std::size_t c = 0; c < v.width; ++c)
          v.at(i, c) += Packing<T>::get(q);
    } else if constexpr (!is_slots<V> && (std::is_floating_point_v<T> || std::is_same_v<T, Vec3>)) {
      if (sets & set)
        v[i] += Packing<T>::get(q);
    }
  });
}
} // namespace tumble::bead_field
