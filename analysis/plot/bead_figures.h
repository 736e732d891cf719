#pragma once
// Figures of the per-bead analyses, headless (OSMesa under VTK, as every figure here):
//   the temperature rise against wall-contact time as a 2-D histogram per population with its
//   least-squares line; the radial profile (fractions and temperatures against distance from
//   the bed's centroid); field maps (cells colored by C'_pop or mean temperature over the
//   drum's outline, a color bar beside them).
#include <string>
#include <vector>

#include "pipeline/bead_analyses.h"

namespace tumble {

// PATH: one panel per population, the last frame analysed.
void write_exposure_histogram(const std::string& path, const BeadAnalyses& a);
// PATH: number fraction of each population and mean temperature against r.
void write_radial_figure(const std::string& path, const BeadAnalyses& a);
// The map images' paths for a prefix: PREFIX-fraction-<pop>.png for each population, then
// PREFIX-temperature.png.
std::vector<std::string> field_map_paths(const std::string& prefix, const std::vector<std::string>& population_names);
void write_field_maps(const std::string& prefix, const BeadAnalyses& a);

} // namespace tumble
