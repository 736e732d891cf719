// tumble-analyze: reads logs (never the simulator) and recomputes MSI, TSI and TSI' over any
// control-volume grid and population split; CSV tables and the paper's figures as PNG.
#include <cmath>
#include <filesystem>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "common/output_path.h"
#include "common/program.h"
#include "common/progress_line.h"
#include "grid/control_volumes.h"
#include "info/log_info.h"
#include "log/log_reader.h"
#include "selection/common_parse.h"
#include "pipeline/analyze_logs.h"
#include "pipeline/bead_analyses.h"
#include "penetration/penetration_model.h"
#include "pipeline/heat_variant_tables.h"
#include "plot/bead_figures.h"
#include "plot/paper_figures.h"
#include "plot/penetration_figure.h"
#include "report/run_report.h"

namespace {
// The report's folder and its two files, into the command's outputs (a folder that does not exist
// yet is made once the analysis is done: nothing in it to replace, but its names are in the set).
void add_report_outputs(tumble::OutputSet& outputs, const std::string& report, const tumble::ReportInputs& inputs) {
  namespace fs = std::filesystem;
  if (report.empty() && (!inputs.images.empty() || !inputs.movie.empty()))
    throw tumble::InputError("--report-image and --report-movie: only with --report DIR");
  if (report.empty()) return;
  std::error_code ec;
  if (fs::exists(report, ec) && !fs::is_directory(report, ec)) throw tumble::InputError("--report " + report + ": is a file, not a folder");
  const fs::path parent = fs::path(report).parent_path();
  if (!fs::exists(report, ec) && !parent.empty() && !fs::is_directory(parent, ec))
    throw tumble::InputError("--report " + report + ": the folder " + parent.string() + " does not exist");
  for (const auto& img : inputs.images)
    if (!fs::is_regular_file(img, ec)) throw tumble::InputError("--report-image " + img + ": no such file");
  if (!inputs.movie.empty() && !fs::is_regular_file(inputs.movie, ec))
    throw tumble::InputError("--report-movie " + inputs.movie + ": no such file");
  for (const auto& img : inputs.images) tumble::check_report_media(img, "--report-image");
  if (!inputs.movie.empty()) tumble::check_report_media(inputs.movie, "--report-movie");
  for (const auto& p : tumble::report_paths(report)) outputs.add("--report", p, !fs::is_directory(report, ec));
}


// What the command line asks for.
struct AnalyzeCommand {
  std::vector<std::string> logs;
  tumble::AnalysisOptions o;
  std::string csv, plot, reference = "bed";
  std::string bead_stats, radial_profile, radial_bin = "5mm", field_map, penetration, position_response;
  double steady_from_s = 2.0;
  bool radial_per_frame = false, quiet = false, force = false;
  std::string report;
  tumble::ReportInputs report_inputs;
  std::string info_log;
  CLI::App* info = nullptr;
};

void add_grid_options(CLI::App& app, AnalyzeCommand& c) {
  app.add_option("logs", c.logs, "log files (HDF5)");
  app.add_option("--grid", c.o.grid,
                 "control volumes: cartesian:NXxNY[xNZ] | cartesian:10mm[x10mm[x14mm]] | cylindrical:NRxNT[xNZ] | "
                 "cylindrical:10mmx30deg | cells:FILE")
      ->capture_default_str();
  app.add_option("--grid-frame", c.o.grid_frame, "lab, or drum (cells turn with the drum)")->capture_default_str();
  app.add_option("--grid-box", c.o.grid_box, "cartesian grid extent X0:X1,Y0:Y1[,Z0:Z1] (default: the drum's box)");
  app.add_option("--min-beads", c.o.min_beads, "a cell counts when it holds at least this many beads")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}))
      ->capture_default_str();
  app.add_option("--population", c.o.populations,
                 "NAME=RULE, e.g. small=diameter<2.5mm, heavy=density>1000, ca=material=CA, s=species=CA-3|PP-3, "
                 "first=id=0..99 (repeatable; default: one per species)");
  app.add_option("--frames", c.o.frames, "all | last | N | FROM:TO (frame indices, inclusive)")->capture_default_str();
  app.add_option("--every", c.o.every, "every Nth frame of the range")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000000}))
      ->capture_default_str();
  app.add_option("--heat-variant", c.o.heat_variant,
                 "read the heat of this heat variant of the logs (tumble-sim --variant); all: the run's own and every variant, "
                 "one column set each (COLUMN@NAME) in the CSV tables (their figures show the run's own heat; --plot and "
                 "--report take one name)");
  app.add_option("--tsi-reference", c.reference, "TSI' around the bed mean (paper eq. 8 literally) or the population mean")
      ->check(CLI::IsMember({"bed", "population"}))
      ->capture_default_str();
}

