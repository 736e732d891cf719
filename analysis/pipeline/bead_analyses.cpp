#include "pipeline/bead_analyses.h"

#include <cmath>
#include <fstream>
#include <iomanip>

#include "common/error.h"
#include "common/text_escape.h"
#include "pipeline/heat_variant_tables.h"
#include "pipeline/memory_estimate.h"
#include "common/output_path.h"
#include "selection/common_parse.h"
#include "log/log_reader.h"
#include "selection/population_rules.h"
#include "tumble/version.h"
#include "common/units.h"

namespace tumble {
namespace {

void header_comments(std::ostream& out, const BeadAnalyses& a) {
  out << "# tumble-analyze " << version_string << "\n# log " << a.log << "\n";
  for (std::size_t p = 0; p < a.population_names.size(); ++p)
    out << "#   population " << a.population_names[p] << ": " << a.population_rules[p] << "\n";
}

} // namespace

std::vector<std::string> bead_analysis_population_names(const std::string& path, const AnalysisOptions& o) {
  const LogReader log = open_for_heat(path, "");
  std::vector<std::string> names;
  for (const auto& p : select_populations(o.populations, log.header(), log.path())) names.push_back(p.name);
  return names;
}

namespace {

// The request checked against the log before the work.
void check_request(const LogReader& log, const BeadAnalysisRequest& req) {
  if (req.bead_stats && !log.has_wall_exposure())
    throw InputError("--bead-stats: " + log.path() + " has no wall exposure (a log of format 1.0, written before tumble logged it); "
                     "rerun its case");
  if (req.radial_profile && !(req.radial_bin_m > 0 && std::isfinite(req.radial_bin_m)))
    throw InputError("--radial-bin: must be a positive length");
  if (req.radial_profile && 2 * log.header().drum.inner_radius_m / req.radial_bin_m > 100000)
    throw InputError("--radial-bin: " + std::to_string(req.radial_bin_m) + " m gives more than 100000 bins across the drum");
}

// The results asked for, empty: the wall exposure's heated parts, the field map's grid.
void start_results(BeadAnalyses& a, const LogReader& log, const AnalysisOptions& o, const BeadAnalysisRequest& req, ExposureSetup& setup) {
  const LogHeader& h = log.header();
  if (req.bead_stats) {
    setup = exposure_setup(h);
    a.bead_stats.emplace();
    for (std::size_t p = 0; p < h.wall_names.size(); ++p)
      if (setup.heated_part[p]) a.bead_stats->heated_parts.push_back(h.wall_names[p]);
    a.bead_stats->heated_parts_from_case = setup.heated_parts_from_case;
    for (double mc : setup.bead_thermal_mass) a.bead_stats->heat_capacity_known = a.bead_stats->heat_capacity_known && std::isfinite(mc);
  }
  if (req.radial_profile) a.radial.emplace();
  if (req.field_map) {
    FieldMapResult m;
    m.grid = ControlVolumes::parse(o.grid, o.grid_frame, o.grid_box, h.drum);
    if (!m.grid.cross_section())
      throw InputError("--field-map: the grid " + o.grid + " has cells in depth; a map needs cross-section cells (no Z division)");
    m.drum = h.drum;
    check_analysis_memory(m.grid.cell_count(), a.members.size(), log.particle_count(), o.grid);
    m.map = FieldMap(m.grid.cell_count(), a.members.size(), o.min_beads);
    a.field_map = std::move(m);
  }
  if (req.position_response) {
    if (a.members.size() < 2)
      throw InputError("--position-response: " + log.path() + " has one population; the split compares two or more "
                       "(give --population rules)");
    PositionResponseResult r;
    r.grid = ControlVolumes::parse(o.grid, o.grid_frame, o.grid_box, h.drum);
    r.min_beads = o.min_beads;
    check_analysis_memory(r.grid.cell_count(), a.members.size(), log.particle_count(), o.grid);
    a.position_response = std::move(r);
  }
}

// One frame's wall exposure per population.
void add_exposure_frame(BeadAnalyses& a, const LogReader& log, const ExposureSetup& setup, std::size_t f, const std::vector<float>& temp) {
  std::vector<float> contact_time, wall_heat;
  std::vector<std::uint32_t> episodes;
  log.read_wall_contact_time(f, contact_time);
  log.read_wall_contact_episodes(f, episodes);
  log.read_wall_heat_received(f, wall_heat);
  BeadExposure beads = bead_exposure(setup, contact_time, episodes, wall_heat, temp);
  BeadStatsResult::Frame row{f, log.times()[f], direct_wall_share(beads.heat_content, beads.wall_heat), {}};
  for (const auto& member : a.members) row.populations.push_back(exposure_row(beads, member));
  a.bead_stats->frames.push_back(std::move(row));
  a.bead_stats->last = std::move(beads);
}

} // namespace

BeadAnalyses run_bead_analyses(const std::string& path, const AnalysisOptions& o, const BeadAnalysisRequest& req,
                               const ProgressFn& progress) {
  const LogReader log = open_for_heat(path, o.heat_variant);
  const std::size_t n = log.particle_count();
  BeadAnalyses a;
  a.log = path;
  a.csv_digits = o.csv_digits;
  for (const auto& p : select_populations(o.populations, log.header(), log.path())) {
    a.population_names.push_back(p.name), a.population_rules.push_back(p.rule);
    a.members.push_back(p.member);
  }
  const auto frames = select_frames_every(o.frames, o.every, frames_held(log.frame_count(), o, 0), log.path());
  check_request(log, req);
  ExposureSetup setup;
  start_results(a, log, o, req, setup);
  RadialProfile window(req.radial_bin_m, 2 * log.header().drum.inner_radius_m, a.members.size());
  const auto angles = log.drum_angle();
  std::vector<float> xyz, temp;
  std::vector<int> cell(n);
  // The field map and the position/response split read the one grid of the options (--grid).
  const ControlVolumes* const grid = a.field_map ? &a.field_map->grid : a.position_response ? &a.position_response->grid : nullptr;
  std::size_t done = 0;
  for (std::size_t f : frames) {
    log.read_position(f, xyz);
    log.read_temperature(f, temp);
    const double t = log.times()[f];
    if (a.bead_stats) add_exposure_frame(a, log, setup, f, temp);
    if (a.radial) {
      if (req.radial_per_frame) window.clear();
      window.add_frame(xyz, temp, a.members);
      if (req.radial_per_frame) a.radial->profiles.push_back({f, f, t, t, window});
    }
    if (grid) { // each bead's cell, once for the analyses over the grid
      const double c = std::cos(angles[f]), s = std::sin(angles[f]);
      for (std::size_t i = 0; i < n; ++i) cell[i] = grid->cell_of(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], c, s);
    }
    if (a.field_map) a.field_map->map.add_frame(cell, temp, a.members);
    if (a.position_response)
      a.position_response->frames.push_back({f, t, position_response(cell, grid->cell_count(), a.members, temp, a.position_response->min_beads)});
    ++done;
    if (progress) progress(done, frames.size());
  }
  if (a.radial && !req.radial_per_frame)
    a.radial->profiles.push_back({frames.front(), frames.back(), log.times()[frames.front()], log.times()[frames.back()], window});
  if (a.field_map) {
    a.field_map->from_s = log.times()[frames.front()], a.field_map->to_s = log.times()[frames.back()];
    a.field_map->frames = frames.size();
  }
  return a;
}

