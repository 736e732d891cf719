#include "pipeline/analyze_logs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/output_path.h"
#include "common/text_escape.h"
#include "common/units.h"
#include "grid/control_volumes.h"
#include "indices/segregation_indices.h"
#include "log/log_reader.h"
#include "pipeline/frame_loop.h"
#include "pipeline/heat_variant_tables.h"
#include "pipeline/memory_estimate.h"
#include "selection/common_parse.h"
#include "selection/population_rules.h"
#include "tumble/version.h"

namespace tumble {
namespace {

// A log to analyse and the frames chosen.
struct Plan {
  LogReader reader;
  std::vector<std::size_t> frames;
};

// Several logs: the populations are the same in each (the species of all of them, or the
// rules), and may be empty in some; a rule that selects no bead in any log is an error.
std::vector<std::string> species_of_all(const std::vector<Plan>& plans, const AnalysisOptions& o) {
  std::vector<std::string> all_species;
  for (const auto& plan : plans)
    for (const auto& sp : plan.reader.header().species)
      if (std::find(all_species.begin(), all_species.end(), sp.name) == all_species.end()) all_species.push_back(sp.name);
  if (plans.size() < 2) return all_species;
  std::vector<std::size_t> total_members;
  for (const auto& plan : plans) {
    const auto pops = select_populations(o.populations, plan.reader.header(), plan.reader.path(), true, all_species);
    total_members.resize(pops.size(), 0);
    for (std::size_t p = 0; p < pops.size(); ++p) total_members[p] += pops[p].count;
  }
  for (std::size_t p = 0; p < total_members.size(); ++p)
    if (total_members[p] == 0) throw InputError("--population " + o.populations.at(p) + ": selects no beads in any of the logs");
  return all_species;
}

// One log's frames, one row each: the beads binned into the grid's cells, then MSI, TSI and TSI'
// per population (paper eqs. 6-8) and the variance split within and between populations.
class FrameIndices {
public:
  FrameIndices(const LogReader& log, const ControlVolumes& grid, std::vector<PopulationSelection> pops, const AnalysisOptions& o)
      : log_(log), grid_(grid), pops_(std::move(pops)), o_(o), n_(log.particle_count()),
        split_pops_(is_partition(pops_, n_) ? pops_ : select_populations({}, log.header(), log.path())), cell_(n_),
        beads_in_(grid.cell_count()), pop_in_(pops_.size(), std::vector<std::size_t>(grid.cell_count())), pop_t_(pops_.size()),
        split_t_(split_pops_.size()) {}
  const std::vector<PopulationSelection>& populations() const { return pops_; }
  bool split_over_populations() const { return is_partition(pops_, n_); }