void add_output_options(CLI::App& app, AnalyzeCommand& c) {
  app.add_option("--csv", c.csv, "write the table here");
  app.add_option("--digits", c.o.csv_digits, "significant digits of the table's numbers (17: every double exactly)")
      ->check(CLI::Range(6, 17))
      ->capture_default_str();
  app.add_option("--plot", c.plot, "write PREFIX-indices.png, PREFIX-populations.png, PREFIX-temperatures.png");
  app.add_option("--bead-stats", c.bead_stats,
                 "wall exposure per population and frame: PREFIX.csv (contact time, episodes, wall heat, their correlation "
                 "with the temperature rise) and PREFIX-last.png (2-D histogram of the rise against contact time)");
  app.add_option("--radial-profile", c.radial_profile,
                 "number fraction of each population and mean temperature against distance from the bed's centroid, pooled "
                 "over the frames chosen: PREFIX.csv, PREFIX.png");
  app.add_option("--radial-bin", c.radial_bin, "radial profile bin width")->capture_default_str();
  app.add_flag("--per-frame", c.radial_per_frame, "a radial profile for every frame chosen instead of one over all of them");
  app.add_option("--field-map", c.field_map,
                 "per cell of --grid, C' of each population and the mean temperature pooled over the frames chosen: "
                 "PREFIX.csv, PREFIX-fraction-<pop>.png, PREFIX-temperature.png");
  app.add_option("--position-response", c.position_response,
                 "where the populations sit against how they respond: per frame over --grid's cells, each population's mean "
                 "temperature less the bed's split exactly into a position part (its share of each cell against the bed's) and "
                 "a response part (its mean in each cell against the cell's), and the first two populations' difference and the "
                 "variance between them the same way: PREFIX.csv");
  app.add_option("--penetration", c.penetration,
                 "the penetration model (Schluender and Mollekopf) from the log's own bed beside its mean temperature: "
                 "PREFIX.csv (per frame: wetted arc, contact time, heated area, solid fraction, coordination, the contact "
                 "network's conductivity, the coefficients, the DEM's own), PREFIX-summary.csv (their means, the time "
                 "constants), PREFIX.png, the time constants on standard output");
  app.add_option("--steady-from", c.steady_from_s, "with --penetration: the model's inputs are the means over the frames from this time (s)")
      ->check(tumble::finite_number_in(0, 1e7))
      ->capture_default_str();
  app.add_option("--report", c.report,
                 "write DIR/report.html (one self-contained page: the runs, indices, figures, field maps, images, movie) "
                 "and DIR/indices.csv beside it");
  app.add_option("--report-image", c.report_inputs.images, "with --report: a PNG to show on the page (repeatable)");
  app.add_option("--report-movie", c.report_inputs.movie, "with --report: a GIF or MP4 to show on the page");
  app.add_flag("--quiet", c.quiet, "no progress line");
  app.add_flag("--force", c.force, "replace existing output files");
  c.info = app.add_subcommand("info", "frames, time span, particles, populations, fields, sizes, case");
  c.info->add_option("log", c.info_log, "log file (HDF5)")->required();
}

// Every output, derived names included, is one set checked before the analysis starts: none may
// be an input, none replaced without --force, every folder must exist, no two the same.
tumble::OutputSet index_outputs(const AnalyzeCommand& c) {
  std::vector<std::string> inputs = c.logs;
  if (c.o.grid.rfind("cells:", 0) == 0) inputs.push_back(c.o.grid.substr(6));
  inputs.insert(inputs.end(), c.report_inputs.images.begin(), c.report_inputs.images.end());
  if (!c.report_inputs.movie.empty()) inputs.push_back(c.report_inputs.movie);
  tumble::OutputSet outputs(inputs, c.force);
  if (!c.csv.empty()) outputs.add("--csv", c.csv);
  if (!c.plot.empty())
    for (const char* suffix : {"-indices.png", "-populations.png", "-temperatures.png"}) outputs.add("--plot", c.plot + suffix);
  add_report_outputs(outputs, c.report, c.report_inputs);
  return outputs;
}

