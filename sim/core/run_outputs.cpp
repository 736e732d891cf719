#include "core/run_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <cstring>
#include <random>
#include <sstream>
#include <type_traits>

#include "common/error.h"
#include "core/bed_observables.h"
#include "log/log_types.h"

namespace tumble {

bool CheckpointTrigger::operator()(std::int64_t step) const {
  const bool by_time = period_ > 0 && step % period_ < frame_period_;
  const bool by_wall = wall_interval_s_ > 0 &&
                       std::chrono::duration<double>(Clock::now() - last_written_).count() >= wall_interval_s_;
  return by_time || by_wall || step == last_;
}

// A run's identity: 128 random bits as hex, which its checkpoints carry (a checkpoint of another
// run beside the same log name is never taken for one of this run's, nor removed by it).
std::string new_run_id() {
  std::random_device rd;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return buf;
}

LogHeader make_header(const RunParameters& r, const Simulation& sim, const RunOptions& o,
                      const std::vector<std::int32_t>& species_by_id) {
  LogHeader h = r.header;
  h.command_line = o.command_line;
  h.run_id = new_run_id();
  // Quantized exposure: contact time to a power of ten at or below the time step; wall heat to a
  // power of ten at or below the temperature precision times the smallest bead's m c (in each
  // heat channel's own model).
  auto power_of_ten_below = [](double x) { return std::pow(10.0, std::floor(std::log10(x) + 1e-9)); };
  auto wall_heat_precision = [&](const HeatModel& model) {
    double smallest_thermal_mass = HUGE_VAL;
    // (Each class of beads the model has: a species, or a species with a dealt thermal material,
    // counted where that material is dealt at all.)
    std::vector<bool> dealt(model.materials, false);
    for (std::uint8_t m : model.dealt_material) dealt[m] = true;
    for (std::size_t k = 0; k < model.classes; ++k) {
      const std::size_t s = model.dealt() ? k / model.materials : k;
      const bool used = !model.dealt() || dealt[k % model.materials];
      const double mc = model.thermal_mass_j_k[k];
      if (r.species[s].count > 0 && used && mc > 0) smallest_thermal_mass = std::min(smallest_thermal_mass, mc);
    }
    if (!std::isfinite(smallest_thermal_mass)) smallest_thermal_mass = 1;
    return power_of_ten_below(h.temperature_precision_k * smallest_thermal_mass);
  };
  h.wall_contact_time_precision_s = power_of_ten_below(sim.time_step());
  h.wall_heat_precision_j = wall_heat_precision(r.heat);
  for (std::size_t v = 0; v < h.heat_variants.size(); ++v) h.heat_variants[v].wall_heat_precision_j = wall_heat_precision(r.heat_variants[v].model);
  const BeadState& pa = sim.beads();
  if (species_by_id.empty()) {
    pa.in_id_order(pa.radius, h.radius_m);
    pa.in_id_order(pa.species, h.species_of);
  } else {
    h.species_of = species_by_id;
    h.radius_m.resize(species_by_id.size());
    for (std::size_t i = 0; i < species_by_id.size(); ++i) h.radius_m[i] = r.species[static_cast<std::size_t>(species_by_id[i])].radius_m;
  }
  h.bead_series = logged_series(pa, h);
  return h;
}

namespace {
// A stop signal seen by any rank stops every rank at the same step (a decomposed run asks the
// others every 16 steps; a lone run at every step).
int stop_signal_agreed(const Simulation& sim) {
  DomainLink* d = sim.domain();
  if (!d) return stop_signal_caught();
  if (sim.step_count() % 16 != 0) return 0;
  return static_cast<int>(d->max(static_cast<double>(stop_signal_caught())));
}
} // namespace

int step_until(Simulation& sim, const std::function<bool()>& done, const std::vector<ScheduledOutput>& outputs) {
  while (!done()) {
    sim.step();
    if (const int sig = stop_signal_agreed(sim)) return sig;
    for (const ScheduledOutput& out : outputs)
      if (out.due(sim.step_count())) out.write();
  }
  return 0;
}

namespace {

// The fields the run frames log, in the registry's order: visit(name, array, unit); a field of
// heat channels as its run's own channel there, and after every field each heat variant's
// channels, variant by variant, as series "<field>@<variant>" (the log's order since the
// variants were fields of their own). (A field of slots, the walls' ξ, is never a frame field.)
template <class Visit> void for_each_logged(const BeadState& p, bool velocities, Visit&& visit) {
  auto logged = [&](unsigned sets) {
    return (sets & bead_field::frame) || (velocities && (sets & bead_field::frame_velocities));
  };
  std::vector<double> channel;
  bead_field::for_each_entry(p,
                             [&](const char* name, const auto& v, unsigned sets, const char* unit) {
                               using V = std::decay_t<decltype(v)>;
                               if constexpr (bead_field::is_channels<V>) {
                                 if (logged(sets))
                                   channel = v.channel(0), visit(name, channel, unit);
                               } else if constexpr (!bead_field::is_slots<V>) {
                                 if (logged(sets))
                                   visit(name, v, unit);
                               }
                             });
  for (std::size_t c = 1; c < p.heat_channel_count(); ++c)
    bead_field::for_each_entry(
        p, [&](const char* name, const auto& v, unsigned sets, const char* unit) {
          if constexpr (bead_field::is_channels<std::decay_t<decltype(v)>>)
            if (logged(sets))
              channel = v.channel(c),
              visit(channel_name(name, v.channel_names[c]).c_str(), channel, unit);
        });
}

// A field's element as the log stores it: float32 values or uint32 counts, one, three or one per
// wall part a bead.
template <class T> struct LoggedElement { // a whole number a bead: a count
  static_assert(std::is_integral_v<T> && sizeof(T) <= 4, "a logged field holds doubles, Vec3s, per-wall arrays or counts");
  static constexpr SeriesShape shape = SeriesShape::scalar;
  static constexpr bool counts = true;
};
template <> struct LoggedElement<double> {
  static constexpr SeriesShape shape = SeriesShape::scalar;
  static constexpr bool counts = false;
};
template <> struct LoggedElement<Vec3> {
  static constexpr SeriesShape shape = SeriesShape::vector;
  static constexpr bool counts = false;
};
template <class T> struct LoggedElement<std::array<T, wall_part_count>> {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, std::uint32_t>, "a per-wall field of values or counts");
  static constexpr SeriesShape shape = SeriesShape::per_wall;
  static constexpr bool counts = std::is_same_v<T, std::uint32_t>;
};

// The log's precision for a series of a unit (0: none): a heat variant's J its own.
double precision_for(const LogHeader& h, const std::string& name, const std::string& unit) {
  if (unit == "K") return h.temperature_precision_k;
  if (unit == "s") return h.wall_contact_time_precision_s;
  if (unit != "J") return 0;
  const std::ptrdiff_t v = h.heat_variant_index(variant_of(name));
  return v >= 0 ? h.heat_variants[static_cast<std::size_t>(v)].wall_heat_precision_j : h.wall_heat_precision_j;
}

// A lone run's field in bead-id order, as bytes of its elements (doubles, or uint32 counts),
// contiguous: placed straight into the bytes, without a copy between (a decomposed run's frames
// go by slabs instead: write_by_slabs).
template <class T>
void gather_bytes(const BeadState& beads, DomainLink* link, const std::vector<T>& field,
                  std::vector<unsigned char>& bytes) {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, std::uint32_t>) {
    std::vector<T> ordered;
    in_id_order(beads, link, field, ordered);
    const std::vector<std::uint32_t> counts(ordered.begin(), ordered.end());
    bytes.resize(counts.size() * sizeof(std::uint32_t));
    if (!counts.empty()) std::memcpy(bytes.data(), counts.data(), bytes.size());
  } else {
    in_id_order_bytes(beads, link, field, bytes);
  }
}

} // namespace