  FrameRow row(const LoggedFrame& frame) {
    const std::vector<float>& temp = frame.temperature;
    bin(frame.drum_angle_rad, frame.position);
    all_.assign(temp.begin(), temp.end());
    const Spread bed = spread(all_);
    FrameRow row{};
    row.frame = frame.frame;
    row.time_s = frame.time_s;
    row.beads = n_;
    row.t_mean_c = bed.mean - kelvin_offset;
    row.tsi_k = bed.std_dev;
    for (std::size_t p = 0; p < pops_.size(); ++p) {
      members_of(pops_[p], temp, pop_t_[p]);
      const double fraction = static_cast<double>(pops_[p].count) / static_cast<double>(n_);
      MixingIndex mi = mixing_index(pop_in_[p], beads_in_, fraction, o_.min_beads);
      if (pops_[p].count == 0) mi.msi = mi.random_floor = std::numeric_limits<double>::quiet_NaN(); // absent here
      const Spread ps = spread(pop_t_[p]);
      const double ref = o_.tsi_around_population_mean ? ps.mean : bed.mean;
      row.populations.push_back({pops_[p].count, fraction, mi.msi, mi.random_floor, ps.mean - kelvin_offset, tsi_population(pop_t_[p], ref)});
      if (p == 0) row.cells_used = mi.cells_used, row.mean_beads_in_cell = mi.mean_beads, row.min_beads_in_cell = mi.min_beads;
    }
    for (std::size_t p = 0; p < split_pops_.size(); ++p) members_of(split_pops_[p], temp, split_t_[p]);
    const VarianceSplit vs = variance_split(split_t_);
    row.var_within_k2 = vs.within;
    row.var_between_k2 = vs.between;
    return row;
  }

private:
  // Each bead's cell (-1: in none), and the beads of each cell, all and per population.
  void bin(double angle, const std::vector<float>& xyz) {
    const double c = std::cos(angle), s = std::sin(angle);
    std::fill(beads_in_.begin(), beads_in_.end(), 0);
    for (auto& v : pop_in_) std::fill(v.begin(), v.end(), 0);
    for (std::size_t i = 0; i < n_; ++i) {
      const int k = grid_.cell_of(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], c, s);
      cell_[i] = k;
      if (k >= 0) ++beads_in_[static_cast<std::size_t>(k)];
    }
    for (std::size_t p = 0; p < pops_.size(); ++p)
      for (std::size_t i = 0; i < n_; ++i)
        if (pops_[p].member[i] && cell_[i] >= 0) ++pop_in_[p][static_cast<std::size_t>(cell_[i])];
  }
  void members_of(const PopulationSelection& pop, const std::vector<float>& temp, std::vector<double>& out) const {
    out.clear();
    for (std::size_t i = 0; i < n_; ++i)
      if (pop.member[i]) out.push_back(temp[i]);
  }
  const LogReader& log_;
  const ControlVolumes& grid_;
  const std::vector<PopulationSelection> pops_;
  const AnalysisOptions& o_;
  const std::size_t n_;
  const std::vector<PopulationSelection> split_pops_;
  std::vector<int> cell_;
  std::vector<std::size_t> beads_in_;
  std::vector<std::vector<std::size_t>> pop_in_;
  std::vector<double> all_;
  std::vector<std::vector<double>> pop_t_, split_t_;
};

} // namespace

std::size_t frames_held(std::size_t frame_count, const AnalysisOptions& o, std::size_t k) {
  return k < o.frames_held.size() ? std::min(frame_count, o.frames_held[k]) : frame_count;
}

std::vector<LogAnalysis> analyze_logs(const std::vector<std::string>& logs, const AnalysisOptions& o, const ProgressFn& progress) {
  if (o.min_beads == 0) throw InputError("--min-beads 0: must be at least 1");
  std::vector<Plan> plans;
  std::size_t total = 0, done = 0;
  for (const auto& path : logs) { // check every log and option before the long work
    LogReader r = open_for_heat(path, o.heat_variant);
    auto frames = select_frames_every(o.frames, o.every, frames_held(r.frame_count(), o, plans.size()), path);
    total += frames.size();
    plans.push_back({std::move(r), std::move(frames)});
  }
  const bool several = plans.size() > 1;
  const std::vector<std::string> all_species = species_of_all(plans, o);
  std::vector<LogAnalysis> results;
  for (auto& plan : plans) {
    const LogReader& log = plan.reader;
    const LogHeader& h = log.header();
    const ControlVolumes grid = ControlVolumes::parse(o.grid, o.grid_frame, o.grid_box, h.drum);
    FrameIndices indices(log, grid, select_populations(o.populations, h, log.path(), several, several ? all_species : std::vector<std::string>{}), o);
    check_analysis_memory(grid.cell_count(), indices.populations().size(), log.particle_count(), o.grid);
    LogAnalysis a;
    a.log = log.path();
    a.grid_description = grid.description();
    for (const auto& p : indices.populations()) a.population_names.push_back(p.name), a.population_rules.push_back(p.rule);
    a.variance_split_over = indices.split_over_populations() ? "populations" : "species";
    for_each_frame(log, plan.frames, {}, [&](const LoggedFrame& frame) {
      a.rows.push_back(indices.row(frame));
      ++done;
      if (progress)
        progress(done, total);
    });
    results.push_back(std::move(a));
  }
  return results;
}