// The per-bead analyses' request and the files they write (option, path).
tumble::BeadAnalysisRequest bead_request(const AnalyzeCommand& c, std::vector<std::pair<std::string, std::string>>& written) {
  if (c.logs.size() != 1)
    throw tumble::InputError("--bead-stats, --radial-profile, --field-map and --position-response take one log (got " +
                             std::to_string(c.logs.size()) + ")");
  tumble::BeadAnalysisRequest req;
  req.bead_stats = !c.bead_stats.empty();
  req.radial_profile = !c.radial_profile.empty();
  req.radial_per_frame = c.radial_per_frame;
  req.field_map = !c.field_map.empty();
  req.position_response = !c.position_response.empty();
  const auto bin = tumble::parse_quantity(c.radial_bin, "length");
  if (!bin || !(*bin > 0) || !std::isfinite(*bin))
    throw tumble::InputError("--radial-bin " + c.radial_bin + ": expected a positive length, e.g. 5mm");
  req.radial_bin_m = *bin;
  if (req.bead_stats) written.push_back({"--bead-stats", c.bead_stats + ".csv"}), written.push_back({"--bead-stats", c.bead_stats + "-last.png"});
  if (req.radial_profile)
    written.push_back({"--radial-profile", c.radial_profile + ".csv"}), written.push_back({"--radial-profile", c.radial_profile + ".png"});
  if (req.position_response) written.push_back({"--position-response", c.position_response + ".csv"});
  if (req.field_map) {
    written.push_back({"--field-map", c.field_map + ".csv"});
    for (const auto& p : tumble::field_map_paths(c.field_map, tumble::bead_analysis_population_names(c.logs[0], c.o)))
      written.push_back({"--field-map", p});
  }
  return req;
}

// Each log's frame count now: every heat channel of --heat-variant all is read over these frames,
// so that a log still being written gives tables that line up.
std::vector<std::size_t> frames_now(const std::vector<std::string>& logs) {
  std::vector<std::size_t> held;
  for (const auto& path : logs) held.push_back(tumble::LogReader(path).frame_count());
  return held;
}

// A table of each heat channel's analyses as one (--heat-variant all): table(analyses) for each,
// merged as typed tables (table/result_table.h), as CSV.
template <class Analyses, class Table>
std::string merged_table(const std::vector<Analyses>& each,
                         const std::vector<std::string>& channels, int digits, Table table) {
  std::vector<tumble::ResultTable> tables;
  for (const auto& a : each)
    tables.push_back(table(a));
  std::ostringstream out;
  tumble::write_csv(out, tumble::merge_heat_channels(tables, channels), digits);
  return out.str();
}
// The same written whole or not at all.
template <class Analyses, class Table>
void write_merged(const std::string& path, const char* what, const std::vector<Analyses>& each,
                  const std::vector<std::string>& channels, bool wanted, int digits, Table table) {
  if (!wanted) return;
  const std::string merged = merged_table(each, channels, digits, table);
  tumble::write_text_file(path, what, [&](std::ostream& out) { out << merged; });
}

