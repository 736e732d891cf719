#include "pipeline/bead_analyses.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/error.h"
#include "common/output_path.h"
#include "common/text_escape.h"
#include "common/units.h"
#include "log/log_reader.h"
#include "pipeline/frame_loop.h"
#include "pipeline/heat_variant_tables.h"
#include "pipeline/memory_estimate.h"
#include "selection/common_parse.h"
#include "selection/population_rules.h"
#include "tumble/version.h"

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
void add_exposure_frame(BeadAnalyses& a, const ExposureSetup& setup, const LoggedFrame& frame) {
  BeadExposure beads = bead_exposure(setup, frame.wall_contact_time, frame.wall_contact_episodes,
                                     frame.wall_heat_received, frame.temperature);
  BeadStatsResult::Frame row{
      frame.frame, frame.time_s, direct_wall_share(beads.heat_content, beads.wall_heat), {}};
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
  std::vector<int> cell(n);
  // The field map and the position/response split read the one grid of the options (--grid).
  const ControlVolumes* const grid = a.field_map ? &a.field_map->grid : a.position_response ? &a.position_response->grid : nullptr;
  std::size_t done = 0;
  for_each_frame(log, frames, {a.bead_stats.has_value(), a.bead_stats.has_value()},
                 [&](const LoggedFrame& frame) {
                   const std::vector<float>&xyz = frame.position, &temp = frame.temperature;
                   const std::size_t f = frame.frame;
                   const double t = frame.time_s;
                   if (a.bead_stats)
                     add_exposure_frame(a, setup, frame);
                   if (a.radial) {
                     if (req.radial_per_frame)
                       window.clear();
                     window.add_frame(xyz, temp, a.members);
                     if (req.radial_per_frame)
                       a.radial->profiles.push_back({f, f, t, t, window});
                   }
                   if (grid) { // each bead's cell, once for the analyses over the grid
                     const double c = std::cos(frame.drum_angle_rad),
                                  s = std::sin(frame.drum_angle_rad);
                     for (std::size_t i = 0; i < n; ++i)
                       cell[i] = grid->cell_of(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], c, s);
                   }
                   if (a.field_map)
                     a.field_map->map.add_frame(cell, temp, a.members);
                   if (a.position_response)
                     a.position_response->frames.push_back(
                         {f, t,
                          position_response(cell, grid->cell_count(), a.members, temp,
                                            a.position_response->min_beads)});
                   ++done;
                   if (progress)
                     progress(done, frames.size());
                 });
  if (a.radial && !req.radial_per_frame)
    a.radial->profiles.push_back({frames.front(), frames.back(), log.times()[frames.front()], log.times()[frames.back()], window});
  if (a.field_map) {
    a.field_map->from_s = log.times()[frames.front()], a.field_map->to_s = log.times()[frames.back()];
    a.field_map->frames = frames.size();
  }
  return a;
}

namespace {
constexpr ColumnRole mech = ColumnRole::mechanical, heat = ColumnRole::thermal;

std::string comments_of(const BeadAnalyses& a, const std::string& more) {
  std::ostringstream out;
  header_comments(out, a);
  return out.str() + more;
}
} // namespace

ResultTable bead_stats_table(const BeadAnalyses& a) {
  const BeadStatsResult& b = *a.bead_stats;
  std::ostringstream c;
  c << "# t_w: contact time with the heated walls (";
  for (std::size_t i = 0; i < b.heated_parts.size(); ++i)
    c << (i ? ", " : "") << b.heated_parts[i];
  c << (b.heated_parts_from_case
            ? ")"
            : "; the log's case does not say which walls are heated: all parts)")
    << "; n_w: wall-contact episodes; Q_w: heat from the walls; dT = T - T0; H = m c dT\n";
  c << "# mean and sd (N-1) per population; heat_from_beads = H - Q_w; wall_share = Q_w / H;"
       " r, rho: Pearson, Spearman of dT against t_w; slope: least-squares dT per second of t_w\n";
  c << "# direct_wall_share: sum max(0, min(H, Q_w)) / sum max(0, H) over the bed "
       "(docs/notation.md)\n";
  if (!b.heat_capacity_known)
    c << "# the log's case values lack a heat capacity: H and the heat columns are NaN\n";
  ResultTable t;
  t.comments = comments_of(a, c.str());
  BeadStatsResult::Frame blank{};
  blank.populations.assign(a.population_names.size(), ExposureRow{});
  add_rows(t, b.frames, blank, [&](TableRow& row, const BeadStatsResult::Frame& f) {
    row.count("frame", static_cast<double>(f.frame))
        .number("time_s", "s", f.time_s, mech)
        .number("direct_wall_share", "1", f.direct_wall_share, heat);
    for (std::size_t p = 0; p < a.population_names.size(); ++p) {
      const ExposureRow& r = f.populations[p];
      const std::string of = "_" + a.population_names[p];
      row.count("count" + of, static_cast<double>(r.count))
          .number("t_w_mean_s" + of, "s", r.t_w_mean_s, mech)
          .number("t_w_sd_s" + of, "s", r.t_w_sd_s, mech)
          .number("n_w_mean" + of, "1", r.n_w_mean, mech)
          .number("n_w_sd" + of, "1", r.n_w_sd, mech)
          .number("q_w_mean_j" + of, "J", r.q_w_mean_j, heat)
          .number("q_w_sd_j" + of, "J", r.q_w_sd_j, heat)
          .number("heat_content_j" + of, "J", r.heat_content_j, heat)
          .number("wall_heat_j" + of, "J", r.wall_heat_j, heat)
          .number("heat_from_beads_j" + of, "J", r.heat_from_beads_j, heat)
          .number("wall_share" + of, "1", r.wall_share, heat)
          .number("pearson_r" + of, "1", r.pearson_r, heat)
          .number("spearman_rho" + of, "1", r.spearman_rho, heat)
          .number("slope_k_per_s" + of, "K/s", r.slope_k_per_s, heat)
          .number("intercept_k" + of, "K", r.intercept_k, heat);
    }
  });
  return t;
}