void write_bead_stats_csv(std::ostream& out, const BeadAnalyses& a) {
  const BeadStatsResult& b = *a.bead_stats;
  header_comments(out, a);
  out << "# t_w: contact time with the heated walls (";
  for (std::size_t i = 0; i < b.heated_parts.size(); ++i) out << (i ? ", " : "") << b.heated_parts[i];
  out << (b.heated_parts_from_case ? ")" : "; the log's case does not say which walls are heated: all parts)")
      << "; n_w: wall-contact episodes; Q_w: heat from the walls; dT = T - T0; H = m c dT\n";
  out << "# mean and sd (N-1) per population; heat_from_beads = H - Q_w; wall_share = Q_w / H;"
         " r, rho: Pearson, Spearman of dT against t_w; slope: least-squares dT per second of t_w\n";
  out << "# direct_wall_share: sum max(0, min(H, Q_w)) / sum max(0, H) over the bed (docs/notation.md)\n";
  if (!b.heat_capacity_known) out << "# the log's case values lack a heat capacity: H and the heat columns are NaN\n";
  out << "frame,time_s,direct_wall_share";
  for (const auto& p : a.population_names)
    for (const char* col : {"count", "t_w_mean_s", "t_w_sd_s", "n_w_mean", "n_w_sd", "q_w_mean_j", "q_w_sd_j", "heat_content_j",
                            "wall_heat_j", "heat_from_beads_j", "wall_share", "pearson_r", "spearman_rho", "slope_k_per_s",
                            "intercept_k"})
      out << "," << csv_field(col + ("_" + p));
  out << "\n" << std::setprecision(a.csv_digits);
  for (const auto& f : b.frames) {
    out << f.frame << "," << f.time_s << "," << f.direct_wall_share;
    for (const auto& r : f.populations)
      out << "," << r.count << "," << r.contact_time_mean_s << "," << r.contact_time_sd_s << "," << r.episodes_mean << ","
          << r.episodes_sd << "," << r.wall_heat_mean_j << "," << r.wall_heat_sd_j << "," << r.heat_content_j << ","
          << r.wall_heat_j << "," << r.heat_from_beads_j << "," << r.wall_share << "," << r.pearson_r << "," << r.spearman_rho
          << "," << r.slope_k_per_s << "," << r.intercept_k;
    out << "\n";
  }
}

