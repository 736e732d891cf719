#pragma once
// The per-bead analyses of one log, over the frames chosen by --frames/--every: wall-exposure
// statistics (--bead-stats), the radial segregation profile (--radial-profile) and field maps
// (--field-map). One pass over the frames serves all three.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "exposure/bead_stats.h"
#include "grid/control_volumes.h"
#include "indices/position_response.h"
#include "maps/field_map.h"
#include "pipeline/analyze_logs.h"
#include "profiles/radial_profile.h"
#include "table/result_table.h"

namespace tumble {

struct BeadAnalysisRequest {
  bool bead_stats = false;
  bool radial_profile = false;
  double radial_bin_m = 0.005;
  bool radial_per_frame = false; // one profile per frame instead of one over the frames chosen
  bool field_map = false;
  bool position_response = false; // where the populations sit against how they respond (indices/position_response.h)
};

struct BeadStatsResult {
  std::vector<std::string> heated_parts;
  bool heated_parts_from_case = true;
  bool heat_capacity_known = true;
  struct Frame {
    std::size_t frame;
    double time_s;
    double direct_wall_share; // of the whole bed
    std::vector<ExposureRow> populations;
  };
  std::vector<Frame> frames;
  BeadExposure last; // the last frame's beads (the 2-D histogram)
};

struct RadialResult {
  struct Profile {
    std::size_t first_frame, last_frame;
    double from_s, to_s;
    RadialProfile profile;
  };
  std::vector<Profile> profiles;
};

struct FieldMapResult {
  ControlVolumes grid;
  DrumGeometry drum;
  double from_s = 0, to_s = 0;
  std::size_t frames = 0;
  FieldMap map{0, 0, 1};
};

struct PositionResponseResult {
  ControlVolumes grid;
  std::size_t min_beads = 0;
  struct Frame {
    std::size_t frame;
    double time_s;
    PositionResponse split;
  };
  std::vector<Frame> frames;
};

struct BeadAnalyses {
  std::string log;
  std::vector<std::string> population_names, population_rules;
  std::vector<std::vector<char>> members;
  std::optional<BeadStatsResult> bead_stats;
  std::optional<RadialResult> radial;
  std::optional<FieldMapResult> field_map;
  std::optional<PositionResponseResult> position_response;
  int csv_digits = 9; // the options' (AnalysisOptions::csv_digits), for the tables below
};

// Checks the options against the log first (a log without wall exposure, a grid a map cannot
// draw), then reads the frames once.
BeadAnalyses run_bead_analyses(const std::string& log, const AnalysisOptions& options, const BeadAnalysisRequest& request,
                               const ProgressFn& progress = {});

// The population names the analyses of `log` will use (for naming output files before the work).
std::vector<std::string> bead_analysis_population_names(const std::string& log, const AnalysisOptions& options);

// The analyses' tables (table/result_table.h): each column named, with its unit, kind and role,
// beside its value; what the CSV files, the heat channels' merge and the Python module read.
ResultTable bead_stats_table(const BeadAnalyses& a);
ResultTable radial_profile_table(const BeadAnalyses& a);
ResultTable field_map_table(const BeadAnalyses& a);
ResultTable position_response_table(const BeadAnalyses& a);

// CSV tables ('#' header comments, named columns), each written whole or not at all; or to a
// stream.
void write_bead_stats_csv(const std::string& path, const BeadAnalyses& a);
void write_radial_profile_csv(const std::string& path, const BeadAnalyses& a);
void write_field_map_csv(const std::string& path, const BeadAnalyses& a);
void write_position_response_csv(const std::string& path, const BeadAnalyses& a);
void write_bead_stats_csv(std::ostream& out, const BeadAnalyses& a);
void write_position_response_csv(std::ostream& out, const BeadAnalyses& a);
void write_radial_profile_csv(std::ostream& out, const BeadAnalyses& a);
void write_field_map_csv(std::ostream& out, const BeadAnalyses& a);

} // namespace tumble
