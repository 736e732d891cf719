#pragma once
// The analysis pipeline: for each log and each chosen frame, bin the beads into the control
// volumes and compute the indices per population. Only position and temperature are read.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "table/result_table.h"

namespace tumble {

struct AnalysisOptions {
  std::string grid = "cartesian:10mm";
  std::string grid_frame = "lab";
  std::string grid_box;
  std::size_t min_beads = 10;
  std::vector<std::string> populations; // rules; empty: one per species
  std::string frames = "all";           // all | last | N | A:B (inclusive)
  std::size_t every = 1;
  bool tsi_around_population_mean = false;
  // The heat the logs are read with: "" the run's own, a heat variant's name (pipeline/
  // heat_variant_tables.h; "all" is spread over the channels by the caller).
  std::string heat_variant;
  // Significant digits of the CSV's numbers: 9 (the default), up to 17, which round-trips every
  // double (the Python module's tests compare its arrays with the CSV bit for bit).
  int csv_digits = 9;
  // Per log, in the order given: the frames to read it as holding (its first frames_held[k]), so
  // that --heat-variant all reads every channel of a log still being written over the same frames
  // (main.cpp counts them once, before the first channel); empty: each log's own count.
  std::vector<std::size_t> frames_held;
};

// The frames log k of the analysis holds for it: its own count, or fewer (AnalysisOptions::frames_held).
std::size_t frames_held(std::size_t frame_count, const AnalysisOptions& o, std::size_t k);

struct PopulationRow {
  std::size_t count;
  double fraction, msi, msi_floor, t_mean_c, tsi_k;
};

struct FrameRow {
  std::size_t frame;
  double time_s;
  std::size_t beads, cells_used, min_beads_in_cell;
  double mean_beads_in_cell, t_mean_c, tsi_k, var_within_k2, var_between_k2;
  std::vector<PopulationRow> populations;
};

struct LogAnalysis {
  std::string log;
  std::string grid_description;
  std::vector<std::string> population_names, population_rules;
  std::string variance_split_over; // "populations" or "species"
  std::vector<FrameRow> rows;
};

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

std::vector<LogAnalysis> analyze_logs(const std::vector<std::string>& logs, const AnalysisOptions& options,
                                      const ProgressFn& progress = {});

// The index table (table/result_table.h): the logs' rows, a column each for the log, the frame,
// the bed's and each population's indices, each with its unit, kind and role; what the CSV and
// the Python module's Log.indices read. InputError when the logs' populations differ.
ResultTable index_table(const std::vector<LogAnalysis>& results, const AnalysisOptions& options);

// CSV with '#' header comments (tool version, logs, grid, populations, options) and named columns.
void write_csv(const std::string& path, const std::vector<LogAnalysis>& results, const AnalysisOptions& options);
// The same to a stream (standard output: written as a stream, never renamed).
void write_csv(std::ostream& out, const std::vector<LogAnalysis>& results, const AnalysisOptions& options);

} // namespace tumble