// --bead-stats, --radial-profile, --field-map: one log, its outputs checked before the work; with
// --heat-variant all the tables hold every heat channel's columns, the figures the run's own heat.
void write_bead_analyses(const AnalyzeCommand& c, tumble::OutputSet& outputs, const tumble::ProgressFn& progress) {
  std::vector<std::pair<std::string, std::string>> written;
  const tumble::BeadAnalysisRequest req = bead_request(c, written);
  for (const auto& [option, path] : written) outputs.add(option, path);
  const std::vector<std::string> channels = tumble::heat_channels_of(c.logs, c.o.heat_variant);
  const std::vector<std::size_t> held = frames_now(c.logs);
  std::vector<tumble::BeadAnalyses> each; // one per heat channel; the figures are the first's
  for (const std::string& channel : channels) {
    tumble::AnalysisOptions o = c.o;
    o.heat_variant = channel;
    o.frames_held = held;
    each.push_back(tumble::run_bead_analyses(c.logs[0], o, req, progress));
  }
  const tumble::BeadAnalyses& a = each.front();
  if (channels.size() > 1) {
    const int digits = a.csv_digits;
    write_merged(c.bead_stats + ".csv", "bead statistics", each, channels, req.bead_stats, digits,
                 tumble::bead_stats_table);
    write_merged(c.radial_profile + ".csv", "radial profile", each, channels, req.radial_profile,
                 digits, tumble::radial_profile_table);
    write_merged(c.field_map + ".csv", "field map", each, channels, req.field_map, digits,
                 tumble::field_map_table);
    write_merged(c.position_response + ".csv", "position/response split", each, channels,
                 req.position_response, digits, tumble::position_response_table);
  }
  if (req.position_response && channels.size() == 1) tumble::write_position_response_csv(c.position_response + ".csv", a);
  if (req.bead_stats) {
    if (channels.size() == 1) tumble::write_bead_stats_csv(c.bead_stats + ".csv", a);
    tumble::write_exposure_histogram(c.bead_stats + "-last.png", a);
  }
  if (req.radial_profile) {
    if (channels.size() == 1) tumble::write_radial_profile_csv(c.radial_profile + ".csv", a);
    tumble::write_radial_figure(c.radial_profile + ".png", a);
  }
  if (req.field_map) {
    if (channels.size() == 1) tumble::write_field_map_csv(c.field_map + ".csv", a);
    tumble::write_field_maps(c.field_map, a);
  }
  for (const auto& [option, path] : written) std::cerr << "tumble-analyze: wrote " << path << "\n";
}

// --heat-variant all: the index table with every heat channel's columns (figures and the report
// show one reading: they take a variant's name).
void write_indices_of_every_heat(const AnalyzeCommand& c, const tumble::ProgressFn& progress) {
  if (!c.plot.empty() || !c.report.empty())
    throw tumble::InputError(std::string(c.plot.empty() ? "--report" : "--plot") +
                             " with --heat-variant all: figures show one reading; give one variant's name (or none for the run's own)");
  const std::vector<std::string> channels = tumble::heat_channels_of(c.logs, "all");
  const std::vector<std::size_t> held = frames_now(c.logs);
  std::vector<std::vector<tumble::LogAnalysis>> each;
  for (const std::string& channel : channels) {
    tumble::AnalysisOptions o = c.o;
    o.heat_variant = channel;
    o.frames_held = held;
    each.push_back(tumble::analyze_logs(c.logs, o, progress));
  }
  const auto table = [&](const std::vector<tumble::LogAnalysis>& r) {
    return tumble::index_table(r, c.o);
  };
  if (!c.csv.empty())
    return write_merged(c.csv, "CSV", each, channels, true, c.o.csv_digits, table);
  std::cout << merged_table(each, channels, c.o.csv_digits, table);
  std::cout.flush();
  if (!std::cout) throw tumble::InputError("standard output: cannot write the CSV");
}

// The indices over time: the table (to standard output when nothing else is asked), the figures,
// the report.
void write_indices(const AnalyzeCommand& c, const tumble::ProgressFn& progress) {
  if (c.o.heat_variant == "all") return write_indices_of_every_heat(c, progress);
  const auto results = tumble::analyze_logs(c.logs, c.o, progress);
  // A plot over time needs two frames (VTK draws no line through one point): said before
  // anything is written.
  if (!c.plot.empty() || !c.report.empty())
    for (const auto& a : results)
      if (a.rows.size() < 2)
        throw tumble::InputError(std::string(c.plot.empty() ? "--report" : "--plot") + ": " + a.log + " gives " +
                                 std::to_string(a.rows.size()) +
                                 " frame; the figures over time need at least two (choose --frames, or leave --plot out)");
  if (!c.report.empty()) {
    // A folder this command makes is removed again when the report fails (it is then empty: the
    // report's files are published last, and whole); one that was there is left as it was.
    std::error_code ec;
    const bool made = !std::filesystem::is_directory(c.report, ec);
    if (made && !std::filesystem::create_directory(c.report, ec))
      throw tumble::InputError("--report " + c.report + ": cannot make the folder (" + ec.message() + ")");
    std::string page;
    try {
      page = tumble::write_report(c.report, results, c.o, c.report_inputs);
    } catch (...) {
      if (made) std::filesystem::remove(c.report, ec); // only while empty
      throw;
    }
    std::cerr << "tumble-analyze: wrote " << page << "\n";
  }
  if (!c.csv.empty()) tumble::write_csv(c.csv, results, c.o);
  if (!c.plot.empty())
    for (const auto& p : tumble::write_paper_figures(c.plot, tumble::index_table(results, c.o),
                                                     c.o.tsi_around_population_mean))
      std::cerr << "tumble-analyze: wrote " << p << "\n";
  if (c.csv.empty() && c.plot.empty() && c.report.empty()) {
    tumble::write_csv(std::cout, results, c.o);
    std::cout.flush();
    if (!std::cout) throw tumble::InputError("standard output: cannot write the CSV");
  }
}