void write_bead_stats_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "bead statistics", [&](std::ostream& out) { write_bead_stats_csv(out, a); });
}

void write_radial_profile_csv(std::ostream& out, const BeadAnalyses& a) {
  header_comments(out, a);
  out << "# r: distance from the bed's centroid in the cross-section (per frame); counts pooled over the frames of each row's"
         " window; fraction_<pop> = n_pop / n in the bin\n";
  out << "first_frame,last_frame,from_s,to_s,r_from_m,r_to_m,beads_per_frame,t_mean_c";
  for (const auto& p : a.population_names) out << "," << csv_field("fraction_" + p) << "," << csv_field("t_mean_" + p + "_c");
  out << "\n" << std::setprecision(a.csv_digits);
  for (const auto& pr : a.radial->profiles) {
    const RadialProfile& rp = pr.profile;
    std::size_t last = 0; // leave out the empty bins beyond the bed
    for (std::size_t k = 0; k < rp.bins(); ++k)
      if (rp.beads_per_frame(k) > 0) last = k + 1;
    for (std::size_t k = 0; k < last; ++k) {
      out << pr.first_frame << "," << pr.last_frame << "," << pr.from_s << "," << pr.to_s << "," << k * rp.bin_m() << ","
          << (k + 1) * rp.bin_m() << "," << rp.beads_per_frame(k) << "," << rp.mean_temperature_k(k) - kelvin_offset;
      for (std::size_t p = 0; p < a.population_names.size(); ++p)
        out << "," << rp.fraction(p, k) << "," << rp.mean_temperature_k(p, k) - kelvin_offset;
      out << "\n";
    }
  }
}

void write_radial_profile_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "radial profile", [&](std::ostream& out) { write_radial_profile_csv(out, a); });
}