std::vector<BeadSeries> logged_series(const BeadState& p, const LogHeader& h) {
  std::vector<BeadSeries> out;
  for_each_logged(p, h.write_velocities, [&](const char* name, const auto& v, const char* unit) {
    using Element = LoggedElement<std::decay_t<decltype(v[0])>>;
    out.push_back({name, Element::counts, Element::shape, unit, Element::counts ? 0.0 : precision_for(h, name, unit)});
  });
  return out;
}

namespace {

// A field as the log takes it: its values' bytes (doubles, or uint32 counts: a whole-number field
// of another type converted into `counts`) and their size a bead.
template <class T> std::pair<const void*, std::size_t> logged_bytes(const std::vector<T>& v, std::size_t owned, std::vector<std::uint32_t>& counts) {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, std::uint32_t>) {
    counts.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(owned));
    return {counts.data(), sizeof(std::uint32_t)};
  } else {
    return {v.data(), sizeof(T)};
  }
}

// One encoded chunk on its way to rank 0: where it goes, then its bytes.
struct ChunkPiece {
  std::uint64_t d = 0, slab = 0, part = 0;
  EncodedChunk chunk;
};
std::string to_piece(const ChunkPiece& c) {
  std::string out(3 * sizeof(std::uint64_t) + sizeof(std::uint32_t), '\0');
  std::memcpy(&out[0], &c.d, 8), std::memcpy(&out[8], &c.slab, 8), std::memcpy(&out[16], &c.part, 8);
  std::memcpy(&out[24], &c.chunk.filter_mask, 4);
  return out + c.chunk.bytes;
}
ChunkPiece from_piece(const std::string& piece) {
  ChunkPiece c;
  if (piece.size() < 28) throw std::runtime_error("a frame chunk from another rank is cut short");
  std::memcpy(&c.d, &piece[0], 8), std::memcpy(&c.slab, &piece[8], 8), std::memcpy(&c.part, &piece[16], 8);
  std::memcpy(&c.chunk.filter_mask, &piece[24], 4);
  c.chunk.bytes = piece.substr(28);
  return c;
}

} // namespace