// --penetration: one log, one heat channel; the table, the figure, the time constants.
void write_penetration(const AnalyzeCommand& c, tumble::OutputSet& outputs, const tumble::ProgressFn& progress) {
  if (c.logs.size() != 1) throw tumble::InputError("--penetration takes one log (got " + std::to_string(c.logs.size()) + ")");
  outputs.add("--penetration", c.penetration + ".csv");
  outputs.add("--penetration", c.penetration + ".png");
  outputs.add("--penetration", c.penetration + "-summary.csv");
  const tumble::PenetrationResult r = tumble::run_penetration_model(c.logs[0], c.o, c.steady_from_s, progress);
  tumble::write_penetration_csv(c.penetration + ".csv", r, c.o.csv_digits);
  tumble::write_penetration_summary_csv(c.penetration + "-summary.csv", r, c.o.csv_digits);
  tumble::write_penetration_figure(c.penetration + ".png", tumble::penetration_table(r),
                                   tumble::penetration_summary_table(r));
  std::cout << "penetration model of " << r.log << ": " << tumble::penetration_summary(r);
  std::cout.flush();
  if (!std::cout) throw tumble::InputError("standard output: cannot write the summary");
  for (const char* suffix : {".csv", "-summary.csv", ".png"}) std::cerr << "tumble-analyze: wrote " << c.penetration << suffix << "\n";
}

int dispatch(AnalyzeCommand& c) {
  tumble::replace_existing_outputs() = c.force;
  if (c.info->parsed()) {
    const tumble::LogReader log(c.info_log);
    tumble::print_log_info(std::cout, log);
    std::cout.flush();
    if (!std::cout) throw tumble::InputError("standard output: cannot write (" + std::string(std::strerror(errno ? errno : EIO)) + ")");
    return 0;
  }
  if (c.logs.empty()) throw tumble::InputError("no log given (tumble-analyze LOG... or tumble-analyze info LOG)");
  c.o.tsi_around_population_mean = c.reference == "population";
  tumble::OutputSet outputs = index_outputs(c);
  tumble::ProgressLine line(c.quiet);
  const tumble::ProgressFn progress = [&](std::size_t done, std::size_t total) {
    if (!line.due(done == total)) return;
    const double el = line.elapsed_s();
    char buf[128];
    std::snprintf(buf, sizeof buf, "analysed %zu of %zu frames (%.0f s left)", done, total,
                  done ? el / static_cast<double>(done) * static_cast<double>(total - done) : 0.0);
    line.show(buf, done == total);
  };
  if (c.radial_per_frame && c.radial_profile.empty()) throw tumble::InputError("--per-frame: only with --radial-profile");
  if (!c.penetration.empty()) {
    write_penetration(c, outputs, progress);
    if (c.csv.empty() && c.plot.empty() && c.report.empty() && c.bead_stats.empty() && c.radial_profile.empty() &&
        c.field_map.empty() && c.position_response.empty())
      return 0;
  }
  if (!c.bead_stats.empty() || !c.radial_profile.empty() || !c.field_map.empty() || !c.position_response.empty()) {
    write_bead_analyses(c, outputs, progress);
    if (c.csv.empty() && c.plot.empty() && c.report.empty()) return 0;
  }
  write_indices(c, progress);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"tumble-analyze: segregation indices (MSI, TSI, TSI') from tumble logs.\n"
               "  tumble-analyze LOG... [--grid SPEC] [--population NAME=RULE]... [--frames RANGE] [--csv FILE] [--plot PREFIX]\n"
               "  tumble-analyze info LOG"};
  AnalyzeCommand command;
  add_grid_options(app, command);
  add_output_options(app, command);
  return tumble::run_program("tumble-analyze", app, argc, argv, [&] { return dispatch(command); });
}