void write_bead_stats_csv(std::ostream& out, const BeadAnalyses& a) {
  write_csv(out, bead_stats_table(a), a.csv_digits);
}

void write_bead_stats_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "bead statistics", [&](std::ostream& out) { write_bead_stats_csv(out, a); });
}

ResultTable radial_profile_table(const BeadAnalyses& a) {
  ResultTable t;
  t.comments = comments_of(a, "# r: distance from the bed's centroid in the cross-section (per "
                              "frame); counts pooled over the frames of"
                              " each row's window; fraction_<pop> = n_pop / n in the bin\n");
  struct Bin {
    const RadialResult::Profile* profile;
    std::size_t k;
  };
  std::vector<Bin> bins;
  for (const auto& pr : a.radial->profiles) {
    std::size_t last = 0; // leave out the empty bins beyond the bed
    for (std::size_t k = 0; k < pr.profile.bins(); ++k)
      if (pr.profile.beads_per_frame(k) > 0)
        last = k + 1;
    for (std::size_t k = 0; k < last; ++k)
      bins.push_back({&pr, k});
  }
  const RadialResult::Profile none{0, 0, 0, 0, RadialProfile(1.0, 1.0, a.population_names.size())};
  add_rows(t, bins, Bin{&none, 0}, [&](TableRow& row, const Bin& b) {
    const RadialResult::Profile& pr = *b.profile;
    const RadialProfile& rp = pr.profile;
    row.count("first_frame", static_cast<double>(pr.first_frame))
        .count("last_frame", static_cast<double>(pr.last_frame));
    row.number("from_s", "s", pr.from_s, mech).number("to_s", "s", pr.to_s, mech);
    row.number("r_from_m", "m", static_cast<double>(b.k) * rp.bin_m(), mech)
        .number("r_to_m", "m", static_cast<double>(b.k + 1) * rp.bin_m(), mech);
    row.number("beads_per_frame", "1", rp.beads_per_frame(b.k), mech);
    row.number("t_mean_c", "C", rp.mean_temperature_k(b.k) - kelvin_offset, heat);
    for (std::size_t p = 0; p < a.population_names.size(); ++p)
      row.number("fraction_" + a.population_names[p], "1", rp.fraction(p, b.k), mech)
          .number("t_mean_" + a.population_names[p] + "_c", "C",
                  rp.mean_temperature_k(p, b.k) - kelvin_offset, heat);
  });
  return t;
}

void write_radial_profile_csv(std::ostream& out, const BeadAnalyses& a) {
  write_csv(out, radial_profile_table(a), a.csv_digits);
}

void write_radial_profile_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "radial profile", [&](std::ostream& out) { write_radial_profile_csv(out, a); });
}

