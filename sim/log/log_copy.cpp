#include "log/log_copy.h"

#include <cstdint>
#include <utility>
#include <vector>

#include "log/frame_chunks.h"

namespace tumble {
namespace {

// One frame at a time, its per-bead values as stored chunks or decoded values.
class FrameCopier {
public:
  FrameCopier(const LogReader& from, LogWriter& to, FrameCopy how)
      : from_(from), to_(to), layout_(to.chunk_layout()),
        as_stored_(how == FrameCopy::as_stored && same_encoding(from.chunk_layout(), layout_)),
        values_(from.header().bead_series.size()), counts_(values_.size()) {}

  bool as_stored() const { return as_stored_; }

  // Frame k of group g, its step, time and observables in `f`.
  void copy(LogGroup g, std::size_t k, FrameView f) {
    if (as_stored_) {
      to_.begin_frame(g);
      const auto& datasets = layout_.group(g);
      for (std::size_t d = 0; d < datasets.size(); ++d)
        for (std::size_t slab = 0; slab < layout_.slabs(); ++slab)
          for (std::size_t part = 0; part < chunks_per_slab(datasets[d]); ++part)
            to_.write_chunk(g, d, slab, part, from_.read_chunk(g, d, k, slab, part));
      return to_.end_frame(g, f);
    }
    from_.read_position(k, buf_, g), widen(buf_, position_);
    f.position = position_.data();
    const std::vector<BeadSeries>& series = from_.header().bead_series;
    for (std::size_t s = 0; g == LogGroup::run && s < series.size(); ++s) {
      if (series[s].counts) from_.read_series_counts(s, k, counts_[s]), f.bead_values.push_back(counts_[s].data());
      else from_.read_series(s, k, buf_), widen(buf_, values_[s]), f.bead_values.push_back(values_[s].data());
    }
    to_.append(g, f);
  }

private:
  static void widen(const std::vector<float>& f, std::vector<double>& d) { d.assign(f.begin(), f.end()); }
  const LogReader& from_;
  LogWriter& to_;
  const FrameChunkLayout layout_;
  const bool as_stored_;
  std::vector<float> buf_;
  std::vector<double> position_;
  std::vector<std::vector<double>> values_;
  std::vector<std::vector<std::uint32_t>> counts_;
};

} // namespace

bool copy_frames(LogReader& from, LogWriter& to, std::size_t run_frames, FrameCopy how) {
  from.select_heat_variant("");
  FrameCopier copier(from, to, how);
  for (std::size_t k = 0; k < from.frame_count(LogGroup::settling); ++k) {
    FrameView f;
    f.step = from.steps(LogGroup::settling)[k], f.time_s = from.times(LogGroup::settling)[k];
    copier.copy(LogGroup::settling, k, std::move(f));
  }
  const auto angle = from.drum_angle(), ke = from.kinetic_energy(), mt = from.mean_temperature(), res = from.energy_residual();
  const auto contacts = from.contacts();
  const auto heat = from.wall_heat();
  // Each heat variant's observables (the reader's view of that variant, then the run's again).
  struct VariantObservables {
    std::vector<double> mean_temperature, energy_residual;
    std::vector<std::vector<double>> wall_heat;
  };
  std::vector<VariantObservables> variants;
  for (const HeatVariantInfo& v : from.header().heat_variants) {
    from.select_heat_variant(v.name);
    variants.push_back({from.mean_temperature(), from.energy_residual(), from.wall_heat()});
    from.select_heat_variant("");
  }
  for (std::size_t k = 0; k < run_frames; ++k) {
    FrameView f;
    f.step = from.steps()[k], f.time_s = from.times()[k], f.drum_angle_rad = angle[k];
    f.kinetic_energy_j = ke[k], f.mean_temperature_k = mt[k], f.wall_heat_j = heat[k];
    f.contacts = contacts[k], f.energy_residual_j = res[k];
    for (const VariantObservables& v : variants) f.heat_variants.push_back({v.mean_temperature[k], v.wall_heat[k], v.energy_residual[k]});
    copier.copy(LogGroup::run, k, std::move(f));
  }
  return copier.as_stored();
}

} // namespace tumble