ResultTable index_table(const std::vector<LogAnalysis>& results, const AnalysisOptions& o) {
  std::ostringstream c;
  c << "# tumble-analyze " << version_string << "\n";
  for (const auto& a : results) {
    c << "# log " << a.log << "\n#   grid: " << a.grid_description << "\n";
    for (std::size_t p = 0; p < a.population_names.size(); ++p)
      c << "#   population " << a.population_names[p] << ": " << a.population_rules[p] << "\n";
    c << "#   temperature-variance split over the " << a.variance_split_over << "\n";
  }
  c << "# cells count with at least " << o.min_beads
    << " beads; MSI over those cells (paper eq. 6), <C> the bed's fraction\n";
  c << "# tsi_<pop>_k: TSI' (paper eq. 8) around the "
    << (o.tsi_around_population_mean ? "population's own mean"
                                     : "bed's mean (eq. 8 read literally)")
    << "\n";
  c << "# var_within_k2 + var_between_k2 = the bed's temperature variance (dividing by N)\n";
  // Columns: the populations of the first log name them; every log must have the same names.
  const auto& names = results.front().population_names;
  for (const auto& a : results)
    if (a.population_names != names)
      throw InputError(a.log + ": its populations (" + std::to_string(a.population_names.size()) +
                       ") differ from the first log's; give --population rules that fit every log");
  struct Row {
    const std::string* log;
    const FrameRow* row;
  };
  std::vector<Row> rows;
  for (const auto& a : results)
    for (const auto& r : a.rows)
      rows.push_back({&a.log, &r});
  const std::string none;
  FrameRow blank{};
  blank.populations.assign(names.size(), PopulationRow{});
  ResultTable t;
  t.comments = c.str();
  constexpr ColumnRole mech = ColumnRole::mechanical, heat = ColumnRole::thermal;
  add_rows(t, rows, Row{&none, &blank}, [&](TableRow& row, const Row& item) {
    const FrameRow& r = *item.row;
    row.text("log", *item.log)
        .count("frame", static_cast<double>(r.frame))
        .number("time_s", "s", r.time_s, mech);
    row.count("beads", static_cast<double>(r.beads))
        .count("cells_used", static_cast<double>(r.cells_used));
    row.number("beads_per_cell_mean", "1", r.mean_beads_in_cell, mech)
        .count("beads_per_cell_min", static_cast<double>(r.min_beads_in_cell));
    row.number("t_mean_c", "C", r.t_mean_c, heat).number("tsi_k", "K", r.tsi_k, heat);
    row.number("var_within_k2", "K2", r.var_within_k2, heat)
        .number("var_between_k2", "K2", r.var_between_k2, heat);
    for (std::size_t p = 0; p < names.size(); ++p) {
      const PopulationRow& q = r.populations[p];
      row.count("count_" + names[p], static_cast<double>(q.count))
          .number("fraction_" + names[p], "1", q.fraction, mech)
          .number("msi_" + names[p], "1", q.msi, mech)
          .number("msi_floor_" + names[p], "1", q.msi_floor, mech)
          .number("t_mean_" + names[p] + "_c", "C", q.t_mean_c, heat)
          .number("tsi_" + names[p] + "_k", "K", q.tsi_k, heat);
    }
  });
  return t;
}

void write_csv(std::ostream& out, const std::vector<LogAnalysis>& results, const AnalysisOptions& o) {
  write_csv(out, index_table(results, o), o.csv_digits);
}

// A file is written beside its target and renamed over it, so a failure leaves no half-CSV.
void write_csv(const std::string& path, const std::vector<LogAnalysis>& results, const AnalysisOptions& o) {
  write_text_file(path, "CSV", [&](std::ostream& out) { write_csv(out, results, o); });
}

} // namespace tumble