void write_field_map_csv(std::ostream& out, const BeadAnalyses& a) {
  const FieldMapResult& m = *a.field_map;
  header_comments(out, a);
  out << "# grid: " << m.grid.description() << "; pooled over " << m.frames << " frames, t = " << m.from_s << " .. " << m.to_s
      << " s; a cell without min-beads beads per frame on average has no value\n";
  out << "# shape: box x0 x1 y0 y1 (m) or sector r0 r1 theta0 theta1 (m, rad); fraction_<pop> = C'_pop (pooled n_pop / n)\n";
  out << "cell,shape,a0,a1,b0,b1,beads_per_frame,t_mean_c";
  for (const auto& p : a.population_names) out << "," << csv_field("fraction_" + p);
  out << "\n" << std::setprecision(a.csv_digits);
  for (std::size_t k = 0; k < m.map.cells(); ++k) {
    const CellShape s = m.grid.shape(k);
    out << k << "," << (s.sector ? "sector" : "box") << "," << s.a0 << "," << s.a1 << "," << s.b0 << "," << s.b1 << ","
        << m.map.beads_per_frame(k) << "," << m.map.mean_temperature_k(k) - kelvin_offset;
    for (std::size_t p = 0; p < a.population_names.size(); ++p) out << "," << m.map.fraction(p, k);
    out << "\n";
  }
}

void write_field_map_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "field map", [&](std::ostream& out) { write_field_map_csv(out, a); });
}

// The split per frame: the populations' parts, the first two populations' difference, the
// variance between them; each column's meaning in the header.
void write_position_response_csv(std::ostream& out, const BeadAnalyses& a) {
  const PositionResponseResult& r = *a.position_response;
  header_comments(out, a);
  const std::string& pa = a.population_names[0];
  const std::string& pb = a.population_names[1];
  out << "# grid: " << r.grid.description() << "; over the beads of the cells holding at least " << r.min_beads
      << " beads (beads_counted of them; t_mean and every term over those beads)\n"
      << "# position_P_k = sum_c (w_P,c - w_c) Tbar_c, response_P_k = sum_c w_P,c (Tbar_P,c - Tbar_c): their sum is "
         "t_mean_P - t_mean (indices/position_response.h)\n"
      << "# dt_" << pa << "_" << pb << "_k = t_mean_" << pa << " - t_mean_" << pb << " = position_" << pa << "_" << pb
      << "_k + response_" << pa << "_" << pb << "_k\n"
      << "# var_between_k2 = var_position_k2 + var_response_k2 + var_cross_k2 (sum_P W_P (Tbar_P - Tbar)^2, W_P = N_P / N)\n";
  out << "frame,time_s,cells_used,beads_counted,t_mean_c";
  for (const auto& p : a.population_names)
    for (const std::string& c : {"counted_" + p, "t_mean_" + p + "_c", "position_" + p + "_k", "response_" + p + "_k"}) out << "," << csv_field(c);
  for (const char* c : {"dt_", "position_", "response_"}) out << "," << csv_field(c + pa + "_" + pb + "_k");
  out << ",var_between_k2,var_position_k2,var_response_k2,var_cross_k2\n" << std::setprecision(a.csv_digits);
  for (const auto& f : r.frames) {
    const PositionResponse& s = f.split;
    out << f.frame << "," << f.time_s << "," << s.cells_used << "," << s.beads_counted << "," << s.t_mean_k - kelvin_offset;
    for (const auto& p : s.populations)
      out << "," << p.counted << "," << p.t_mean_k - kelvin_offset << "," << p.position_k << "," << p.response_k;
    const auto& A = s.populations[0];
    const auto& B = s.populations[1];
    out << "," << A.deviation_k - B.deviation_k << "," << A.position_k - B.position_k << "," << A.response_k - B.response_k;
    out << "," << s.var_between_k2 << "," << s.var_position_k2 << "," << s.var_response_k2 << "," << s.var_cross_k2 << "\n";
  }
}

void write_position_response_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "position/response split", [&](std::ostream& out) { write_position_response_csv(out, a); });
}

} // namespace tumble