// Each field to its slabs' ranks, every rank's chunks of it encoded there (at the same time on
// every rank), then every chunk to rank 0, one at a time, and stored as it is.
void FrameOutput::write_by_slabs(LogGroup group, const BeadState& p, DomainLink& link) {
  if (layout_.beads == 0) layout_ = FrameChunkLayout::from_bytes(link.broadcast_bytes(log_ ? log_->chunk_layout().to_bytes() : std::string()));
  // Made for each frame: its memory file, which grows as chunks are rewritten, goes with it.
  ChunkEncoder encoder(layout_);
  if (log_)
    log_->begin_frame(group);
  const auto& datasets = layout_.group(group);
  const std::size_t rank = static_cast<std::size_t>(link.rank()), ranks = static_cast<std::size_t>(link.ranks());
  std::vector<ChunkPiece> mine;
  std::vector<bool> written(datasets.size(), false);
  std::vector<unsigned char> slabs;
  auto encode = [&](const std::string& name, const void* values, std::size_t bytes_per_bead) {
    std::size_t d = 0;
    while (d < datasets.size() && datasets[d].name != name) ++d;
    if (d == datasets.size()) throw InputError((log_ ? log_->path() : source_) + ": the log has no series '" + name + "' for this run's frames");
    const std::size_t element = datasets[d].counts ? sizeof(std::uint32_t) : sizeof(double);
    if (bytes_per_bead != bead_width(datasets[d]) * element) throw std::logic_error("frame field " + name + ": not the log's shape");
    link.to_slabs(p.id, p.owned, values, bytes_per_bead, layout_.slab_beads, layout_.beads, slabs);
    std::size_t at = 0;
    for (std::size_t s = rank; s < layout_.slabs(); s += ranks) {
      const std::size_t n = layout_.beads_in(s);
      for (std::size_t part = 0; part < chunks_per_slab(datasets[d]); ++part) {
        EncodedChunk c = encoder.encode(group, d, part, slabs.data() + at, n);
        if (log_) log_->write_chunk(group, d, s, part, c); // rank 0's own, stored at once
        else mine.push_back({d, s, part, std::move(c)});
      }
      at += n * bytes_per_bead;
    }
    written[d] = true;
  };
  encode("position", p.position.data(), sizeof(Vec3));
  if (group == LogGroup::run) {
    std::vector<std::uint32_t> counts;
    for_each_logged(p, velocities_, [&](const char* name, const auto& v, const char*) {
      const auto [bytes, size] = logged_bytes(v, p.owned, counts);
      encode(name, bytes, size);
    });
  }
  slabs = {};
  if (log_)
    for (std::size_t d = 0; d < written.size(); ++d)
      if (!written[d]) throw InputError(log_->path() + ": this run's frames have no field for the log's series '" + datasets[d].name + "'");
  std::size_t next = 0;
  link.pieces_to_rank0([&](std::string& piece) { return next < mine.size() && (piece = to_piece(mine[next]), mine[next++] = {}, true); },
                       [&](int, const std::string& piece) {
                         const ChunkPiece c = from_piece(piece);
                         log_->write_chunk(group, c.d, c.slab, c.part, c.chunk);
                       });
}