ResultTable field_map_table(const BeadAnalyses& a) {
  const FieldMapResult& m = *a.field_map;
  std::ostringstream c;
  c << "# grid: " << m.grid.description() << "; pooled over " << m.frames
    << " frames, t = " << m.from_s << " .. " << m.to_s
    << " s; a cell without min-beads beads per frame on average has no value\n";
  c << "# shape: box x0 x1 y0 y1 (m) or sector r0 r1 theta0 theta1 (m, rad); fraction_<pop> = "
       "C'_pop (pooled n_pop / n)\n";
  ResultTable t;
  t.comments = comments_of(a, c.str());
  std::vector<std::size_t> cells(m.map.cells());
  for (std::size_t k = 0; k < cells.size(); ++k)
    cells[k] = k;
  add_rows(t, cells, std::size_t{0}, [&](TableRow& row, std::size_t k) {
    const bool held = k < m.map.cells(); // (a grid has cells: the blank row only names the columns)
    const double nan = std::nan("");
    const CellShape s = held ? m.grid.shape(k) : CellShape{};
    row.count("cell", static_cast<double>(k)).text("shape", s.sector ? "sector" : "box");
    row.number("a0", "", s.a0, mech)
        .number("a1", "", s.a1, mech)
        .number("b0", "", s.b0, mech)
        .number("b1", "", s.b1, mech);
    row.number("beads_per_frame", "1", held ? m.map.beads_per_frame(k) : nan, mech)
        .number("t_mean_c", "C", held ? m.map.mean_temperature_k(k) - kelvin_offset : nan, heat);
    for (std::size_t p = 0; p < a.population_names.size(); ++p)
      row.number("fraction_" + a.population_names[p], "1", held ? m.map.fraction(p, k) : nan, mech);
  });
  return t;
}

void write_field_map_csv(std::ostream& out, const BeadAnalyses& a) {
  write_csv(out, field_map_table(a), a.csv_digits);
}

void write_field_map_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "field map", [&](std::ostream& out) { write_field_map_csv(out, a); });
}

// The split per frame: the populations' parts, the first two populations' difference, the
// variance between them; each column's meaning in the header.
ResultTable position_response_table(const BeadAnalyses& a) {
  const PositionResponseResult& r = *a.position_response;
  const std::string& pa = a.population_names[0];
  const std::string& pb = a.population_names[1];
  std::ostringstream c;
  c << "# grid: " << r.grid.description() << "; over the beads of the cells holding at least "
    << r.min_beads << " beads (beads_counted of them; t_mean and every term over those beads)\n"
    << "# position_P_k = sum_c (w_P,c - w_c) Tbar_c, response_P_k = sum_c w_P,c (Tbar_P,c - "
       "Tbar_c): their sum is "
       "t_mean_P - t_mean (indices/position_response.h)\n"
    << "# dt_" << pa << "_" << pb << "_k = t_mean_" << pa << " - t_mean_" << pb << " = position_"
    << pa << "_" << pb << "_k + response_" << pa << "_" << pb << "_k\n"
    << "# var_between_k2 = var_position_k2 + var_response_k2 + var_cross_k2 (sum_P W_P (Tbar_P - "
       "Tbar)^2, W_P = N_P / N)\n";
  ResultTable t;
  t.comments = comments_of(a, c.str());
  PositionResponseResult::Frame blank{};
  blank.split.populations.assign(a.population_names.size(), PositionResponse::Population{});
  add_rows(t, r.frames, blank, [&](TableRow& row, const PositionResponseResult::Frame& f) {
    const PositionResponse& s = f.split;
    row.count("frame", static_cast<double>(f.frame)).number("time_s", "s", f.time_s, mech);
    row.count("cells_used", static_cast<double>(s.cells_used))
        .count("beads_counted", static_cast<double>(s.beads_counted));
    row.number("t_mean_c", "C", s.t_mean_k - kelvin_offset, heat);
    for (std::size_t p = 0; p < a.population_names.size(); ++p) {
      const PositionResponse::Population& q = s.populations[p];
      const std::string& n = a.population_names[p];
      row.count("counted_" + n, static_cast<double>(q.counted))
          .number("t_mean_" + n + "_c", "C", q.t_mean_k - kelvin_offset, heat)
          .number("position_" + n + "_k", "K", q.position_k, heat)
          .number("response_" + n + "_k", "K", q.response_k, heat);
    }
    const auto& A = s.populations[0];
    const auto& B = s.populations[1];
    row.number("dt_" + pa + "_" + pb + "_k", "K", A.deviation_k - B.deviation_k, heat)
        .number("position_" + pa + "_" + pb + "_k", "K", A.position_k - B.position_k, heat)
        .number("response_" + pa + "_" + pb + "_k", "K", A.response_k - B.response_k, heat);
    row.number("var_between_k2", "K2", s.var_between_k2, heat)
        .number("var_position_k2", "K2", s.var_position_k2, heat)
        .number("var_response_k2", "K2", s.var_response_k2, heat)
        .number("var_cross_k2", "K2", s.var_cross_k2, heat);
  });
  return t;
}

void write_position_response_csv(std::ostream& out, const BeadAnalyses& a) {
  write_csv(out, position_response_table(a), a.csv_digits);
}

void write_position_response_csv(const std::string& path, const BeadAnalyses& a) {
  write_text_file(path, "position/response split", [&](std::ostream& out) { write_position_response_csv(out, a); });
}

} // namespace tumble