// A lone run's frame: each field in bead-id order, as the log takes it, into `f`.
void FrameOutput::write_bead_values(LogGroup group, const BeadState& p, DomainLink* link,
                                    FrameView& f) {
  in_id_order(p, link, p.position, position_);
  f.position = position_.empty() ? nullptr : position_.data()->data();
  if (group == LogGroup::run) {
    // Each field into the log's slot of its name (a reopened log lists its series in its own order).
    const std::vector<BeadSeries>* listed = log_ ? &log_->bead_series() : nullptr;
    std::size_t k = 0;
    for_each_logged(p, velocities_, [&](const char* name, const auto& v, const char*) {
      if (series_.size() <= k) series_.emplace_back();
      gather_bytes(p, link, v, series_[k]);
      std::size_t slot = k;
      if (listed) {
        slot = 0;
        while (slot < listed->size() && (*listed)[slot].name != name) ++slot;
        if (slot == listed->size()) throw InputError(log_->path() + ": the log has no series '" + name + "' for this run's frames");
      }
      if (f.bead_values.size() <= slot) f.bead_values.resize(slot + 1, nullptr);
      f.bead_values[slot] = series_[k].data();
      ++k;
    });
  }
}

FrameObservables observe(const Simulation& sim, double time) {
  FrameObservables o;
  o.step = sim.step_count();
  o.time_s = time;
  o.clock_s = sim.time();
  o.drum_angle_rad = sim.drum_angle();
  o.kinetic_energy_j = kinetic_energy(sim);
  o.contacts = static_cast<std::int64_t>(total_contacts(sim));
  for (std::size_t c = 0; c < sim.heat_channels().size(); ++c) { // collective calls, on every rank
    const auto q = total_wall_heat(sim, c);
    o.heat.push_back({mean_temperature(sim, c), std::vector<double>(q.begin(), q.end()),
                      energy_residual(sim, c)});
  }
  o.escaped_id = escaped_bead_id(sim);
  if (o.escaped_id >= 0)
    if (const auto b = escaped_bead(sim);
        b >= 0 && sim.beads().id[static_cast<std::size_t>(b)] == o.escaped_id)
      o.escaped_here = true, o.escaped_position = sim.beads().position[static_cast<std::size_t>(b)];
  return o;
}

void FrameOutput::write(LogGroup group, const BeadState& p, DomainLink* link,
                        const FrameObservables& o) {
  FrameView f;
  f.step = o.step;
  f.time_s = o.time_s;
  f.drum_angle_rad = o.drum_angle_rad;
  const bool by_slabs = link && link->ranks() > 1;
  if (by_slabs)
    write_by_slabs(group, p, *link);
  else
    write_bead_values(group, p, link, f);
  f.kinetic_energy_j = o.kinetic_energy_j;
  f.mean_temperature_k = o.heat.front().mean_temperature_k;
  f.wall_heat_j = o.heat.front().wall_heat_j;
  f.contacts = o.contacts;
  f.energy_residual_j = o.heat.front().energy_residual_j;
  f.heat_variants.assign(o.heat.begin() + 1, o.heat.end());
  if (log_ && by_slabs) log_->end_frame(group, f);
  else if (log_) log_->append(group, f);
  // The whole bed's fields are not kept between frames.
  position_ = {};
  series_.clear();
  if (o.escaped_id >= 0) {
    std::ostringstream s;
    s << source_ << ": bead " << o.escaped_id << " left the drum at t = " << o.clock_s << " s";
    if (o.escaped_here)
      s << " (position " << o.escaped_position.x() << ", " << o.escaped_position.y() << ", "
        << o.escaped_position.z() << " m)";
    s << "; the run is stopped (time step too large for the case?)";
    throw InputError(s.str());
  }
}

void Progress::update(double done, std::int64_t steps) {
  if (!line_.due()) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = static_cast<double>(steps - steps0_) / std::max(elapsed, 1e-9);
  const double left = done > done0_ ? elapsed * (total_ - done) / (done - done0_) : 0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s t = %.3f s (%.1f %%), %.0f steps/s, %.0f s left", phase_, done,
                100 * done / std::max(total_, 1e-30), rate, left);
  line_.show(buf);
}

namespace {
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }
} // namespace

void catch_stop_signals() {
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  // A closed pipe (tumble-sim ... | head) or a closed terminal stops the run as a signal does:
  // a checkpoint, then the line; the run can be resumed.
  std::signal(SIGPIPE, on_stop_signal);
  std::signal(SIGHUP, on_stop_signal);
}
int stop_signal_caught() { return static_cast<int>(stop_signal); }

} // namespace tumble
